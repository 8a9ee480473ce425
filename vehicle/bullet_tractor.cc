#include "vehicle/bullet_tractor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/angles.h"
#include "vehicle/actuators.h"
#include "vehicle/kinematic_model.h"

namespace ft {
namespace {

/// Below this travel speed the interval statistics leave mu undefined (NaN, mu delta 0) [m/s].
constexpr double kMinAlongSpeed_mps = 0.05;
/// kappa needs this much wheel travel in the interval [m].
constexpr double kMinWheelTravel_m = 1e-4;

void require(bool ok, const char* option, const std::string& expected, double found) {
  if (!ok) {
    throw std::invalid_argument(std::string("tractor option ") + option + ": expected " + expected +
                                ", found " + std::to_string(found));
  }
}

void validateTire(const TireOptions& t, const char* which) {
  const std::string w(which);
  require(t.radius_m > 0.05, (w + ".radius_m").c_str(), "> 0.05", t.radius_m);
  require(t.width_m > 0.0, (w + ".width_m").c_str(), "> 0", t.width_m);
  require(t.radial_stiffness_npm > 0.0, (w + ".radial_stiffness_npm").c_str(), "> 0",
          t.radial_stiffness_npm);
  require(t.spin_inertia_kgm2 > 0.0, (w + ".spin_inertia_kgm2").c_str(), "> 0",
          t.spin_inertia_kgm2);
  require(t.relaxation_length_m > 0.0, (w + ".relaxation_length_m").c_str(), "> 0",
          t.relaxation_length_m);
}

void validate(const TractorOptions& o) {
  require(o.wheelbase_m > 0.3, "wheelbase_m", "> 0.3", o.wheelbase_m);
  require(o.mass_kg > 0.0, "mass_kg", "> 0", o.mass_kg);
  require(o.cg_ahead_of_rear_axle_m > 0.0 && o.cg_ahead_of_rear_axle_m < o.wheelbase_m,
          "cg_ahead_of_rear_axle_m", "in (0, wheelbase_m)", o.cg_ahead_of_rear_axle_m);
  require(o.inertia_roll_kgm2 > 0 && o.inertia_pitch_kgm2 > 0 && o.inertia_yaw_kgm2 > 0,
          "inertia_*_kgm2", "> 0",
          std::min({o.inertia_roll_kgm2, o.inertia_pitch_kgm2, o.inertia_yaw_kgm2}));
  validateTire(o.front, "front");
  validateTire(o.rear, "rear");
  require(o.driveline.pedal_lag_s > 0.0, "driveline.pedal_lag_s", "> 0", o.driveline.pedal_lag_s);
  require(o.steering.lag_s > 0.0, "steering.lag_s", "> 0", o.steering.lag_s);
  require(o.slip_speed_eps_mps > 0.0, "slip_speed_eps_mps", "> 0", o.slip_speed_eps_mps);
  require(o.bristle_damping_fade_mps > 0.0, "bristle_damping_fade_mps", "> 0",
          o.bristle_damping_fade_mps);
  require(o.rolling_resistance_fade_mps > 0.0, "rolling_resistance_fade_mps", "> 0",
          o.rolling_resistance_fade_mps);
  require(o.actuation_period_s > 0.0, "actuation_period_s", "> 0", o.actuation_period_s);
  require(o.implement.fade_speed_mps > 0.0, "implement.fade_speed_mps", "> 0",
          o.implement.fade_speed_mps);
  require(o.sensors.gps.multipath_tau_s > 0.0, "sensors.gps.multipath_tau_s", "> 0",
          o.sensors.gps.multipath_tau_s);
}

const TractorOptions& validated(const TractorOptions& o) {
  validate(o);
  return o;
}

TireContact tireContact(const TractorOptions& o, const TractorGeometry& g, int i) {
  const TireOptions& tire = i < kRL ? o.front : o.rear;
  TireContactNumerics numerics;
  numerics.slip_speed_eps_mps = o.slip_speed_eps_mps;
  numerics.bristle_damping_nspm = o.bristle_damping_nspm;
  numerics.bristle_damping_fade_mps = o.bristle_damping_fade_mps;
  numerics.rolling_resistance_fade_mps = o.rolling_resistance_fade_mps;
  const ContactArc arc(tire.radius_m, o.contact_samples, o.contact_arc_half_angle_rad,
                       o.envelope_smoothing_m);
  return TireContact(tire, numerics, arc, g.static_load_n[i]);
}

// The chassis at rest at x0: the tires at their static deflections on the contact envelopes under
// the four hubs — the rear axle's heights set the chassis roll, the axles' mean heights its pitch —
// so that the tractor starts at rest instead of bouncing off a bump.
std::unique_ptr<BulletChassis> chassisAtRest(const TractorOptions& o, const TractorGeometry& g,
                                             const std::array<TireContact, 4>& tires,
                                             const Terrain& terrain, const StateVec& x0) {
  const double l = o.wheelbase_m;
  const double beta = x0(Ix::beta);
  const Eigen::Vector3d heading(std::cos(beta), std::sin(beta), 0.0);
  const Eigen::Vector3d left(-std::sin(beta), std::cos(beta), 0.0);
  const Eigen::Vector3d p_xy(x0(Ix::x), x0(Ix::y), 0.0);
  const Eigen::Vector2d h_xy = heading.head<2>();
  auto nadir = [&](int i, const Eigen::Vector3d& hub_xy) {
    return tires[i].arc().ground(terrain, hub_xy, h_xy).nadir_z_m;
  };
  const double g_rl = nadir(kRL, p_xy + 0.5 * o.track_rear_m * left);
  const double g_rr = nadir(kRR, p_xy - 0.5 * o.track_rear_m * left);
  const double g_fl = nadir(kFL, p_xy + l * heading + 0.5 * o.track_front_m * left);
  const double g_fr = nadir(kFR, p_xy + l * heading - 0.5 * o.track_front_m * left);
  const double z_rear = 0.5 * (g_rl + g_rr) + o.rear.radius_m - g.static_deflection_rear_m;
  const double z_front = 0.5 * (g_fl + g_fr) + o.front.radius_m - g.static_deflection_front_m;
  const double roll = std::atan2(g_rl - g_rr, o.track_rear_m);
  const double dz_b = g.hub_front_z_B_m - g.hub_rear_z_B_m;
  const double pitch = std::asin(std::clamp((z_front - z_rear) / std::hypot(l, dz_b), -1.0, 1.0)) -
                       std::atan2(dz_b, l);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d p_ra(x0(Ix::x), x0(Ix::y), z_rear);
  const Eigen::Vector3d p_com = p_ra - R * g.p_B_rear_axle;
  ChassisMass mass;
  mass.mass_kg = o.mass_kg;
  mass.inertia_B_kgm2 =
      Eigen::Vector3d(o.inertia_roll_kgm2, o.inertia_pitch_kgm2, o.inertia_yaw_kgm2);
  mass.gravity_mps2 = o.gravity_mps2;
  return std::make_unique<BulletChassis>(terrain, o.collision, g.box, mass, R, p_com);
}

}  // namespace

BulletTractor::BulletTractor(const TractorOptions& options, const Terrain& terrain,
                             const StateVec& x0, std::uint64_t seed)
    : options_(validated(options)),
      terrain_(terrain),
      geometry_(tractorGeometry(options_)),
      tires_{tireContact(options_, geometry_, kFL), tireContact(options_, geometry_, kFR),
             tireContact(options_, geometry_, kRL), tireContact(options_, geometry_, kRR)},
      chassis_(chassisAtRest(options_, geometry_, tires_, terrain, x0)),
      actuation_(options.driveline, options.steering, options.actuation_period_s, x0(Ix::delta)),
      pivot_(geometry_.p_B_pivot, options.track_front_m, options.pivot_above_front_hub_m,
             options.pivot_stop_rad),
      driveline_(options.driveline, options.front.radius_m, options.rear.radius_m),
      implement_(options.implement, geometry_.p_B_hitch),
      sensors_(options.sensors, seed, "sensors.gps.core"),
      imu_(options.imu, options.sensors.noise, seed) {
  load_n_ = geometry_.static_load_n;
  for (int k = 0; k < kSoilTypes; ++k) {
    tan_phi_[k] = std::tan(terrain.soilParams(static_cast<SoilType>(k)).friction_angle_rad);
  }
  last_delta_rad_ = actuation_.steeringAngle_rad();
  last_heading_rad_ = x0(Ix::beta);
  truth_.x = x0;
  truth_.x(Ix::delta) = actuation_.steeringAngle_rad();
  truth_.mu = std::nan("");
}

void BulletTractor::step(double dt_s) {
  const Wrench wrench = synchronize(dt_s);
  advance(wrench, dt_s);
}

BulletTractor::Wrench BulletTractor::synchronize(double dt_s) {
  const double axle_torque_nm = actuation_.advance(dt_s, rearWheelSpeed_mps());
  const Eigen::Vector3d pivot_W = contacts(dt_s);
  for (int i = 0; i < 4; ++i) {
    load_n_[i] = contact_[i].load_n;
    deflection_m_[i] = contact_[i].deflection_m;
    steps_[i].begin(tires_[i].tire(), options_.slip_speed_eps_mps, wheels_[i], contact_[i].wheel,
                    dt_s);
  }
  const bool ideal = options_.driveline.ideal_speed_loop && actuation_.driveEngaged() &&
                     !actuation_.brake();
  // The wheel-speed sensor reads sensor_radius_m times the rear carrier's spin.
  const std::array<double, 4> omega_plus =
      ideal ? driveline_.spinsAtCarrierSpeed_radps(
                  steps_, actuation_.speedCommand_mps() / geometry_.sensor_radius_m)
            : driveline_.spins_radps(steps_, axle_torque_nm, actuation_.brake());
  Wrench wrench = tireWrench(omega_plus, pivot_W);
  const ChassisState& c = chassis_->state();
  if (!implement_raised_) {
    implement_.addDraft(terrain_, c.p_W, c.R_WB, c.v_W, c.w_W, wrench.force_W, wrench.torque_W);
  }
  return wrench;
}

Eigen::Vector3d BulletTractor::contacts(double dt_s) {
  const ChassisState& c = chassis_->state();
  const Eigen::Matrix3d& R = c.R_WB;
  const Eigen::Vector3d e_x = R.col(0);
  double cl, sl, cr, sr;
  ackermannHeadings(actuation_.steeringAngle_rad(), options_.wheelbase_m, options_.track_front_m,
                    cl, sl, cr, sr);
  std::array<Eigen::Vector3d, 4> hub, heading;
  heading[kFL] = R * Eigen::Vector3d(cl, sl, 0.0);
  heading[kFR] = R * Eigen::Vector3d(cr, sr, 0.0);
  heading[kRL] = heading[kRR] = e_x;
  const Eigen::Vector3d pivot_W = pivot_.pivot_W(c.p_W, R);
  pivot_.hubs_W(pivot_W, R, hub[kFL], hub[kFR]);
  hub[kRL] = c.p_W + R * geometry_.p_B_rear_left_hub;
  hub[kRR] = c.p_W + R * geometry_.p_B_rear_right_hub;
  std::array<ContactArc::Ground, 4> ground;
  for (int i = 0; i < 4; ++i) ground[i] = tires_[i].ground(terrain_, hub[i], heading[i]);
  pivot_.settle(ground[kFL].nadir_z_m, ground[kFR].nadir_z_m, R, dt_s);
  pivot_.hubs_W(pivot_W, R, hub[kFL], hub[kFR]);

  CarrierMotion rear;
  rear.p_W = c.p_W;
  rear.v_W = c.v_W;
  rear.w_W = c.w_W;
  CarrierMotion front = rear;
  front.on_pivot = true;
  front.pivot_W = pivot_W;
  front.axis_W = e_x;
  front.pivot_rate_radps = pivot_.rate_radps();
  for (int i = 0; i < 4; ++i) {
    const SoilType soil = ground[i].soil;
    tires_[i].contact(ground[i], terrain_.soilParams(soil), tan_phi_[static_cast<int>(soil)],
                      hub[i], heading[i], i < kRL ? front : rear, wheels_[i], contact_[i]);
  }
  return pivot_W;
}

BulletTractor::Wrench BulletTractor::tireWrench(const std::array<double, 4>& omega_plus,
                                                const Eigen::Vector3d& pivot_W) {
  const ChassisState& c = chassis_->state();
  Wrench w;
  Eigen::Vector3d front_force = Eigen::Vector3d::Zero(), front_moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    double fx, fy;
    steps_[i].end(omega_plus[i], wheels_[i], fx, fy);
    const TireContactState& contact = contact_[i];
    const Eigen::Vector3d f = contact.force_W(fx, fy);
    if (i < kRL) {
      front_force += f;
      front_moment += (contact.p_W_contact - pivot_W).cross(f);
    } else {
      w.force_W += f;
      w.torque_W += (contact.p_W_contact - c.p_W).cross(f);
    }
  }
  pivot_.passMoment(c.R_WB.col(0), front_moment);
  w.force_W += front_force;
  w.torque_W += (pivot_W - c.p_W).cross(front_force) + front_moment;
  return w;
}

