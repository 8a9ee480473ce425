#pragma once
// Numbers of the physical tractor (docs/design.md, section 8), after the paper's New Holland
// TZ25DA: a sub-compact 25 hp tractor with a hydrostatic transmission. Only the wheelbase (1.4 m)
// and the antenna (0.4 m behind the rear axle, about 2 m high) are the paper's; the rest are class
// values of sub-compact tractors (operating mass 0.8-0.9 t with operator, about 40 % on the front
// axle, 6-12 front and 9.5-16 rear tires, tracks about 1 m), stated here as the assumptions they
// are. Vehicle frame B: x forward, y left, z up. SI units; angles in rad.

#include <cmath>

#include "terrain/terrain_collision.h"
#include "vehicle/imu_sensor.h"
#include "vehicle/sensor_suite.h"

namespace ft {

/// One tire (both of an axle share it).
struct TireOptions {
  double radius_m = 0.41;                  ///< unloaded radius [m], > 0
  double width_m = 0.24;                   ///< section width = contact width [m], > 0
  double radial_stiffness_npm = 120e3;     ///< tire compliance spring [N/m], > 0
  double radial_damping_nspm = 1.5e3;      ///< [N s/m], >= 0
  double bump_stop_deflection_m = 0.07;    ///< rim contact beyond this deflection [m]
  double bump_stop_stiffness_npm = 1.2e6;  ///< added stiffness on the rim [N/m]
  double spin_inertia_kgm2 = 2.0;          ///< wheel (and its share of the driveline) [kg m^2]
  double relaxation_length_m = 0.25;       ///< slip relaxation length, both directions [m], > 0
  double grip = 1.0;                       ///< tread factor on the shear capacity [-]
  double lateral_ratio = 0.9;              ///< lateral / longitudinal shear capacity [-]
};

/// Rear (driven) tire: 9.5-16 agricultural, about 0.83 m diameter.
inline TireOptions rearTire() { return TireOptions{}; }

/// Front tire: 6-12 ribbed, about 0.58 m diameter; its ribs grip less than the rear lugs on soft
/// ground, so a tractor ploughs on (understeers) on wet grass.
inline TireOptions frontTire() {
  TireOptions t;
  t.radius_m = 0.29;
  t.width_m = 0.15;
  t.radial_stiffness_npm = 80e3;
  t.radial_damping_nspm = 1.0e3;
  t.bump_stop_deflection_m = 0.05;
  t.bump_stop_stiffness_npm = 0.8e6;
  t.spin_inertia_kgm2 = 0.3;
  t.relaxation_length_m = 0.2;
  t.grip = 0.8;
  return t;
}

/// Drive line: hydrostatic drive to an open rear differential; optional front drive.
struct DrivelineOptions {
  bool four_wheel_drive = false;  ///< false: rear-wheel drive [-]
  /// Front lead: front wheels' peripheral speed exceeds the rear's by this share in 4WD [-].
  double front_lead = 0.03;
  double torque_max_nm = 1200.0;  ///< axle torque limit (traction-limited class value) [N m]
  double pedal_lag_s = 0.08;      ///< swash-plate servo first-order lag [s], > 0 (0.15 let a lifted
                                  ///< wheel overspeed the carrier 2x)
  double kp_per_mps = 0.4;        ///< wheel-speed PID: pedal per m/s of error [1/(m/s)]
  double ki_per_m = 0.6;          ///< [1/m]
  double kd_per_mps2 = 0.0;       ///< [s/m]
  /// true: an ideal wheel-speed loop, the driven carriers at exactly the commanded speed every
  /// physics tick (no PID error, pedal lag or torque limit): a counterfactual, not a machine [-]
  bool ideal_speed_loop = false;
};

/// Steering: rate servo, Ackermann linkage, mechanical stop.
struct SteeringOptions {
  double lag_s = 0.08;                          ///< servo first-order lag [s], > 0
  double gain = 0.95;                           ///< realized / commanded rate (gain error) [-]
  double rate_max_radps = 60.0 * M_PI / 180.0;  ///< servo rate limit [rad/s]
  double stop_rad = 40.0 * M_PI / 180.0;        ///< mechanical stop, beyond the controller's 35 deg
};

/// The towed or mounted implement (inter-row weeder) on the drawbar.
///   F_draft = draft_n draft_factor(soil) (1 + c_v v^2) / (1 + c_v v_ref^2),
/// the speed dependence of ASABE D497's A + C S^2 form, along -x_B, faded in below v_fade
/// (implement.h).
struct ImplementOptions {
  bool enabled = true;                    ///< false: no implement [-]
  double draft_n = 350.0;                 ///< draft on wet grass at the reference speed [N], >= 0
  double speed_coeff_s2pm2 = 0.1;         ///< c_v [s^2/m^2]
  double reference_speed_mps = 1.5;       ///< v_ref [m/s]
  double fade_speed_mps = 0.1;            ///< v_fade: the full draft from this speed on [m/s], > 0
  double hitch_behind_rear_axle_m = 0.6;  ///< [m]
  double hitch_height_m = 0.4;            ///< above the ground at rest [m]
};

/// The chassis' collision box (bullet_chassis.h): from behind the rear wheels to ahead of the front
/// axle, from the clearance to the bonnet; only for when something goes wrong (rolling over, a deep
/// rut). Heights are over the ground at rest.
struct ChassisBoxOptions {
  double behind_rear_axle_m = 0.45;     ///< rear face behind the rear axle [m]
  double ahead_of_front_axle_m = 0.55;  ///< front face ahead of the front axle [m]
  double half_width_m = 0.4;            ///< [m], > 0
  double clearance_m = 0.30;            ///< underside [m]
  double top_m = 1.3;                   ///< top (bonnet) [m], > clearance_m
  double friction = 0.6;                ///< Coulomb coefficient of the box on the ground [-]
};

struct TractorOptions {
  double wheelbase_m = 1.4;               ///< l (the paper's) [m]
  double track_front_m = 0.95;            ///< [m]
  double track_rear_m = 1.00;             ///< [m]
  double mass_kg = 850.0;                 ///< operating mass with operator [kg]
  double cg_ahead_of_rear_axle_m = 0.56;  ///< 40 % of the weight on the front axle [m]
  double cg_height_m = 0.60;              ///< above the ground at rest [m]
  /// Principal inertias about the COM [kg m^2]: a 2.6 x 1.2 x 1.0 m box of 850 kg as a bound,
  /// concentrated mass (engine, axles) lowering it.
  double inertia_roll_kgm2 = 160.0;
  double inertia_pitch_kgm2 = 420.0;
  double inertia_yaw_kgm2 = 450.0;
  double pivot_above_front_hub_m = 0.10;        ///< front-axle pivot height over the hub line [m]
  double pivot_stop_rad = 10.0 * M_PI / 180.0;  ///< front-axle oscillation stop [rad]
  TireOptions front = frontTire();              ///< both front tires [m, N, kg m^2]
  TireOptions rear = rearTire();                ///< both rear tires [m, N, kg m^2]
  DrivelineOptions driveline;                   ///< drive line and wheel-speed loop [N m, s]
  SteeringOptions steering;                     ///< steering servo and stop [rad, s]
  ImplementOptions implement;                   ///< the implement's draft [N, m, m/s]
  double antenna_offset_m = 0.4;  ///< GPS antenna behind the rear axle [m] (the paper's)
  double antenna_height_m = 2.0;  ///< GPS antenna above the ground at rest [m]
  SensorSuiteOptions sensors;     ///< the sensors' noise and faults (the paper's, Sec. 5)
  ImuOptions imu;                 ///< the IMU's mounting point, noise and faults
  // Contact and slip numerics.
  int contact_samples = 7;                    ///< terrain samples along the contact arc [-], >= 1
  double contact_arc_half_angle_rad = 0.45;   ///< arc sampled, each side of the nadir [rad]
  double envelope_smoothing_m = 0.003;        ///< soft-max length of the contact envelope [m], > 0
  double slip_speed_eps_mps = 0.01;           ///< v_eps of the slip denominator [m/s], > 0
  double bristle_damping_nspm = 2000.0;       ///< contact damping at standstill [N s/m], >= 0
  double bristle_damping_fade_mps = 0.2;      ///< it fades as 1 / (1 + (V / this)^2) [m/s], > 0
  double rolling_resistance_fade_mps = 0.05;  ///< rolling resistance ~ v / max(|v|, this) [m/s]
  double actuation_period_s = 0.005;          ///< the paper's actuation rate [s]
  double gravity_mps2 = 9.81;                 ///< [m/s^2]
  TerrainCollisionOptions collision;          ///< the chassis' ground shape
  ChassisBoxOptions chassis_box;              ///< the chassis' collision box
};

}  // namespace ft
