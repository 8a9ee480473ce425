#pragma once
// What every estimator is wrapped in (docs/design.md, section 2, "Safe stops"): a reading that is
// not finite never reaches it, and an estimate that is not finite never leaves it.
//   - a GPS fix with a non-finite position is an invalid fix (at the last finite position);
//   - a non-finite potentiometer, wheel-speed or steering-rate reading is replaced by that
//     sensor's last finite reading (0 before the first);
//   - a non-finite estimate is replaced by the last finite one, marked not valid
//     (Estimate::valid), so the controller falls back to driving without it.
// Finite measurements pass untouched, so a run without such faults is bit for bit the same.

#include <memory>

#include "engine/interfaces.h"

namespace ft {

class MeasurementGuard final : public Estimator {
 public:
  explicit MeasurementGuard(std::unique_ptr<Estimator> inner);

  std::string name() const override { return inner_->name(); }
  Estimate estimate(const Measurement& y) override;
  void prepare(const Command& issued) override { inner_->prepare(issued); }
  bool hasPhases() const override { return inner_->hasPhases(); }
  /// The inner estimator's health, with the readings this sample rejected.
  EstimatorHealth health() const override;

 private:
  std::unique_ptr<Estimator> inner_;
  Measurement last_finite_;
  Estimate last_estimate_;
  int rejected_ = 0;
};

}  // namespace ft
