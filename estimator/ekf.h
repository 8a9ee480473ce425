#pragma once
// The EKF baseline (docs/design.md, section 7): the paper's kinematic model (Eq. 1) on the state
// augmented with the slip parameters, z = (x, y, beta, delta, kappa, mu), the same sensors and
// noise figures as the MHE, and W_update as process noise. The measured wheel speed and steering
// rate enter as inputs; their sigma enters as process noise through the input Jacobian:
//
//   predict:  z- = F(z, u_meas),  P- = A P A' + B diag(sigma_u)^2 B' + W_update
//   update:   y = h_s(z) + v,  V = diag(sigma_gps^2, sigma_gps^2, sigma_delta^2)  (Joseph form;
//             an invalid fix removes its two rows)
//
// F, A, B are the RK4 map of the MHE and its sensitivities. kappa and mu are NOT clamped inside
// the filter — that is the point of the comparison with the MHE. The estimate handed out is clamped
// only to the safety range [0.05, 1.5]: kappa <= 0 would reverse the predicted motion and mu <= 0
// the sign of the steering in the NMPC; the upper end keeps a diverging filter from asking for a
// fraction of the needed steering. health() marks whenever the raw estimate leaves [p_min, 1].
//
// Time alignment (docs/design.md, section 4): the input measured at t_k describes [t_{k-1}, t_k),
// so the prediction to t_k needs the sample of t_k; prediction and update both run in the
// estimation phase, and the EKF has no preparation phase (hasPhases() is false).

#include "engine/interfaces.h"
#include "engine/ocp/rk4_sensitivity.h"
#include "estimator/course_initializer.h"
#include "estimator/estimator_registry.h"
#include "estimator/gyro_heading.h"
#include "estimator/terrain_compensation.h"
#include "vehicle/kinematic_model.h"

namespace ft {

/// EKF options; the noise figures and W_update are the MHE's (the paper's Sec. 5).
struct EkfOptions {
  double sample_period_s = 0.2;            ///< Ts [s]
  int integrator_steps = 1;                ///< RK4 steps per interval [-]
  double gps_sigma_m = 0.03;               ///< per axis [m]
  double steer_angle_sigma_rad = 0.01745;  ///< [rad]
  double wheel_speed_sigma_mps = 0.1;      ///< input noise, u1 [m/s]
  double steer_rate_sigma_radps = 0.1;     ///< input noise, u2 [rad/s]
  /// W_update, per-sample process covariance of (x, y, beta, delta, kappa, mu)
  /// [m^2, m^2, rad^2, rad^2, 1, 1].
  AugVec w_update = (AugVec() << 10.0, 10.0, 0.1, 0.1745, 0.001, 0.25).finished();
  /// Initial standard deviations, P_0 = diag(prior_sigma)^2 [m, m, rad, rad, 1, 1].
  AugVec prior_sigma = (AugVec() << 1.0, 1.0, 0.5, 0.05, 1.0, 1.0).finished();
  double param_min = 0.2;    ///< p_min, for the out-of-bounds record only [-]
  double param_max = 1.0;    ///< p_max, for the out-of-bounds record only [-]
  double safety_min = 0.05;  ///< lower end of the handed-out kappa, mu [-]
  double safety_max = 1.5;   ///< upper end of the handed-out kappa, mu [-]
  /// No process noise on p while the measured |u1| is below this [m/s] (p held at standstill).
  double standing_speed_mps = 0.05;
  StartupOptions startup;  ///< heading from the GPS course, as the MHE
};

/// The filter itself (no start-up logic).
class Ekf {
 public:
  using Integrator = ocp::Rk4Sensitivity<KinematicModel>;

  /// @param fixed_params kappa = mu held at their initial values with zero covariance.
  Ekf(const KinematicModel& model, const EkfOptions& options, bool fixed_params = false);

  void initialize(const AugVec& z0, const MatZZ& P0);
  /// Time update over one sample period with the measured input.
  void predict(const ControlVec& u_meas);
  /// Measurement update with (gps x, gps y, delta); an invalid fix uses delta only.
  void update(const Vec3& y_state, bool gps_valid);

  const AugVec& state() const { return z_; }
  const MatZZ& covariance() const { return P_; }
  /// Normalized innovation squared of the last update [-].
  double nis() const { return nis_; }

 private:
  void holdParams();

  KinematicModel model_;
  EkfOptions options_;
  bool fixed_params_;
  Integrator integrator_;
  AugVec z_ = AugVec::Zero();
  MatZZ P_ = MatZZ::Identity();
  MatZZ W_ = MatZZ::Zero();
  Eigen::Matrix2d U_ = Eigen::Matrix2d::Zero();  // input covariance
  Vec3 v_ = Vec3::Zero();                        // measurement variances
  double nis_ = 0.0;
};

class EkfEstimator final : public Estimator {
 public:
  /// @param fixed_params kappa = mu = 1 fixed (the no-adaptation ablation).
  EkfEstimator(const KinematicModel& model, const EkfOptions& options, bool fixed_params,
               const TerrainCompensationOptions& terrain = TerrainCompensationOptions{},
               const GyroHeadingOptions& gyro_heading = GyroHeadingOptions{},
               const GyroSteeringOptions& gyro_steering = GyroSteeringOptions{});

  std::string name() const override { return "ekf"; }
  Estimate estimate(const Measurement& y) override;
  void prepare(const Command&) override {}
  EstimatorHealth health() const override { return health_; }

  const Ekf& ekf() const { return ekf_; }

 private:
  KinematicModel model_;
  EkfOptions options_;
  Ekf ekf_;
  CourseInitializer course_;
  TerrainCompensation terrain_;
  GyroHeading gyro_heading_;
  GyroSteering gyro_steering_;
  bool started_ = false;
  Eigen::Vector2d last_fix_ = Eigen::Vector2d::Zero();
  EstimatorHealth health_;
};

/// The EKF's options from the scenario: the MHE's weights and bounds, so both see the same noise.
EkfOptions ekfOptionsFrom(const ScenarioReader& sc);

/// The EKF's registration: the terrain compensation's keys (shared with the MHE); it reads the
/// MHE's sensor weights and bounds.
EstimatorComponent ekfComponent();

}  // namespace ft
