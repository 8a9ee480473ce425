#pragma once
// `--set estimator=truth`: hands the controller the plant's true state, so the controller can be
// judged alone. The speed estimate is the realized wheel speed over the last interval. It reads
// the truth from a source of its own (the plant); the loop hands every estimator measurements
// only.

#include "engine/interfaces.h"
#include "estimator/estimator_registry.h"

namespace ft {

class TruthEstimator final : public Estimator {
 public:
  /// @param source       the plant (or anything else that knows the truth at the last sample)
  /// @param fixed_params hand kappa = mu = 1 instead of the truth (the no-adaptation ablation).
  TruthEstimator(const TruthSource& source, bool fixed_params)
      : source_(source), fixed_params_(fixed_params) {}
  std::string name() const override { return "truth"; }
  Estimate estimate(const Measurement& y) override;
  void prepare(const Command&) override {}

 private:
  const TruthSource& source_;
  bool fixed_params_;
  double last_mu_ = 1.0;
};

/// The `truth` estimator's registration (no keys of its own).
EstimatorComponent truthEstimatorComponent();

}  // namespace ft
