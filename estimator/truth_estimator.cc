#include "estimator/truth_estimator.h"

#include <algorithm>
#include <cmath>

namespace ft {

Estimate TruthEstimator::estimate(const Measurement&) {
  const Truth truth = source_.truth();
  Estimate e;
  e.x = truth.x;
  if (fixed_params_) {
    e.p = ParamVec::Ones();
  } else {
    // mu is undefined (NaN) where the steering angle is small: hold the last defined value. The
    // physical tractor's per-interval slip can leave any sensible range while it slides; what
    // reaches the controller is clamped to [0.1, 1.5], which keeps the steering's sign.
    if (std::isfinite(truth.mu)) last_mu_ = truth.mu;
    const double kappa = std::isfinite(truth.kappa) ? truth.kappa : 1.0;
    e.p = ParamVec(std::clamp(kappa, 0.1, 1.5), std::clamp(last_mu_, 0.1, 1.5));
  }
  e.u1_hat_mps = truth.u1_mps;
  return e;
}

EstimatorComponent truthEstimatorComponent() {
  EstimatorComponent c;
  c.name = "truth";
  c.description = "the plant's true state and slip passed through, to judge a controller alone";
  c.make = [](const ScenarioReader&, const EstimatorContext& ctx) -> std::unique_ptr<Estimator> {
    return std::make_unique<TruthEstimator>(ctx.truth, ctx.fixed_params);
  };
  return c;
}

}  // namespace ft
