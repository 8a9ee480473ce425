#include "controller/nmpc_controller.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

namespace ft {
namespace {

/// Offset within which the approach from the start pose counts as over [m].
constexpr double kSettledOffset_m = 0.1;

// The observer's time constant: the model's lag (the paper's model has none; its observer is
// never read).
double lagOf(const KinematicModel&) { return 1.0; }
double lagOf(const WheelLagModel& m) { return m.lag_s(); }

}  // namespace

template <class Model>
NmpcControllerT<Model>::NmpcControllerT(const Model& model, const NmpcOptions& options,
                                        const Reference& reference, bool fixed_params,
                                        const LateralIntegralOptions& integral,
                                        double wheel_observer_gain)
    : nmpc_(model, options),
      reference_(reference),
      fixed_params_(fixed_params),
      integral_(integral),
      wheel_observer_(lagOf(model), options.sample_period_s, wheel_observer_gain) {}

template <class Model>
void NmpcControllerT<Model>::fillReferences(double t_s) {
  auto& refs = nmpc_.references();
  auto& headings = nmpc_.referenceHeadings();
  const double Ts = nmpc_.options().sample_period_s;
  const double t_end = reference_.duration_s();
  const ReferencePoint last = reference_.at(t_end);
  const double v_end = reference_.at(std::max(0.0, t_end - Ts)).speed_mps;
  for (int i = 0; i <= nmpc_.horizon(); ++i) {
    const double t = t_s + i * Ts;
    if (t <= t_end) {
      const ReferencePoint r = reference_.at(t);
      refs(0, i) = r.x_m + shift_W_m_.x();
      refs(1, i) = r.y_m + shift_W_m_.y();
      headings(i) = r.heading_rad;
    } else {
      // Past its end the reference goes on along its last tangent at its last speed, so the
      // horizon never sees a reference that stops dead (the run ends at the reference's end).
      const double ds = v_end * (t - t_end);
      refs(0, i) = last.x_m + ds * std::cos(last.heading_rad);
      refs(1, i) = last.y_m + ds * std::sin(last.heading_rad);
      headings(i) = last.heading_rad;
    }
  }
}

template <class Model>
Command NmpcControllerT<Model>::feedback(const Estimate& estimate, double t_s) {
  if (!estimate.valid) {
    // The estimator has no heading yet (it needs the tractor to move to see its course): drive
    // straight ahead at the reference's speed rather than steer on a guess, so the time-based
    // reference does not run away meanwhile; the NMPC starts with the first valid estimate.
    health_ = SolverHealth{};
    wheel_observer_.reset();
    return Command{reference_.at(t_s).speed_mps, 0.0, false};
  }
  const ParamVec p = fixed_params_ ? ParamVec::Ones() : estimate.p;
  typename NmpcT<Model>::Vz z0;
  if constexpr (std::is_same_v<Model, KinematicModel>) {
    z0 = augment(estimate.x, p);
  } else {
    z0 = Model::state(estimate.x, wheel_observer_.update(estimate.u1_hat_mps), p);
  }
  if (integral_.gain_1ps > 0.0) {
    const ReferencePoint r = reference_.at(t_s);
    const Eigen::Vector2d n(-std::sin(r.heading_rad), std::cos(r.heading_rad));
    const double e = (estimate.x(Ix::x) - r.x_m) * n.x() + (estimate.x(Ix::y) - r.y_m) * n.y();
    // The integral is for a steady push, not for the approach from the start pose: it starts once
    // the estimated offset has first come within kSettledOffset_m of the path (integrating the
    // approach's tail overshoots the first strip by 4 cm on the cross slope, docs/results.md).
    if (std::abs(e) < kSettledOffset_m) settled_ = true;
    if (r.segment == Segment::kStrip && settled_) {
      shift_W_m_ -= integral_.gain_1ps * nmpc_.options().sample_period_s * e * n;
      const double norm = shift_W_m_.norm();
      if (norm > integral_.max_shift_m) shift_W_m_ *= integral_.max_shift_m / norm;
    }
  }
  if (!initialized_) {
    // The first sample has no preparation before it: build the guess now.
    nmpc_.initialize(z0, reference_.at(t_s).speed_mps);
    fillReferences(t_s);
    nmpc_.prepare(false);
    initialized_ = true;
  }
  const Command cmd = nmpc_.feedback(z0, estimate.u1_hat_mps);
  if constexpr (!std::is_same_v<Model, KinematicModel>) {
    if (cmd.brake) {
      wheel_observer_.reset();
    } else {
      wheel_observer_.commanded(cmd.u1_mps);
    }
  }
  const NmpcStats& s = nmpc_.stats();
  health_.qp_status = static_cast<int>(s.qp_status);
  health_.qp_iterations = s.qp_iterations;
  health_.active_constraints = s.active_constraints;
  health_.step_norm = s.step_norm;
  health_.fallback = s.fallback;
  health_.safe_stop = s.safe_stop;
  health_.slack_rad = s.slack_rad;
  double max_u2 = 0.0;
  for (const ControlVec& u : nmpc_.controls()) max_u2 = std::max(max_u2, std::abs(u(Ix::u2)));
  health_.plan_max_abs_delta_rad = s.plan_max_abs_delta_rad;
  health_.plan_max_abs_u2_radps = max_u2;
  return cmd;
}

template <class Model>
void NmpcControllerT<Model>::prepare(double t_next_s) {
  fillReferences(t_next_s);
  nmpc_.prepare(true);
}

template class NmpcControllerT<KinematicModel>;
template class NmpcControllerT<WheelLagModel>;

NmpcOptions nmpcOptionsFrom(const ScenarioReader& sc) {
  NmpcOptions o;
  o.horizon = static_cast<int>(sc.getInt("nmpc.horizon"));
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.integrator_steps = static_cast<int>(sc.getInt("nmpc.integrator_steps"));
  o.weight_x = sc.getDouble("nmpc.weight_x");
  o.weight_y = sc.getDouble("nmpc.weight_y");
  o.weight_u1 = sc.getDouble("nmpc.weight_u1");
  o.weight_u2 = sc.getDouble("nmpc.weight_u2");
  o.terminal_weight_x = sc.getDouble("nmpc.terminal_weight_x");
  o.terminal_weight_y = sc.getDouble("nmpc.terminal_weight_y");
  o.lateral_weight_factor = sc.getDouble("nmpc.lateral_weight_factor");
  if (o.lateral_weight_factor != 1.0) {
    // The path frame's weights are w along and f w across: one w for x and y, or the error's
    // weight would depend on how the field lies on the map.
    for (const auto& [x, y] :
         {std::pair<const char*, const char*>{"nmpc.weight_x", "nmpc.weight_y"},
          {"nmpc.terminal_weight_x", "nmpc.terminal_weight_y"}}) {
      if (sc.getDouble(x) != sc.getDouble(y)) {
        throw ScenarioError("scenario", y,
                            std::string(y) + " must equal " + x + " (" + sc.text(x) +
                                ") when nmpc.lateral_weight_factor is not 1 (" +
                                sc.text("nmpc.lateral_weight_factor") + "), found " + sc.text(y));
      }
    }
  }
  o.steer_rate_max_radps = sc.getRadians("nmpc.steer_rate_max_degps");
  o.steer_angle_max_rad = sc.getRadians("nmpc.steer_angle_max_deg");
  o.speed_min_mps = sc.getDouble("nmpc.speed_min_mps");
  o.speed_max_mps = sc.getDouble("nmpc.speed_max_mps");
  o.soft_penalty = sc.getDouble("nmpc.soft_penalty");
  o.levenberg_marquardt = sc.getDouble("nmpc.levenberg_marquardt");
  o.max_qp_iterations = static_cast<int>(sc.getInt("nmpc.max_qp_iterations"));
  o.riccati_step = sc.getBool("nmpc.riccati_step");
  o.polynomial_trig = sc.getBool("nmpc.polynomial_trig");
  o.warm_start_qp = sc.getBool("nmpc.warm_start_qp");
  o.max_failures = o.horizon;
  if (o.speed_min_mps > o.speed_max_mps) {
    throw ScenarioError("scenario", "nmpc.speed_min_mps",
                        "nmpc.speed_min_mps must not exceed nmpc.speed_max_mps (" +
                            sc.text("nmpc.speed_max_mps") + " m/s), found " +
                            sc.text("nmpc.speed_min_mps"));
  }
  return o;
}

ControllerComponent nmpcComponent() {
  using namespace keys;
  ControllerComponent c;
  c.name = "nmpc";
  c.description = "the paper's nonlinear MPC on the kinematic slip model, Sec. 4";
  // clang-format off
  c.keys = {
    integer("nmpc.horizon", 15, closed(2, 60), "prediction horizon N, in sample periods (Sec. 4.1)"),
    real("nmpc.weight_x", "1/m^2", 1.0, closed(0, 1e6), "stage weight on the x position error (D of Eq. 5)"),
    real("nmpc.weight_y", "1/m^2", 1.0, closed(0, 1e6), "stage weight on the y position error (D of Eq. 5)"),
    real("nmpc.weight_u1", "s^2/m^2", 5.0, closed(0, 1e6), "stage weight on the wheel speed's deviation from the MHE's estimate"),
    real("nmpc.weight_u2", "s^2/rad^2", 5.0, closed(0, 1e6), "stage weight on the steering rate"),
    real("nmpc.terminal_weight_x", "1/m^2", 10.0, closed(0, 1e6), "terminal weight on the x position error (E of Eq. 5)"),
    real("nmpc.terminal_weight_y", "1/m^2", 10.0, closed(0, 1e6), "terminal weight on the y position error (E of Eq. 5)"),
    real("nmpc.lateral_weight_factor", "", 1.0, closed(0.01, 100), "the position error weighted in the reference's path frame: across the path f times along it (f w against w, w = weight_x = weight_y); 1 = the paper's D and E"),
    real("nmpc.speed_min_mps", "m/s", 0.0, closed(-5, 10), "lower bound on the wheel speed u1"),
    real("nmpc.soft_penalty", "1/rad", 1000.0, closed(0, 1e9), "exact-penalty weight on the steering-angle slack"),
    real("nmpc.levenberg_marquardt", "", 0.0, closed(0, 1e6), "Levenberg-Marquardt term added to the Gauss-Newton Hessian's diagonal"),
    integer("nmpc.max_qp_iterations", 400, closed(1, 10000), "iteration limit of the QP solver in one sample (at N = 30 a run's start takes up to 121-159)"),
    flag("nmpc.riccati_step", true, "the step by a Riccati recursion while no constraint but the steering slack's bound is active, the dense QP (full condensing) where one is; false = the dense QP every sample, as the paper"),
    flag("nmpc.polynomial_trig", true, "the prediction model's motion takes the project's own sine, cosine and tangent polynomials (within 2 ulp of the library's), four intervals of the horizon at a time on the kinematic model: a shorter preparation, other bits; false = the C library's"),
    flag("nmpc.warm_start_qp", true, "the dense QP's solve starts from the last sample's working set, added to the factorization in the preparation: a run's catch-up on its speed and steering-rate bounds then takes a few iterations instead of one per active bound; the same solutions to the QP's tolerances, other bits; false = every solve from the unconstrained minimum, as the paper's"),
    real("nmpc.lateral_integral_gain_1ps", "1/s", 0.0, closed(0, 10), "offset-free tracking: gain k_i of the estimated lateral offset's integral that shifts the references sideways; 0 = off (the paper's)"),
    real("nmpc.lateral_integral_max_m", "m", 0.3, closed(0, 5), "offset-free tracking: bound of the references' sideways shift"),
    real("nmpc.wheel_observer_gain", "", 1.0, aboveUpTo(0, 1), "the wheel-speed loop in the prediction model: gain L by which a wheel-speed reading corrects the lag's prediction of v_0"),
    real("nmpc.wheel_lag_s", "s", 0.0, closed(0, 10), "the wheel-speed loop in the prediction model: time constant tau of the delivered wheel speed v' = (u1 - v)/tau, v_0 from the wheel-speed observer; 0 = Eq. 1's wheel speed as commanded (the paper's)"),
  };
  // clang-format on
  // What `fieldtrack tune` searches: the input weights and the path frame's lateral factor
  // against the paper's position weights of 1 (scaling every weight together leaves the optimum
  // where it is; x and y stay equal, so that a tuning does not depend on how the field lies on the
  // map).
  c.tunable_keys = {"nmpc.weight_u1", "nmpc.weight_u2", "nmpc.lateral_weight_factor"};
  c.make = [](const ScenarioReader& sc,
              const ControllerContext& ctx) -> std::unique_ptr<Controller> {
    LateralIntegralOptions integral;
    integral.gain_1ps = sc.getDouble("nmpc.lateral_integral_gain_1ps");
    integral.max_shift_m = sc.getDouble("nmpc.lateral_integral_max_m");
    const double lag_s = sc.getDouble("nmpc.wheel_lag_s");
    if (lag_s > 0.0) {
      return std::make_unique<NmpcControllerT<WheelLagModel>>(
          WheelLagModel(ctx.model.wheelbase_m(), lag_s), nmpcOptionsFrom(sc), ctx.reference,
          ctx.fixed_params, integral, sc.getDouble("nmpc.wheel_observer_gain"));
    }
    return std::make_unique<NmpcController>(ctx.model, nmpcOptionsFrom(sc), ctx.reference,
                                            ctx.fixed_params, integral,
                                            sc.getDouble("nmpc.wheel_observer_gain"));
  };
  return c;
}

}  // namespace ft
