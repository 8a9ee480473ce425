#pragma once
// The geometric baselines of the comparison (docs/design.md, section 7): pure pursuit and Stanley,
// each steering through the same steering-rate actuator as the NMPC, with a longitudinal controller
// that tracks the time-based reference, fed by the same estimator (kappa_hat, mu_hat compensate the
// slip exactly as the NMPC's model does: path curvature = tan(mu delta) / l, ground speed =
// kappa u1). Both share this class; only the steering law differs.
//
// Longitudinal law: u1 = (v_ref(t) + k_s (s_ref(t) - s)) / kappa_hat, with s the tractor's progress
// (windowed nearest point) and s_ref(t) the time-based reference's arc length.
// Steering-rate law: u2 = clamp(k_delta (delta_des - delta_hat), +-u2_max), delta_des clamped to
// +-delta_max; the rate limit and the angle bound are the NMPC's.
//
// Pure pursuit (Coulter 1992), rear axle: the goal point lies L_d = L_0 + k_v v ahead on the path;
//   curvature = 2 sin(alpha) / L_d,  delta_des = atan(l curvature) / mu_hat.
// Stanley (Hoffmann et al. 2007), front axle: with heading error psi_e and the front axle's signed
// cross-track error e (left +),
//   delta_des = (psi_e - atan(k_e e / (v + v_soft))) / mu_hat.
// Stanley steers the front axle onto the path; on a curve the rear axle then runs inside it by
// about R - sqrt(R^2 - l^2) (0.2 m in the 5 m turns), which the rear-axle metrics count. A path
// curvature feedforward would fight the front-axle feedback, so the classical law is kept.

#include <string>

#include "controller/controller_registry.h"
#include "controller/reference.h"
#include "engine/interfaces.h"

namespace ft {

struct PathTrackerOptions {
  enum class Law { kPurePursuit, kStanley };
  Law law = Law::kPurePursuit;
  double wheelbase_m = 1.4;
  double steer_rate_max_radps = 35.0 * M_PI / 180.0;
  double steer_angle_max_rad = 35.0 * M_PI / 180.0;
  double speed_max_mps = 2.0;  ///< the NMPC's u1 bound, for a fair comparison [m/s]
  double sample_period_s = 0.2;
  double steer_gain_1ps = 5.0;     ///< k_delta of the steering-rate loop [1/s]
  double progress_gain_1ps = 0.5;  ///< k_s of the along-track loop [1/s]
  double lookahead_m = 1.5;        ///< pure pursuit: L_0 [m]
  double lookahead_gain_s = 0.5;   ///< pure pursuit: k_v [s]
  double stanley_gain = 1.5;       ///< Stanley: k_e [1/s]
  double stanley_soft_mps = 0.5;   ///< Stanley: v_soft [m/s]
  double search_window_m = 5.0;    ///< nearest-point window around the progress [m]
};

class PathTracker final : public Controller {
 public:
  PathTracker(const PathTrackerOptions& options, const Reference& reference, bool fixed_params);

  std::string name() const override;
  Command feedback(const Estimate& estimate, double t_s) override;
  void prepare(double) override {}
  SolverHealth health() const override { return health_; }

 private:
  PathTrackerOptions o_;
  const Reference& reference_;
  bool fixed_params_;
  double s_progress_m_ = 0.0;
  SolverHealth health_;
};

/// A baseline's options from the scenario (tracker.*, the NMPC's actuator bounds, Ts).
PathTrackerOptions pathTrackerOptionsFrom(const ScenarioReader& sc, PathTrackerOptions::Law law);

/// The registrations of pure pursuit and Stanley: the tracker.* keys and their gains to tune.
ControllerComponent purePursuitComponent();
ControllerComponent stanleyComponent();

}  // namespace ft
