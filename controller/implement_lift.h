#pragma once
// Raising the implement in the headland turns, as farmers do: a Controller that passes every
// call to the controller it wraps and marks each command it issues at time t with
// implement_raised = (the reference at t is a headland turn). The plant takes the implement's
// draft off while the mark is set (vehicle/bullet_tractor.h); a plant without an implement
// ignores it. The wrapped controller's name, phases and health are reported unchanged.

#include <memory>
#include <string>

#include "controller/reference.h"
#include "engine/interfaces.h"

namespace ft {

class ImplementLift final : public Controller {
 public:
  /// The reference must outlive this object.
  ImplementLift(std::unique_ptr<Controller> inner, const Reference& reference);

  std::string name() const override { return inner_->name(); }
  Command feedback(const Estimate& estimate, double t_s) override;
  void prepare(double t_next_s) override { inner_->prepare(t_next_s); }
  bool hasPhases() const override { return inner_->hasPhases(); }
  SolverHealth health() const override { return inner_->health(); }

 private:
  std::unique_ptr<Controller> inner_;
  const Reference& reference_;
};

}  // namespace ft
