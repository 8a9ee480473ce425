#include "vehicle/bullet_tractor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ft {
namespace {

btVector3 toBt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}
Eigen::Vector3d fromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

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
  require(o.sensors.gps.multipath_tau_s > 0.0, "sensors.gps.multipath_tau_s", "> 0",
          o.sensors.gps.multipath_tau_s);
}

const TractorOptions& validated(const TractorOptions& o) {
  validate(o);
  return o;
}

double wrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

// Static load per wheel of an axle.
double staticWheelLoad(const TractorOptions& o, bool front) {
  const double w = o.mass_kg * o.gravity_mps2;
  const double front_share = o.cg_ahead_of_rear_axle_m / o.wheelbase_m;
  return 0.5 * w * (front ? front_share : 1.0 - front_share);
}

}  // namespace

BulletTractor::BulletTractor(const TractorOptions& options, const Terrain& terrain,
                             const StateVec& x0, std::uint64_t seed)
    : options_(validated(options)),
      terrain_(terrain),
      origin_W_(terrain.origin()),
      arcs_{ContactArc(options.front.radius_m, options.contact_samples,
                       options.contact_arc_half_angle_rad, options.envelope_smoothing_m),
            ContactArc(options.front.radius_m, options.contact_samples,
                       options.contact_arc_half_angle_rad, options.envelope_smoothing_m),
            ContactArc(options.rear.radius_m, options.contact_samples,
                       options.contact_arc_half_angle_rad, options.envelope_smoothing_m),
            ContactArc(options.rear.radius_m, options.contact_samples,
                       options.contact_arc_half_angle_rad, options.envelope_smoothing_m)},
      speed_actuator_(options.driveline, options.actuation_period_s),
      steering_(options.steering, x0(Ix::delta)),
      gps_(options.sensors.gps, options.sensors.noise, seed),
      steer_rng_(seed, "sensors.steer_angle"),
      wheel_rng_(seed, "sensors.wheel_speed"),
      rate_rng_(seed, "sensors.steer_rate"),
      steer_fault_(options.sensors.steer_angle_fault),
      wheel_fault_(options.sensors.wheel_speed_fault),
      rate_fault_(options.sensors.steer_rate_fault) {
  const TractorOptions& o = options_;
  const double l = o.wheelbase_m, a = o.cg_ahead_of_rear_axle_m, h = o.cg_height_m;
  tire_ = {&o.front, &o.front, &o.rear, &o.rear};
  const double load_f = staticWheelLoad(o, true), load_r = staticWheelLoad(o, false);
  nominal_load_n_ = {load_f, load_f, load_r, load_r};
  const double defl_f = load_f / o.front.radial_stiffness_npm;
  const double defl_r = load_r / o.rear.radial_stiffness_npm;
  const double hub_f = o.front.radius_m - defl_f - h, hub_r = o.rear.radius_m - defl_r - h;
  sensor_radius_m_ = o.rear.radius_m - defl_r / 3.0;
  p_B_rear_axle_ = Eigen::Vector3d(-a, 0.0, hub_r);
  p_B_pivot_ = Eigen::Vector3d(l - a, 0.0, hub_f + o.pivot_above_front_hub_m);
  p_B_hub_[kFL] = Eigen::Vector3d(0.0, 0.5 * o.track_front_m, -o.pivot_above_front_hub_m);
  p_B_hub_[kFR] = Eigen::Vector3d(0.0, -0.5 * o.track_front_m, -o.pivot_above_front_hub_m);
  p_B_hub_[kRL] = p_B_rear_axle_ + Eigen::Vector3d(0.0, 0.5 * o.track_rear_m, 0.0);
  p_B_hub_[kRR] = p_B_rear_axle_ + Eigen::Vector3d(0.0, -0.5 * o.track_rear_m, 0.0);
  p_B_antenna_ =
      p_B_rear_axle_ + Eigen::Vector3d(-o.sensors.antenna_offset_m, 0.0,
                                       o.sensors.antenna_height_m - (o.rear.radius_m - defl_r));
  p_B_hitch_ =
      p_B_rear_axle_ + Eigen::Vector3d(-o.implement.hitch_behind_rear_axle_m, 0.0,
                                       o.implement.hitch_height_m - (o.rear.radius_m - defl_r));
  inertia_B_ = Eigen::Vector3d(o.inertia_roll_kgm2, o.inertia_pitch_kgm2, o.inertia_yaw_kgm2);

  // Chassis collision box: from behind the rear wheels to ahead of the front axle, from the
  // clearance to the bonnet; only for when something goes wrong (rolling over, a deep rut).
  const double x_lo = -a - 0.45, x_hi = l - a + 0.55, y_half = 0.4;
  const double z_lo = o.chassis_clearance_m - h, z_hi = 1.3 - h;
  for (int k = 0; k < 4; ++k) {
    const double x = k < 2 ? x_hi : x_lo, y = (k % 2) ? -y_half : y_half;
    p_B_box_corner_[k] = Eigen::Vector3d(x, y, z_lo);
    p_B_box_corner_[k + 4] = Eigen::Vector3d(x, y, z_hi);
  }

  bt_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  bt_dispatcher_ = std::make_unique<ChassisGroundDispatcher>(bt_config_.get());
  bt_broadphase_ = std::make_unique<btDbvtBroadphase>();
  bt_solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  bt_world_ = std::make_unique<btDiscreteDynamicsWorld>(bt_dispatcher_.get(), bt_broadphase_.get(),
                                                        bt_solver_.get(), bt_config_.get());
  bt_world_->setGravity(btVector3(0, 0, static_cast<btScalar>(-o.gravity_mps2)));
  bt_world_->setForceUpdateAllAabbs(false);
  ground_ = std::make_unique<TerrainCollision>(terrain, o.collision);
  bt_world_->addCollisionObject(ground_->object());

  // The chassis box, off the centre of mass, as a convex hull of its corners rather than a box
  // inside a compound shape: Bullet builds a compound's collision algorithm on the heap each time
  // the chassis' bounding box starts to overlap the terrain's (on every high bump), while a convex
  // shape's algorithms come from the dispatcher's pools, so the physics loop never allocates. The
  // corners sit one collision margin inside the box, which the margin puts back: the same rounded
  // box a btBoxShape of these extents is.
  chassis_shape_ = std::make_unique<btConvexHullShape>();
  const double margin = static_cast<double>(chassis_shape_->getMargin());
  const Eigen::Vector3d box_centre(0.5 * (x_hi + x_lo), 0.0, 0.5 * (z_hi + z_lo));
  const Eigen::Vector3d core_half(0.5 * (x_hi - x_lo) - margin, y_half - margin,
                                  0.5 * (z_hi - z_lo) - margin);
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d sign((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0, (k & 4) ? 1.0 : -1.0);
    chassis_shape_->addPoint(toBt(box_centre + sign.cwiseProduct(core_half)), k == 7);
  }

  // Initial pose: the tires at their static deflections on the contact envelopes under the four
  // hubs — the rear axle's heights set the chassis roll, the axles' mean heights its pitch — so
  // that the tractor starts at rest instead of bouncing off a bump.
  const double beta = x0(Ix::beta);
  const Eigen::Vector3d heading(std::cos(beta), std::sin(beta), 0.0);
  const Eigen::Vector3d left(-std::sin(beta), std::cos(beta), 0.0);
  const Eigen::Vector3d p_xy(x0(Ix::x), x0(Ix::y), 0.0);
  const Eigen::Vector2d h_xy = heading.head<2>();
  auto nadir = [&](int i, const Eigen::Vector3d& hub_xy) {
    return arcs_[i].ground(terrain, hub_xy, h_xy).nadir_z_m;
  };
  const double g_rl = nadir(kRL, p_xy + 0.5 * o.track_rear_m * left);
  const double g_rr = nadir(kRR, p_xy - 0.5 * o.track_rear_m * left);
  const double g_fl = nadir(kFL, p_xy + l * heading + 0.5 * o.track_front_m * left);
  const double g_fr = nadir(kFR, p_xy + l * heading - 0.5 * o.track_front_m * left);
  const double z_rear = 0.5 * (g_rl + g_rr) + o.rear.radius_m - defl_r;
  const double z_front = 0.5 * (g_fl + g_fr) + o.front.radius_m - defl_f;
  const double roll = std::atan2(g_rl - g_rr, o.track_rear_m);
  const double dz_b = hub_f - hub_r;
  const double pitch = std::asin(std::clamp((z_front - z_rear) / std::hypot(l, dz_b), -1.0, 1.0)) -
                       std::atan2(dz_b, l);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d p_ra(x0(Ix::x), x0(Ix::y), z_rear);
  const Eigen::Vector3d p_com = p_ra - R * p_B_rear_axle_;

  btTransform start;
  start.setIdentity();
  start.setOrigin(toBt(p_com - origin_W_));
  start.setBasis(btMatrix3x3(static_cast<btScalar>(R(0, 0)), static_cast<btScalar>(R(0, 1)),
                             static_cast<btScalar>(R(0, 2)), static_cast<btScalar>(R(1, 0)),
                             static_cast<btScalar>(R(1, 1)), static_cast<btScalar>(R(1, 2)),
                             static_cast<btScalar>(R(2, 0)), static_cast<btScalar>(R(2, 1)),
                             static_cast<btScalar>(R(2, 2))));
  btRigidBody::btRigidBodyConstructionInfo info(static_cast<btScalar>(o.mass_kg), nullptr,
                                                chassis_shape_.get(), toBt(inertia_B_));
  info.m_startWorldTransform = start;
  info.m_friction = 0.6f;
  info.m_linearDamping = 0.0f;
  info.m_angularDamping = 0.0f;
  body_ = std::make_unique<btRigidBody>(info);
  body_->setActivationState(DISABLE_DEACTIVATION);  // a sleeping body ignores applied forces
  body_->setSleepingThresholds(0.0f, 0.0f);
  bt_world_->addRigidBody(body_.get());
  warmUpBullet();
  readChassis();

  for (int i = 0; i < 4; ++i) load_n_[i] = nominal_load_n_[i];
  for (int k = 0; k < kSoilTypes; ++k) {
    tan_phi_[k] = std::tan(terrain.soilParams(static_cast<SoilType>(k)).friction_angle_rad);
  }
  last_delta_rad_ = steering_.angle_rad();
  last_heading_rad_ = beta;
  truth_.x = x0;
  truth_.x(Ix::delta) = steering_.angle_rad();
  truth_.mu = std::nan("");
}

