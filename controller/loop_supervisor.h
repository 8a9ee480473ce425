#pragma once
// The loop's health checks (docs/design.md, section 2, "Safe stops"): each a condition on what the
// tractor itself knows — its measurements, its estimate, its command and the reference, never the
// ground truth — that stops the tractor for good, with its reason. Each limit is a scenario key
// (safety.*); a limit of 0 switches its check off.
//
//   gps_lost       no valid fix for gps_lost_s
//   sensor_frozen  a sensor with noise (sigma > 0, its own noise and all noise on) gave no new
//                  finite reading for frozen_s: its reading stayed bit-identical or non-finite (a
//                  GPS fix only while valid)
//   sensor_stale   a sensor's time stamp is older than stale_s
//   divergence     |estimated position - reference(t)| > divergence_m, once armed: the error has
//                  been below the limit or the scoring window has begun (a large start offset
//                  is an approach, not a divergence)
//   left_field     the estimated position is outside the reference's bounding box grown by
//                  field_margin_m
//   stalled        commanded above stall_speed_mps for stall_s, the antenna's valid fixes stayed
//                  within stall_distance_m of where they were at the start of those stall_s
//
// Frame W, SI units.

#include <Eigen/Core>

#include <string>

#include "controller/reference.h"
#include "engine/interfaces.h"

namespace ft {

struct LoopSupervisorOptions {
  double gps_lost_s = 10.0;       ///< [s], 0 = off
  double frozen_s = 3.0;          ///< [s], 0 = off
  double stale_s = 1.0;           ///< [s], 0 = off
  double divergence_m = 10.0;     ///< [m], 0 = off
  double arm_s = 15.0;            ///< the divergence check is armed from here at the latest [s]
  double field_margin_m = 20.0;   ///< [m], 0 = off
  double stall_s = 10.0;          ///< [s], 0 = off
  double stall_distance_m = 0.3;  ///< [m]
  double stall_speed_mps = 0.3;   ///< [m/s]
  /// Which sensors are noisy (sigma > 0, their own noise and all noise on): only those can be seen
  /// to freeze.
  bool gps_noisy = true, delta_noisy = true, u1_noisy = true, u2_noisy = true;
};

class LoopSupervisor final : public Supervisor {
 public:
  LoopSupervisor(const LoopSupervisorOptions& options, const Reference& reference);

  SafeStopReason check(const Measurement& y, const Estimate& estimate, const Command& command,
                       double t_s) override;
  std::string detail() const override;

 private:
  /// One sensor's reading: the last finite value and since when it has been unchanged.
  struct Frozen {
    double last = 0.0;
    double since_s = 0.0;
    bool seen = false;
    /// Updates with the reading v at t_s; true when it has been frozen for limit_s.
    bool update(double v, double t_s, double limit_s);
  };

  /// Records what tripped (no allocation: the words are built by detail()).
  SafeStopReason trip(SafeStopReason reason, const char* what, double value);

  LoopSupervisorOptions o_;
  const Reference& reference_;
  Eigen::Vector2d box_min_m_, box_max_m_;
  double last_fix_s_ = 0.0;
  bool started_ = false;
  bool armed_ = false;
  Frozen gps_x_, gps_y_, delta_, u1_, u2_;
  Eigen::Vector2d stall_anchor_m_ = Eigen::Vector2d::Zero();
  double stall_since_s_ = 0.0;
  bool stall_anchored_ = false;
  SafeStopReason reason_ = SafeStopReason::kNone;
  const char* what_ = "";
  double value_ = 0.0;
};

}  // namespace ft
