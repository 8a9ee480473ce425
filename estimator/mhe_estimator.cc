#include "estimator/mhe_estimator.h"

#include <memory>

namespace ft {

MheEstimator::MheEstimator(const KinematicModel& model, const MheOptions& options,
                           bool fixed_params, const TerrainCompensationOptions& terrain,
                           const GyroHeadingOptions& gyro_heading,
                           const GyroSteeringOptions& gyro_steering)
    : model_(model),
      options_(options),
      mhe_(model, options, fixed_params),
      course_(options.startup),
      buffer_(options.horizon + 1),
      terrain_(terrain),
      correction_(options.horizon + 1, Eigen::Vector2d::Zero()),
      gyro_heading_(gyro_heading),
      gyro_steering_(gyro_steering, model.wheelbase_m()) {}

Estimate MheEstimator::standing(const Measurement& y) {
  if (y.gps_valid) last_fix_ = y.gps_W_m;
  const double beta = options_.startup.heading_guess_rad;
  Estimate e;
  e.x = stateFromFix(last_fix_, beta, y.delta_rad, model_.antenna_offset_m());
  e.p = ParamVec::Ones();
  e.u1_hat_mps = y.u1_mps;
  e.valid = false;
  solver_health_pending_ = false;
  health_ = EstimatorHealth{};
  health_.qp_status = static_cast<int>(ocp::QpStatus::kNotFactorized);
  return e;
}

void MheEstimator::startWindow() {
  const int size = static_cast<int>(buffer_.size());
  int first = (head_ - buffered_ + size) % size;
  // The window starts at the oldest buffered sample with a valid fix (the latest one has one).
  while (!buffer_[first].gps_valid) first = (first + 1) % size;
  const Measurement& y0 = buffer_[first];
  const double beta = course_.heading_rad();
  const AugVec z0 =
      augStateFromFix(TerrainCompensation::apply(y0.gps_W_m, correction_[first], beta), beta,
                      y0.delta_rad, model_.antenna_offset_m());
  const MatZZ P0_root = options_.prior_sigma.cwiseInverse().asDiagonal();
  mhe_.start(z0, z0, P0_root);
  for (int k = first;; k = (k + 1) % size) {
    const Measurement& y = buffer_[k];
    if (k != first) mhe_.prepare(ControlVec(y.u1_mps, y.u2_radps));
    const Eigen::Vector2d fix = TerrainCompensation::apply(y.gps_W_m, correction_[k], beta);
    mhe_.feedback(Vec3(fix.x(), fix.y(), y.delta_rad), y.gps_valid,
                  ControlVec(y.u1_mps, y.u2_radps));
    if ((k + 1) % size == head_) break;
  }
  started_ = true;
}

Estimate MheEstimator::estimate(const Measurement& y) {
  const Eigen::Vector2d c_B = terrain_.update(y, last_kappa_ * y.u1_mps);
  if (!started_) {
    buffer_[head_] = y;
    correction_[head_] = c_B;
    head_ = (head_ + 1) % static_cast<int>(buffer_.size());
    buffered_ = std::min(buffered_ + 1, static_cast<int>(buffer_.size()));
    if (!course_.add(y)) return standing(y);
    startWindow();
  } else {
    const Eigen::Vector2d fix = TerrainCompensation::apply(y.gps_W_m, c_B, last_beta_rad_);
    mhe_.feedback(Vec3(fix.x(), fix.y(), y.delta_rad), y.gps_valid,
                  ControlVec(y.u1_mps, y.u2_radps));
  }
  const AugVec& z = mhe_.estimate();
  Estimate e;
  e.x = z.head<kNx>();
  e.p = z.tail<kNp>();
  e.u1_hat_mps = mhe_.latestInput()(Ix::u1);
  e.valid = true;
  last_beta_rad_ = e.x(Ix::beta);
  last_kappa_ = e.p(Ix::p_kappa);
  e.x(Ix::beta) =
      gyro_heading_.update(y, e.x(Ix::beta), terrain_.roll_rad(), terrain_.pitch_rad());
  solver_health_pending_ = true;
  health_.p_raw = e.p;
  const double tol = 1e-9;
  health_.param_out_of_bounds = (e.p.array() < options_.param_min - tol).any() ||
                                (e.p.array() > options_.param_max + tol).any();
  e.p(Ix::p_mu) =
      gyro_steering_.update(y, e.p(Ix::p_mu), e.p(Ix::p_kappa), terrain_.roll_rad(),
                            terrain_.pitch_rad(), options_.param_min, options_.param_max);
  return e;
}

void MheEstimator::refreshSolverHealth() const {
  if (!solver_health_pending_) return;
  solver_health_pending_ = false;
  const MheStats& s = mhe_.stats();
  health_.qp_status = static_cast<int>(s.qp_status);
  health_.qp_iterations = s.qp_iterations;
  health_.chi2 = s.chi2;
}

void MheEstimator::prepare(const Command& issued) {
  refreshSolverHealth();
  if (!started_) return;
  const ControlVec u =
      issued.brake ? ControlVec::Zero() : ControlVec(issued.u1_mps, issued.u2_radps);
  mhe_.prepare(u);
}

MheOptions mheOptionsFrom(const ScenarioReader& sc) {
  MheOptions o;
  o.horizon = static_cast<int>(sc.getInt("mhe.horizon"));
  o.sample_period_s = sc.getDouble("sample.period_s");
  o.integrator_steps = static_cast<int>(sc.getInt("nmpc.integrator_steps"));
  o.gps_sigma_m = sc.getDouble("sensors.gps.sigma_m");
  o.steer_angle_sigma_rad = sc.getDouble("sensors.steer_angle.sigma_rad");
  o.wheel_speed_sigma_mps = sc.getDouble("sensors.wheel_speed.sigma_mps");
  o.steer_rate_sigma_radps = sc.getDouble("sensors.steer_rate.sigma_radps");
  o.param_min = sc.getDouble("mhe.param_min");
  o.param_max = sc.getDouble("mhe.param_max");
  o.levenberg_marquardt_params = sc.getDouble("mhe.param_damping");
  o.mu_heuristic_factor = sc.getDouble("mhe.mu_heuristic_factor");
  o.max_qp_iterations = static_cast<int>(sc.getInt("mhe.max_qp_iterations"));
  o.defer_inverse = sc.getBool("mhe.defer_inverse");
  o.polynomial_trig = sc.getBool("mhe.polynomial_trig");
  for (const char* key : {"sensors.gps.sigma_m", "sensors.steer_angle.sigma_rad",
                          "sensors.wheel_speed.sigma_mps", "sensors.steer_rate.sigma_radps"}) {
    if (!(sc.getDouble(key) > 0.0)) {
      throw ScenarioError("scenario", key,
                          std::string("key '") + key +
                              "': the MHE weighs measurements by 1/sigma^2, so every sensor "
                              "sigma must be positive; found " +
                              sc.text(key) +
                              " (use sensors.noise=false for noise-free measurements)");
    }
  }
  return o;
}

// mhe.param_damping. On the Bullet tractor the window's p otherwise follows what the kinematic
// model cannot explain (the antenna swaying 7.5 cm RMS on the roll bar over bumps, yaw kicks), and
// a dip of mu to 0.3 on a strip triples the NMPC's steering gain and sets it weaving. Paper
// scenario, 8 seeds, median strip mean: 0.28 m with 100, 0.19 m with 1e4, 0.17 m with 1e5. kappa,
// observed with a Hessian of 1e5-1e6 on a strip, still follows within seconds. On the kinematic
// plant the model is exact and the damping only slows convergence (strip median 0.062 m with 100,
// 0.081 m with 1e5), hence the kinematic preset's 100.
EstimatorComponent mheComponent() {
  using namespace keys;
  EstimatorComponent c;
  c.name = "mhe";
  c.description = "the paper's moving horizon estimator of (x, y, beta, delta, kappa, mu), Sec. 3";
  // clang-format off
  c.keys = {
    integer("mhe.horizon", 15, closed(2, 60), "MHE window M in sample intervals (16 nodes, 3 s at the paper's Ts)"),
    real("mhe.param_min", "", 0.2, closed(0.01, 0.99), "lower bound p_min of κ and μ in the MHE; below it the tractor is stuck or a sensor failed, not slipping"),
    real("mhe.param_max", "", 1.0, closed(1, 3), "upper bound of κ and μ in the MHE; 1 is the paper's geometric bound (no slip)"),
    real("mhe.param_damping", "", 1e5, closed(0, 1e9), "Levenberg-Marquardt damping on the MHE's κ, μ steps, a random walk of 1/sqrt(damping) per sample; 1e5 holds μ still against the Bullet tractor's bumps, the kinematic preset's 100 suits the exact model"),
    real("mhe.mu_heuristic_factor", "", 10.0, closed(1, 1000), "factor on μ's arrival weight when fewer than two steering readings exceed 10 deg (Sec. 6)"),
    integer("mhe.max_qp_iterations", 50, closed(1, 10000), "iteration limit of the MHE's QP solver in one sample"),
    flag("mhe.defer_inverse", false, "the QP's preparation factorizes H without inverting its factor, the estimation takes the unconstrained minimum by triangular solves and inverts only where a bound is to be added: a shorter preparation for a longer estimation; false = the inverse in every preparation"),
    flag("mhe.polynomial_trig", true, "the model's motion takes the project's own sine, cosine and tangent polynomials (within 2 ulp of the library's), four intervals of the window at a time: a shorter preparation, other bits; false = the C library's"),
  };
  // clang-format on
  for (KeySpec& k : terrainCompensationKeys()) c.keys.push_back(std::move(k));
  for (KeySpec& k : gyroHeadingKeys()) c.keys.push_back(std::move(k));
  for (KeySpec& k : gyroSteeringKeys()) c.keys.push_back(std::move(k));
  c.make = [](const ScenarioReader& sc, const EstimatorContext& ctx) -> std::unique_ptr<Estimator> {
    return std::make_unique<MheEstimator>(ctx.model, mheOptionsFrom(sc), ctx.fixed_params,
                                          terrainCompensationOptionsFrom(sc),
                                          gyroHeadingOptionsFrom(sc), gyroSteeringOptionsFrom(sc));
  };
  return c;
}

}  // namespace ft
