#pragma once
// Wheel-speed loop compensation (docs/design.md, section 10): an outer loop around the drive's
// own wheel-speed PID. Every controller's u1 is the wheel speed it wants over the next sample
// interval; the drive's PID (vehicle/actuators.h) delivers it slowly and with an overshoot, and the
// bumps' load swings make it miss by ±0.2 m/s on the paper's field, which the time-based error
// integrates into along-track error. This Controller passes every call to the controller it wraps
// and corrects the wheel-speed command it issues by what the last interval missed:
//
//   e_k = u_des,k-1 − û_k            (û_k: the estimator's wheel speed over the interval just ended)
//   I_k = clamp(I_k-1 + e_k Ts, ±max / k_i)
//   u1_k = clamp(u_des,k + clamp(k_p e_k + k_i I_k, ±max), [u1_min, u1_max])
//
// where u_des is the wrapped controller's command. A brake command, an invalid estimate or a
// desired speed of zero (the loop stopping the tractor) passes unchanged and resets the loop.
// The wrapped controller's name, phases and health are reported unchanged. No allocation.

#include <memory>
#include <string>

#include "engine/interfaces.h"

namespace ft {

struct SpeedLoopCompensatorOptions {
  double gain = 0.0;              ///< k_p: command per m/s of the last interval's miss [-], >= 0
  double integral_gain_1ps = 0.0; ///< k_i [1/s], >= 0
  double max_mps = 0.5;           ///< bound of the correction [m/s], >= 0
  double sample_period_s = 0.2;   ///< Ts [s], > 0
  double speed_min_mps = 0.0;     ///< bounds of the corrected command [m/s]
  double speed_max_mps = 2.0;
};

class SpeedLoopCompensator final : public Controller {
 public:
  SpeedLoopCompensator(std::unique_ptr<Controller> inner, const SpeedLoopCompensatorOptions& options);

  std::string name() const override { return inner_->name(); }
  Command feedback(const Estimate& estimate, double t_s) override;
  void prepare(double t_next_s) override { inner_->prepare(t_next_s); }
  bool hasPhases() const override { return inner_->hasPhases(); }
  SolverHealth health() const override { return inner_->health(); }

  /// The correction added to the last command [m/s] (0 while reset).
  double lastCorrection_mps() const { return correction_mps_; }

 private:
  void reset();

  std::unique_ptr<Controller> inner_;
  SpeedLoopCompensatorOptions options_;
  bool have_last_ = false;     // a desired speed of the last interval exists
  double last_desired_mps_ = 0.0;
  double integral_m_ = 0.0;    // I_k [m]
  double correction_mps_ = 0.0;
};

}  // namespace ft