BulletTractor::~BulletTractor() {
  bt_world_->removeRigidBody(body_.get());
  bt_world_->removeCollisionObject(ground_->object());
}

void BulletTractor::warmUpBullet() {
  // Bullet grows its internal arrays on first use: the island manager's and the solver's, the
  // dispatcher's list of manifolds, the broadphase trees' traversal stacks. Grow them here, with
  // one tiny step whose effect on the body is undone and a manifold taken and given back, so that
  // the physics loop itself never allocates (tests/experiments/loop_allocation_test.cc).
  const btTransform pose = body_->getWorldTransform();
  const btVector3 v = body_->getLinearVelocity();
  const btVector3 w = body_->getAngularVelocity();
  btPersistentManifold* held = bt_dispatcher_->getNewManifold(body_.get(), ground_->object());
  bt_dispatcher_->setChassisNearGround(true);
  bt_world_->stepSimulation(static_cast<btScalar>(1e-6), 0);
  bt_dispatcher_->releaseManifold(held);
  body_->setWorldTransform(pose);
  body_->setInterpolationWorldTransform(pose);
  body_->setLinearVelocity(v);
  body_->setAngularVelocity(w);
  body_->setInterpolationLinearVelocity(v);
  body_->setInterpolationAngularVelocity(w);
  body_->clearForces();
  body_->updateInertiaTensor();
  bt_world_->updateSingleAabb(body_.get());
  btDbvt::ICollide ignore;
  for (int k = 0; k < 2; ++k) {
    btDbvt& tree = bt_broadphase_->m_sets[k];
    tree.collideTTpersistentStack(tree.m_root, bt_broadphase_->m_sets[1 - k].m_root, ignore);
  }
}

