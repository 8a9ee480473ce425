#pragma once
// The NMPC as the loop's Controller: the time-based reference fills the node references, the
// estimate becomes z0 = (x_hat, p_hat), and the preparation phase runs after the command is out.
//
// Offset-free tracking (stack=fieldtrack): a steady push the model does not have (gravity on a
// cross slope making the tires creep downhill) leaves the NMPC a steady offset, since Eq. 1 says
// that steering straight holds the line. The estimated lateral offset on the strips,
// e_k = (p_hat - r(t_k)) . n(t_k) with n the reference's left normal, is integrated as a vector
// in W, since the push is fixed to the field (downhill) while n turns over in every U-turn:
//   S_k = S_{k-1} - k_i Ts e_k n(t_k),   |S_k| <= S_max,
// held through the headland turns (whose time-based lag is not a sideways push), and every node
// reference of the horizon is moved by S_k, so the plan aims as far uphill as the tractor creeps
// down. k_i = 0 (the default, the paper's) leaves the references alone.

#include "controller/controller_registry.h"
#include "controller/nmpc.h"
#include "controller/reference.h"
#include "engine/interfaces.h"

namespace ft {

/// The integral of the lateral offset (offset-free tracking).
struct LateralIntegralOptions {
  double gain_1ps = 0.0;     ///< k_i [1/s], >= 0; 0 = off
  double max_shift_m = 0.3;  ///< bound of the reference shift k_i I [m], >= 0
};

/// On Model = WheelLagModel the estimate's wheel speed of the interval just ended is the
/// delivered wheel speed v_0.
template <class Model>
class NmpcControllerT final : public Controller {
 public:
  /// @param fixed_params use kappa = mu = 1 whatever the estimate says (the ablation).
  /// @param wheel_observer_gain L of the WheelSpeedObserver that gives v_0 (WheelLagModel only).
  NmpcControllerT(const Model& model, const NmpcOptions& options, const Reference& reference,
                  bool fixed_params,
                  const LateralIntegralOptions& integral = LateralIntegralOptions{},
                  double wheel_observer_gain = 1.0);

  std::string name() const override { return "nmpc"; }
  Command feedback(const Estimate& estimate, double t_s) override;
  void prepare(double t_next_s) override;
  bool hasPhases() const override { return true; }
  SolverHealth health() const override { return health_; }

  const NmpcT<Model>& nmpc() const { return nmpc_; }

 private:
  void fillReferences(double t_s);

  NmpcT<Model> nmpc_;
  const Reference& reference_;
  bool fixed_params_;
  LateralIntegralOptions integral_;
  Eigen::Vector2d shift_W_m_ = Eigen::Vector2d::Zero();  // S: the references' shift in W [m]
  WheelSpeedObserver wheel_observer_;                    // v_0 (WheelLagModel only)
  bool initialized_ = false;
  bool settled_ = false;  // the approach is over: the integral may start
  SolverHealth health_;
};

using NmpcController = NmpcControllerT<KinematicModel>;
extern template class NmpcControllerT<KinematicModel>;
extern template class NmpcControllerT<WheelLagModel>;

/// The NMPC's options from the scenario (nmpc.*, Ts). Throws ScenarioError naming the key when the
/// speed bounds cross.
NmpcOptions nmpcOptionsFrom(const ScenarioReader& sc);

/// The NMPC's registration: its keys (nmpc.*) and factory.
ControllerComponent nmpcComponent();

}  // namespace ft