void BulletTractor::advance(const Wrench& wrench, double dt_s) {
  chassis_->advance(wrench.force_W, wrench.torque_W, dt_s);
  t_s_ += dt_s;
  accumulate(dt_s);
}

double BulletTractor::rearWheelSpeed_mps() const {
  return geometry_.sensor_radius_m * 0.5 * (wheels_[kRL].omega_radps + wheels_[kRR].omega_radps);
}

void BulletTractor::accumulate(double dt_s) {
  const ChassisState& c = chassis_->state();
  const Eigen::Vector3d e_x = c.R_WB.col(0);
  Eigen::Vector2d h(e_x.x(), e_x.y());
  h.normalize();
  const Eigen::Vector3d v_ra = c.v_W + c.w_W.cross(c.R_WB * geometry_.p_B_rear_axle);
  int_along_m_ += (v_ra.x() * h.x() + v_ra.y() * h.y()) * dt_s;
  int_wheel_m_ += rearWheelSpeed_mps() * dt_s;
  int_delta_ += actuation_.steeringAngle_rad() * dt_s;
  int_t_ += dt_s;
  // The IMU: body rate, and the mounting point's velocity change less gravity's, both in B at
  // the end of the tick (rotation within a 1 ms tick is far below the sensors' noise).
  const Eigen::Vector3d r_W = c.R_WB * (geometry_.p_B_rear_axle + options_.imu.p_RA_mount_B_m);
  const Eigen::Vector3d v_imu = c.v_W + c.w_W.cross(r_W);
  int_gyro_B_.noalias() += c.R_WB.transpose() * c.w_W * dt_s;
  const Eigen::Vector3d dv_less_g =
      v_imu - last_v_imu_W_ + Eigen::Vector3d(0.0, 0.0, options_.gravity_mps2 * dt_s);
  int_force_B_.noalias() += c.R_WB.transpose() * dv_less_g;
  last_v_imu_W_ = v_imu;
}