void BulletTractor::readChassis() {
  const btTransform& t = body_->getWorldTransform();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R_WB_(r, c) = b[r][c];
  }
  p_W_ = fromBt(t.getOrigin()) + origin_W_;
  v_W_ = fromBt(body_->getLinearVelocity());
  w_W_ = fromBt(body_->getAngularVelocity());
}

void BulletTractor::actuate(const Command& cmd) {
  speed_actuator_.command(cmd.u1_mps, cmd.brake);
  steering_.command(cmd.brake ? 0.0 : cmd.u2_radps);
}

void BulletTractor::step(double dt_s) {
  const TractorOptions& o = options_;
  // Actuators: the PID on 5 ms ticks, the lags every tick.
  const long act_ticks = std::max(1L, std::lround(o.actuation_period_s / dt_s));
  if (actuation_tick_ % act_ticks == 0) {
    speed_actuator_.update(sensor_radius_m_ * 0.5 *
                           (wheels_[kRL].omega_radps + wheels_[kRR].omega_radps));
  }
  ++actuation_tick_;
  const double axle_torque = speed_actuator_.advance(dt_s);
  steering_.advance(dt_s);
  double cl, sl, cr, sr;
  ackermannHeadings(steering_.angle_rad(), o.wheelbase_m, o.track_front_m, cl, sl, cr, sr);

  const Eigen::Matrix3d& R = R_WB_;
  const Eigen::Vector3d e_x = R.col(0);

  // Hubs and headings; the front pivot from the envelope grounds (a massless axle carries equal
  // deflections on both sides until it reaches its stop).
  std::array<Eigen::Vector3d, 4> hub, fwd;
  std::array<ContactArc::Ground, 4> ground;
  fwd[kFL] = R * Eigen::Vector3d(cl, sl, 0.0);
  fwd[kFR] = R * Eigen::Vector3d(cr, sr, 0.0);
  fwd[kRL] = fwd[kRR] = e_x;
  const Eigen::Vector3d pivot = p_W_ + R * p_B_pivot_;
  auto frontOffset = [&](int i, double c, double s) {
    const Eigen::Vector3d& q = p_B_hub_[i];
    return Eigen::Vector3d(R *
                           Eigen::Vector3d(q.x(), c * q.y() - s * q.z(), s * q.y() + c * q.z()));
  };
  const double c0 = std::cos(pivot_rad_), s0 = std::sin(pivot_rad_);
  for (int i = 0; i < 4; ++i) {
    hub[i] = i < 2 ? Eigen::Vector3d(pivot + frontOffset(i, c0, s0)) : p_W_ + R * p_B_hub_[i];
    Eigen::Vector2d hxy(fwd[i].x(), fwd[i].y());
    const double norm = hxy.norm();
    hxy = norm > 1e-9 ? Eigen::Vector2d(hxy / norm) : Eigen::Vector2d(1.0, 0.0);
    ground[i] = arcs_[i].ground(terrain_, hub[i], hxy);
  }
  {
    // Equal deflections: g_L - g_R = z_L - z_R = t (R_zy cos phi + R_zz sin phi).
    const double q = (ground[kFL].nadir_z_m - ground[kFR].nadir_z_m) / o.track_front_m;
    const double rzy = R(2, 1), rzz = R(2, 2);
    const double rho = std::hypot(rzy, rzz);
    const double phi = std::asin(std::clamp(q / rho, -1.0, 1.0)) - std::atan2(rzy, rzz);
    const double phi_new = std::clamp(wrapPi(phi), -o.pivot_stop_rad, o.pivot_stop_rad);
    pivot_rate_ = (phi_new - pivot_rad_) / dt_s;
    pivot_rad_ = phi_new;
    const double c1 = std::cos(pivot_rad_), s1 = std::sin(pivot_rad_);
    for (int i = 0; i < 2; ++i) hub[i] = pivot + frontOffset(i, c1, s1);
  }

  // Per wheel: tire spring, contact frame, slip and spin (first half).
  std::array<WheelStep, 4> stepper;
  std::array<Eigen::Vector3d, 4> contact, e_f, e_l, normal;
  std::array<double, 4> rr_force{};
  for (int i = 0; i < 4; ++i) {
    const TireOptions& tire = *tire_[i];
    const Eigen::Vector3d& n = ground[i].normal_W;
    normal[i] = n;
    Eigen::Vector3d v_hub = v_W_ + w_W_.cross(hub[i] - p_W_);
    if (i < 2) v_hub += pivot_rate_ * e_x.cross(hub[i] - pivot);
    const double defl = (ground[i].nadir_z_m + tire.radius_m - hub[i].z()) * n.z();
    double load = 0.0;
    if (defl > 0.0) {
      const double defl_rate = -v_hub.dot(n);
      load = tire.radial_stiffness_npm * defl + tire.radial_damping_nspm * defl_rate +
             tire.bump_stop_stiffness_npm * std::max(0.0, defl - tire.bump_stop_deflection_m);
      load = std::max(load, 0.0);
    }
    deflection_m_[i] = std::max(defl, 0.0);
    load_n_[i] = load;
    const double d = std::clamp(defl, 0.0, tire.bump_stop_deflection_m);
    const double r_e = tire.radius_m - d / 3.0;
    const double half_chord = std::sqrt(std::max(2.0 * tire.radius_m * d - d * d, 0.0));
    const double length = std::max(2.0 * half_chord, 0.02);
    contact[i] = hub[i] - (tire.radius_m - d) * n;
    Eigen::Vector3d f = fwd[i] - fwd[i].dot(n) * n;
    e_f[i] = f.normalized();
    e_l[i] = n.cross(e_f[i]);
    Eigen::Vector3d v_c = v_W_ + w_W_.cross(contact[i] - p_W_);
    if (i < 2) v_c += pivot_rate_ * e_x.cross(contact[i] - pivot);
    const SoilParams& soil = terrain_.soilParams(ground[i].soil);
    ShearPatch patch;
    patch.normal_load_n = load;
    patch.length_m = length;
    patch.width_m = tire.width_m;
    patch.grip = tire.grip;
    patch.lateral_ratio = tire.lateral_ratio;
    WheelContact c;
    c.vx_mps = v_c.dot(e_f[i]);
    c.vy_mps = v_c.dot(e_l[i]);
    c.rolling_radius_m = r_e;
    c.load_n = load;
    c.fmax_n = shearCapacity(soil, tan_phi_[static_cast<int>(ground[i].soil)], patch);
    c.lateral_ratio = tire.lateral_ratio;
    c.length_over_modulus = length / soil.shear_modulus_m;
    const double v_ref = std::max(
        {std::abs(wheels_[i].omega_radps * r_e), std::abs(c.vx_mps), o.slip_speed_eps_mps});
    const double fade = v_ref / o.bristle_damping_fade_mps;
    c.damping_nspm =
        o.bristle_damping_nspm * std::min(load / nominal_load_n_[i], 2.0) / (1.0 + fade * fade);
    rr_force[i] = -soil.rolling_resistance * load * c.vx_mps /
                  std::max(std::abs(c.vx_mps), o.rolling_resistance_fade_mps);
    stepper[i].begin(tire, o.slip_speed_eps_mps, wheels_[i], c, dt_s);
  }

  // Drive line: open rear differential (equal torques), optional front drive through a rigid
  // transfer case with lead: omega_carrier_front = n omega_carrier_rear.
  std::array<double, 4> omega_plus;
  const bool brake = speed_actuator_.brake();
  if (o.driveline.four_wheel_drive) {
    if (brake) {
      omega_plus = {0.0, 0.0, 0.0, 0.0};
    } else {
      const double n = (1.0 + o.driveline.front_lead) * o.rear.radius_m / o.front.radius_m;
      // omega_c = A + B T_axle for each axle, with each wheel of the axle taking T_axle / 2.
      const double a_r = 0.5 * (stepper[kRL].freeOmega() + stepper[kRR].freeOmega());
      const double b_r = 0.25 * (stepper[kRL].torqueGain() + stepper[kRR].torqueGain());
      const double a_f = 0.5 * (stepper[kFL].freeOmega() + stepper[kFR].freeOmega());
      const double b_f = 0.25 * (stepper[kFL].torqueGain() + stepper[kFR].torqueGain());
      // T_engine = T_r + n T_f (power balance), a_f + b_f T_f = n (a_r + b_r T_r).
      const double t_f = (n * a_r + n * b_r * axle_torque - a_f) / (b_f + n * n * b_r);
      const double t_r = axle_torque - n * t_f;
      for (int i = 0; i < 4; ++i) {
        const double t = 0.5 * (i < 2 ? t_f : t_r);
        omega_plus[i] = stepper[i].freeOmega() + stepper[i].torqueGain() * t;
      }
    }
  } else {
    for (int i = 0; i < 4; ++i) {
      const bool driven = i >= 2;
      if (driven && brake) {
        omega_plus[i] = 0.0;
      } else {
        omega_plus[i] =
            stepper[i].freeOmega() + (driven ? stepper[i].torqueGain() * 0.5 * axle_torque : 0.0);
      }
    }
  }

  // Wrench on the chassis about its centre of mass.
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  Eigen::Vector3d front_force = Eigen::Vector3d::Zero(), front_moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    double fx, fy;
    stepper[i].end(omega_plus[i], wheels_[i], fx, fy);
    const Eigen::Vector3d f = (fx + rr_force[i]) * e_f[i] + fy * e_l[i] + load_n_[i] * normal[i];
    if (i < 2) {
      front_force += f;
      front_moment += (contact[i] - pivot).cross(f);
    } else {
      force += f;
      torque += (contact[i] - p_W_).cross(f);
    }
  }
  // The pivot passes no moment about its axis (x_B) until the axle sits on its stop.
  if (std::abs(pivot_rad_) < o.pivot_stop_rad) front_moment -= front_moment.dot(e_x) * e_x;
  force += front_force;
  torque += (pivot - p_W_).cross(front_force) + front_moment;

  if (o.implement.enabled && o.implement.draft_n > 0.0) {
    const Eigen::Vector3d hitch = p_W_ + R * p_B_hitch_;
    Eigen::Vector3d dir(e_x.x(), e_x.y(), 0.0);
    const double dn = dir.norm();
    if (dn > 1e-6) {
      dir /= dn;
      const double v = (v_W_ + w_W_.cross(hitch - p_W_)).dot(dir);
      const ImplementOptions& im = o.implement;
      const double factor = terrain_.soilParams(terrain_.soilAt(hitch.x(), hitch.y())).draft_factor;
      const double mag =
          im.draft_n * factor * (1.0 + im.speed_coeff_s2pm2 * v * v) /
          (1.0 + im.speed_coeff_s2pm2 * im.reference_speed_mps * im.reference_speed_mps);
      const Eigen::Vector3d f = -mag * std::clamp(v / 0.1, -1.0, 1.0) * dir;
      force += f;
      torque += (hitch - p_W_).cross(f);
    }
  }

  body_->applyCentralForce(toBt(force));
  body_->applyTorque(toBt(torque));
  bt_dispatcher_->setChassisNearGround(chassisNearGround(dt_s));
  bt_world_->stepSimulation(static_cast<btScalar>(dt_s), 0);
  readChassis();
  t_s_ += dt_s;
  accumulate(dt_s);
}

