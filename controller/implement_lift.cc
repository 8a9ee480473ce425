#include "controller/implement_lift.h"

#include <utility>

namespace ft {

ImplementLift::ImplementLift(std::unique_ptr<Controller> inner, const Reference& reference)
    : inner_(std::move(inner)), reference_(reference) {}

Command ImplementLift::feedback(const Estimate& estimate, double t_s) {
  Command cmd = inner_->feedback(estimate, t_s);
  cmd.implement_raised = reference_.at(t_s).segment == Segment::kHeadland;
  return cmd;
}

}  // namespace ft