Eigen::Vector3d BulletTractor::imuMount_W() const {
  const ChassisState& c = chassis_->state();
  return c.p_W + c.R_WB * (geometry_.p_B_rear_axle + options_.imu.p_RA_mount_B_m);
}

Eigen::Vector3d BulletTractor::rearAxleCentre_W() const {
  const ChassisState& c = chassis_->state();
  return c.p_W + c.R_WB * geometry_.p_B_rear_axle;
}

TractorEnergy BulletTractor::energy() const {
  const TractorOptions& o = options_;
  const ChassisState& c = chassis_->state();
  const Eigen::Vector3d inertia_B(o.inertia_roll_kgm2, o.inertia_pitch_kgm2, o.inertia_yaw_kgm2);
  TractorEnergy e;
  const Eigen::Vector3d w_B = c.R_WB.transpose() * c.w_W;
  e.kinetic_j = 0.5 * o.mass_kg * c.v_W.squaredNorm() + 0.5 * w_B.dot(inertia_B.cwiseProduct(w_B));
  for (int i = 0; i < 4; ++i) {
    const TireOptions& t = tires_[i].tire();
    e.kinetic_j += 0.5 * t.spin_inertia_kgm2 * wheels_[i].omega_radps * wheels_[i].omega_radps;
    e.spring_j += tires_[i].springEnergy_j(deflection_m_[i]);
  }
  e.potential_j = o.mass_kg * o.gravity_mps2 * c.p_W.z();
  return e;
}