void BulletTractor::accumulate(double dt_s) {
  const Eigen::Vector3d e_x = R_WB_.col(0);
  Eigen::Vector2d h(e_x.x(), e_x.y());
  h.normalize();
  const Eigen::Vector3d v_ra = v_W_ + w_W_.cross(R_WB_ * p_B_rear_axle_);
  int_along_m_ += (v_ra.x() * h.x() + v_ra.y() * h.y()) * dt_s;
  int_wheel_m_ +=
      sensor_radius_m_ * 0.5 * (wheels_[kRL].omega_radps + wheels_[kRR].omega_radps) * dt_s;
  int_delta_ += steering_.angle_rad() * dt_s;
  int_t_ += dt_s;
}

Eigen::Vector3d BulletTractor::rearAxleCentre_W() const { return p_W_ + R_WB_ * p_B_rear_axle_; }

bool BulletTractor::chassisNearGround(double dt_s) const {
  // Bullet's narrowphase runs while the box's lowest corner is within this of the highest ground
  // under the box: Bullet's contact threshold (0.02 m) and a tick's fall at 40 m/s (0.04 m at
  // 1 kHz). The gate is taken afresh before every step.
  const double gate_m = 0.02 + 40.0 * dt_s;
  double z_min = 1e300, x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const Eigen::Vector3d& c : p_B_box_corner_) {
    const Eigen::Vector3d p = p_W_ + R_WB_ * c;
    z_min = std::min(z_min, p.z());
    x_lo = std::min(x_lo, p.x());
    x_hi = std::max(x_hi, p.x());
    y_lo = std::min(y_lo, p.y());
    y_hi = std::max(y_hi, p.y());
  }
  return !(z_min - ground_->maxHeightOver(x_lo, y_lo, x_hi, y_hi) > gate_m);
}

