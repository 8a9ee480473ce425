#include "controller/speed_loop_compensator.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace ft {

SpeedLoopCompensator::SpeedLoopCompensator(std::unique_ptr<Controller> inner,
                                           const SpeedLoopCompensatorOptions& options)
    : inner_(std::move(inner)), options_(options) {}

void SpeedLoopCompensator::reset() {
  have_last_ = false;
  integral_m_ = 0.0;
  correction_mps_ = 0.0;
}

Command SpeedLoopCompensator::feedback(const Estimate& estimate, double t_s) {
  Command cmd = inner_->feedback(estimate, t_s);
  if (cmd.brake || !estimate.valid || !std::isfinite(estimate.u1_hat_mps) || cmd.u1_mps == 0.0) {
    reset();
    return cmd;
  }
  const double desired = cmd.u1_mps;
  if (have_last_) {
    const double e = last_desired_mps_ - estimate.u1_hat_mps;
    if (options_.integral_gain_1ps > 0.0) {
      const double bound = options_.max_mps / options_.integral_gain_1ps;
      integral_m_ = std::clamp(integral_m_ + e * options_.sample_period_s, -bound, bound);
    }
    correction_mps_ = std::clamp(options_.gain * e + options_.integral_gain_1ps * integral_m_,
                                 -options_.max_mps, options_.max_mps);
    cmd.u1_mps = std::clamp(desired + correction_mps_, options_.speed_min_mps,
                            options_.speed_max_mps);
  }
  last_desired_mps_ = desired;
  have_last_ = true;
  return cmd;
}

}  // namespace ft