Measurement BulletTractor::sample() {
  const TractorOptions& o = options_;
  const ChassisState& c = chassis_->state();
  const double t_int = int_t_;
  // Pose.
  const Eigen::Vector3d e_x = c.R_WB.col(0), e_y = c.R_WB.col(1), e_z = c.R_WB.col(2);
  const double heading =
      last_heading_rad_ + wrapPi(std::atan2(e_x.y(), e_x.x()) - last_heading_rad_);
  const Eigen::Vector3d p_ra = rearAxleCentre_W();
  const double delta = actuation_.steeringAngle_rad();
  truth_.t_s = t_s_;
  truth_.x = StateVec(p_ra.x(), p_ra.y(), heading, delta);
  truth_.z_m = p_ra.z();
  truth_.pitch_rad = std::asin(std::clamp(e_x.z(), -1.0, 1.0));
  truth_.roll_rad = std::atan2(e_y.z(), e_z.z());
  // Interval statistics (docs/design.md, section 8): kappa from the same wheels and r_e as the
  // wheel-speed sensor; mu delta from the yaw rate against the bicycle-equivalent angle.
  if (t_int > 0.0) {
    truth_.kappa = std::abs(int_wheel_m_) > kMinWheelTravel_m ? int_along_m_ / int_wheel_m_ : 1.0;
    truth_.u1_mps = int_wheel_m_ / t_int;
    truth_.u2_radps = (delta - last_delta_rad_) / t_int;
    const double v_along = int_along_m_ / t_int;
    const double yaw_rate = (heading - last_heading_rad_) / t_int;
    const double delta_mean = int_delta_ / t_int;
    const bool moving = std::abs(v_along) > kMinAlongSpeed_mps;
    truth_.mu_delta_rad = moving ? std::atan(o.wheelbase_m * yaw_rate / v_along) : 0.0;
    truth_.mu = std::abs(delta_mean) > kMuMinSteerAngle_rad && moving
                    ? truth_.mu_delta_rad / delta_mean
                    : std::nan("");
  }
  for (int i = 0; i < 4; ++i) {
    truth_.slip_ratio[i] = wheels_[i].slip_x;
    truth_.slip_angle_rad[i] = std::atan(-wheels_[i].slip_y);
    truth_.normal_load_n[i] = load_n_[i];
  }

  SensedTruth sensed;
  sensed.antenna_W_m = (c.p_W + c.R_WB * geometry_.p_B_antenna).head<2>();
  sensed.steer_angle_rad = delta;
  sensed.wheel_speed_mps = truth_.u1_mps;
  sensed.steer_rate_radps = truth_.u2_radps;
  Measurement y = sensors_.measure(sensed, t_s_, t_s_ - last_sample_t_s_);
  ImuTruth imu;
  if (t_int > 0.0) {
    imu.rate_B_radps = int_gyro_B_ / t_int;
    imu.force_B_mps2 = int_force_B_ / t_int;
  } else {
    imu.force_B_mps2 = c.R_WB.transpose() * Eigen::Vector3d(0.0, 0.0, o.gravity_mps2);
  }
  imu_.measure(imu, t_s_, t_int, y);
  int_gyro_B_.setZero();
  int_force_B_.setZero();

  last_sample_t_s_ = t_s_;
  last_delta_rad_ = delta;
  last_heading_rad_ = heading;
  int_t_ = int_along_m_ = int_wheel_m_ = int_delta_ = 0.0;
  return y;
}

}  // namespace ft