double BulletTractor::chassisClearance_m() const {
  double lowest = 1e300;
  for (int k = 0; k < 4; ++k) {  // the bottom corners
    const Eigen::Vector3d p = p_W_ + R_WB_ * p_B_box_corner_[k];
    lowest = std::min(lowest, p.z() - terrain_.height(p.x(), p.y()));
  }
  return lowest;
}

TractorEnergy BulletTractor::energy() const {
  TractorEnergy e;
  const Eigen::Vector3d w_B = R_WB_.transpose() * w_W_;
  e.kinetic_j =
      0.5 * options_.mass_kg * v_W_.squaredNorm() + 0.5 * w_B.dot(inertia_B_.cwiseProduct(w_B));
  for (int i = 0; i < 4; ++i) {
    const TireOptions& t = *tire_[i];
    e.kinetic_j += 0.5 * t.spin_inertia_kgm2 * wheels_[i].omega_radps * wheels_[i].omega_radps;
    const double d = deflection_m_[i];
    const double stop = std::max(0.0, d - t.bump_stop_deflection_m);
    e.spring_j +=
        0.5 * t.radial_stiffness_npm * d * d + 0.5 * t.bump_stop_stiffness_npm * stop * stop;
  }
  e.potential_j = options_.mass_kg * options_.gravity_mps2 * p_W_.z();
  return e;
}

