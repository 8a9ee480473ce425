#pragma once
// The NMPC as the loop's Controller: the time-based reference fills the node references, the
// estimate becomes z0 = (x_hat, p_hat), and the preparation phase runs after the command is out.

#include "controller/controller_registry.h"
#include "controller/nmpc.h"
#include "controller/reference.h"
#include "engine/interfaces.h"

namespace ft {

class NmpcController final : public Controller {
 public:
  /// @param fixed_params use kappa = mu = 1 whatever the estimate says (the ablation).
  NmpcController(const KinematicModel& model, const NmpcOptions& options,
                 const Reference& reference, bool fixed_params);

  std::string name() const override { return "nmpc"; }
  Command feedback(const Estimate& estimate, double t_s) override;
  void prepare(double t_next_s) override;
  bool hasPhases() const override { return true; }
  SolverHealth health() const override { return health_; }

  const Nmpc& nmpc() const { return nmpc_; }

 private:
  void fillReferences(double t_s);

  Nmpc nmpc_;
  const Reference& reference_;
  bool fixed_params_;
  bool initialized_ = false;
  SolverHealth health_;
};

/// The NMPC's options from the scenario (nmpc.*, Ts). Throws ScenarioError naming the key when the
/// speed bounds cross.
NmpcOptions nmpcOptionsFrom(const ScenarioReader& sc);

/// The NMPC's registration: its keys (nmpc.*) and factory.
ControllerComponent nmpcComponent();

}  // namespace ft
