#pragma once
// What every estimator is wrapped in (docs/design.md, section 2, "Safe stops"): a reading that is
// not finite never reaches it, and an estimate that is not finite never leaves it.
//   - a GPS fix with a non-finite position is an invalid fix (at the last finite position);
//   - a non-finite potentiometer, wheel-speed or steering-rate reading is replaced by that
//     sensor's last finite reading (0 before the first);
//   - a non-finite estimate is replaced by the last finite one, marked not valid
//     (Estimate::valid), so the controller falls back to driving without it;
//   - a fix that jumps is held out as an invalid fix until it jumps back (the jump gate): the
//     step between two consecutive fixes, less the wheel-speed odometry between them, is a few
//     centimetres on any field, and a multipath jump makes it metres. The gate holds out every
//     fix while the steps since the jump began still add up to a jump, so the estimator
//     dead-reckons through it instead of following it. After a gap in the fixes, the gate asks
//     which of "the jump goes on" and "it is over" puts the fix nearer the antenna predicted from
//     the last estimate; after gps_gate.max_hold_s the fixes are believed again.
// Finite measurements within the gate pass untouched, so a run without such faults is bit for bit
// the same.

#include <memory>

#include "engine/interfaces.h"
#include "engine/scenario_key.h"

namespace ft {

/// The GPS jump gate (gps_gate.* keys).
struct GpsGateOptions {
  double step_m = 0.0;            ///< a step between consecutive fixes beyond odometry [m]; 0 = no gate
  double max_hold_s = 10.0;       ///< fixes held out at most this long per jump [s]
  double adjacent_s = 0.5;        ///< fixes at most this far apart are consecutive [s]
  double antenna_offset_m = 0.4;  ///< d, the antenna behind the rear axle [m]
};

class MeasurementGuard final : public Estimator {
 public:
  explicit MeasurementGuard(std::unique_ptr<Estimator> inner, const GpsGateOptions& gate = {});

  std::string name() const override { return inner_->name(); }
  Estimate estimate(const Measurement& y) override;
  void prepare(const Command& issued) override { inner_->prepare(issued); }
  bool hasPhases() const override { return inner_->hasPhases(); }
  /// The inner estimator's health, with the readings this sample rejected and the fix it gated.
  EstimatorHealth health() const override;

 private:
  /// The jump gate's verdict on the valid, finite fix of `y`: true to hold it out.
  bool gateHoldsOut(const Measurement& y);

  std::unique_ptr<Estimator> inner_;
  GpsGateOptions gate_;
  Measurement last_finite_;
  Estimate last_estimate_;
  double last_t_s_ = 0.0;
  // The jump gate: the last valid fix (held out or not), and the jump the steps add up to.
  Eigen::Vector2d prev_fix_W_m_ = Eigen::Vector2d::Zero();
  double prev_fix_t_s_ = 0.0;
  bool have_prev_fix_ = false;
  Eigen::Vector2d jump_W_m_ = Eigen::Vector2d::Zero();
  double jump_since_s_ = 0.0;
  int rejected_ = 0;
  bool gated_ = false;
};

/// The gps_gate.* keys.
std::vector<KeySpec> gpsGateKeys();
/// GpsGateOptions from those keys; the antenna offset from sensors.gps.antenna_offset_m.
GpsGateOptions gpsGateOptionsFrom(const ScenarioReader& sc);

}  // namespace ft
