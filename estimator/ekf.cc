#include "estimator/ekf.h"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "estimator/mhe_estimator.h"

namespace ft {

Ekf::Ekf(const KinematicModel& model, const EkfOptions& options, bool fixed_params)
    : model_(model),
      options_(options),
      fixed_params_(fixed_params),
      integrator_(model_, options.sample_period_s, options.integrator_steps) {
  W_ = options_.w_update.asDiagonal();
  U_.diagonal() << options_.wheel_speed_sigma_mps * options_.wheel_speed_sigma_mps,
      options_.steer_rate_sigma_radps * options_.steer_rate_sigma_radps;
  v_ << options_.gps_sigma_m * options_.gps_sigma_m, options_.gps_sigma_m * options_.gps_sigma_m,
      options_.steer_angle_sigma_rad * options_.steer_angle_sigma_rad;
}

void Ekf::holdParams() {
  if (!fixed_params_) return;
  P_.bottomRows<kNp>().setZero();
  P_.rightCols<kNp>().setZero();
}

void Ekf::initialize(const AugVec& z0, const MatZZ& P0) {
  z_ = z0;
  P_ = P0;
  nis_ = 0.0;
  holdParams();
}

void Ekf::predict(const ControlVec& u_meas) {
  AugVec z_next;
  MatZZ A;
  MatZU B;
  integrator_.integrate(z_, u_meas, z_next, A, B);
  z_ = z_next;
  MatZZ P = A * P_ * A.transpose();
  P.noalias() += B * U_ * B.transpose();
  P += W_;
  if (std::abs(u_meas(Ix::u1)) < options_.standing_speed_mps) {
    P(Ix::kappa, Ix::kappa) -= W_(Ix::kappa, Ix::kappa);
    P(Ix::mu, Ix::mu) -= W_(Ix::mu, Ix::mu);
  }
  P_ = 0.5 * (P + P.transpose());
  holdParams();
}

void Ekf::update(const Vec3& y_state, bool gps_valid) {
  Vec3 h;
  MatYZ H;
  model_.hStateWithJacobian(z_, h, H);
  Vec3 nu = y_state - h;
  if (!gps_valid) {
    H.topRows<2>().setZero();
    nu.head<2>().setZero();
  }
  const Eigen::Matrix3d V = v_.asDiagonal();
  const Eigen::Matrix3d S = H * P_ * H.transpose() + V;
  const Eigen::Matrix3d S_inv = S.inverse();
  const Eigen::Matrix<double, kNz, kNyState> K = P_ * H.transpose() * S_inv;
  z_.noalias() += K * nu;
  const MatZZ IKH = MatZZ::Identity() - K * H;
  MatZZ P = IKH * P_ * IKH.transpose();
  P.noalias() += K * V * K.transpose();
  P_ = 0.5 * (P + P.transpose());
  nis_ = nu.dot(S_inv * nu);
  holdParams();
}

EkfEstimator::EkfEstimator(const KinematicModel& model, const EkfOptions& options,
                           bool fixed_params, const TerrainCompensationOptions& terrain,
                           const GyroHeadingOptions& gyro_heading,
                           const GyroSteeringOptions& gyro_steering)
    : model_(model),
      options_(options),
      ekf_(model, options, fixed_params),
      course_(options.startup),
      terrain_(terrain),
      gyro_heading_(gyro_heading),
      gyro_steering_(gyro_steering, model.wheelbase_m()) {}

Estimate EkfEstimator::estimate(const Measurement& y) {
  if (y.gps_valid) last_fix_ = y.gps_W_m;
  const Eigen::Vector2d c_B = terrain_.update(y, ekf_.state()(Ix::kappa) * y.u1_mps);
  if (!started_) {
    if (!course_.add(y)) {
      const double beta = options_.startup.heading_guess_rad;
      Estimate e;
      e.x = stateFromFix(last_fix_, beta, y.delta_rad, model_.antenna_offset_m());
      e.u1_hat_mps = y.u1_mps;
      e.valid = false;
      health_ = EstimatorHealth{};
      return e;
    }
    const double beta = course_.heading_rad();
    const AugVec z0 = augStateFromFix(TerrainCompensation::apply(y.gps_W_m, c_B, beta), beta,
                                      y.delta_rad, model_.antenna_offset_m());
    const MatZZ P0 = options_.prior_sigma.cwiseAbs2().asDiagonal();
    ekf_.initialize(z0, P0);
    started_ = true;
  } else {
    ekf_.predict(ControlVec(y.u1_mps, y.u2_radps));
    // The correction rotates with the predicted heading, the best one before the update.
    const Eigen::Vector2d fix = TerrainCompensation::apply(y.gps_W_m, c_B, ekf_.state()(Ix::beta));
    ekf_.update(Vec3(fix.x(), fix.y(), y.delta_rad), y.gps_valid);
  }
  const AugVec& z = ekf_.state();
  Estimate e;
  e.x = z.head<kNx>();
  const ParamVec p_raw = z.tail<kNp>();
  e.p = p_raw.cwiseMax(options_.safety_min).cwiseMin(options_.safety_max);
  e.x(Ix::beta) =
      gyro_heading_.update(y, e.x(Ix::beta), terrain_.roll_rad(), terrain_.pitch_rad());
  e.p(Ix::p_mu) =
      gyro_steering_.update(y, e.p(Ix::p_mu), e.p(Ix::p_kappa), terrain_.roll_rad(),
                            terrain_.pitch_rad(), options_.safety_min, options_.safety_max);
  e.u1_hat_mps = y.u1_mps;
  e.valid = true;
  health_.qp_status = 0;
  health_.qp_iterations = 0;
  health_.chi2 = ekf_.nis();
  health_.p_raw = p_raw;
  health_.param_out_of_bounds =
      (p_raw.array() < options_.param_min).any() || (p_raw.array() > options_.param_max).any();
  return e;
}

EkfOptions ekfOptionsFrom(const ScenarioReader& sc) {
  const MheOptions m = mheOptionsFrom(sc);
  EkfOptions o;
  o.sample_period_s = m.sample_period_s;
  o.integrator_steps = m.integrator_steps;
  o.gps_sigma_m = m.gps_sigma_m;
  o.steer_angle_sigma_rad = m.steer_angle_sigma_rad;
  o.wheel_speed_sigma_mps = m.wheel_speed_sigma_mps;
  o.steer_rate_sigma_radps = m.steer_rate_sigma_radps;
  o.param_min = m.param_min;
  return o;
}

EstimatorComponent ekfComponent() {
  EstimatorComponent c;
  c.name = "ekf";
  c.description = "extended Kalman filter of the same augmented state, the baseline of Sec. 6";
  c.keys = terrainCompensationKeys();
  for (KeySpec& k : gyroHeadingKeys()) c.keys.push_back(std::move(k));
  for (KeySpec& k : gyroSteeringKeys()) c.keys.push_back(std::move(k));
  c.make = [](const ScenarioReader& sc, const EstimatorContext& ctx) -> std::unique_ptr<Estimator> {
    return std::make_unique<EkfEstimator>(ctx.model, ekfOptionsFrom(sc), ctx.fixed_params,
                                          terrainCompensationOptionsFrom(sc),
                                          gyroHeadingOptionsFrom(sc), gyroSteeringOptionsFrom(sc));
  };
  return c;
}

}  // namespace ft