Measurement BulletTractor::sample() {
  const TractorOptions& o = options_;
  const double t_int = int_t_;
  // Pose.
  const Eigen::Vector3d e_x = R_WB_.col(0), e_y = R_WB_.col(1), e_z = R_WB_.col(2);
  const double heading =
      last_heading_rad_ + wrapPi(std::atan2(e_x.y(), e_x.x()) - last_heading_rad_);
  const Eigen::Vector3d p_ra = rearAxleCentre_W();
  const double delta = steering_.angle_rad();
  truth_.t_s = t_s_;
  truth_.x = StateVec(p_ra.x(), p_ra.y(), heading, delta);
  truth_.z_m = p_ra.z();
  truth_.pitch_rad = std::asin(std::clamp(e_x.z(), -1.0, 1.0));
  truth_.roll_rad = std::atan2(e_y.z(), e_z.z());
  // Interval statistics (DESIGN.md section 6): kappa from the same wheels and r_e as the
  // wheel-speed sensor; mu delta from the yaw rate against the bicycle-equivalent angle.
  if (t_int > 0.0) {
    truth_.kappa = std::abs(int_wheel_m_) > 1e-4 ? int_along_m_ / int_wheel_m_ : 1.0;
    truth_.u1_mps = int_wheel_m_ / t_int;
    truth_.u2_radps = (delta - last_delta_rad_) / t_int;
    const double v_along = int_along_m_ / t_int;
    const double yaw_rate = (heading - last_heading_rad_) / t_int;
    const double delta_mean = int_delta_ / t_int;
    truth_.mu_delta_rad =
        std::abs(v_along) > 0.05 ? std::atan(o.wheelbase_m * yaw_rate / v_along) : 0.0;
    truth_.mu = std::abs(delta_mean) > 10.0 * M_PI / 180.0 && std::abs(v_along) > 0.05
                    ? truth_.mu_delta_rad / delta_mean
                    : std::nan("");
  }
  for (int i = 0; i < 4; ++i) {
    truth_.slip_ratio[i] = wheels_[i].slip_x;
    truth_.slip_angle_rad[i] = std::atan(-wheels_[i].slip_y);
    truth_.normal_load_n[i] = load_n_[i];
  }

  Measurement y;
  y.t_s = t_s_;
  const Eigen::Vector3d antenna = p_W_ + R_WB_ * p_B_antenna_;
  const GpsFix fix = gps_.measure(antenna.head<2>(), t_s_, t_s_ - last_sample_t_s_);
  y.gps_W_m = fix.position_m;
  y.gps_valid = fix.valid;
  const double nd = steer_rng_.normal(), nu1 = wheel_rng_.normal(), nu2 = rate_rng_.normal();
  const double k = o.sensors.noise ? 1.0 : 0.0;
  y.delta_rad = steer_fault_.read(t_s_, delta, k * o.sensors.steer_angle_sigma_rad * nd);
  y.u1_mps = wheel_fault_.read(t_s_, truth_.u1_mps, k * o.sensors.wheel_speed_sigma_mps * nu1);
  y.u2_radps = rate_fault_.read(t_s_, truth_.u2_radps, k * o.sensors.steer_rate_sigma_radps * nu2);

  last_sample_t_s_ = t_s_;
  last_delta_rad_ = delta;
  last_heading_rad_ = heading;
  int_t_ = int_along_m_ = int_wheel_m_ = int_delta_ = 0.0;
  return y;
}

}  // namespace ft
