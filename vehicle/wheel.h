#pragma once
// One wheel of the physical tractor (docs/design.md, section 8): its contact with the terrain,
// sampled along the contact arc, and its spin and slip states, integrated implicitly. Frames: W (x
// east, y north, z up); the wheel frame has x along the wheel's heading in the ground's tangent
// plane, y to its left, z along the ground normal. SI units.
//
// Contact: a rigid circle resting on sample k of the arc would put its nadir at
// g_k = h(p_k) - r (1 - cos theta_k); the ground seen by the hub is the smooth maximum of the g_k
// (a soft envelope, so bumps shorter than the patch are bridged instead of making the wheel hop),
// its normal the envelope-weighted mean of the sample normals.
//
// Slip (bristle-like relaxation, slip denominator V = max(|omega r|, |v_x|, v_eps)):
//   sigma_x s_x' = omega r - v_x - V s_x        sigma_y s_y' = -v_y - V s_y
//   I omega' = T - r F_x(s_x, s_y),    F = shear(s) + d(V) sigma s'   (d: contact damping)
// integrated by backward Euler, F_x linearized in s_x with its local slope, so the spin and the
// slip form one linear 2x2 step per wheel: omega+ = free_omega + torque_gain T.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "terrain/terrain.h"
#include "vehicle/tire_soil.h"
#include "vehicle/tractor_params.h"

namespace ft {

/// The tractor's wheels, in this order everywhere.
enum WheelIndex : int { kFL = 0, kFR = 1, kRL = 2, kRR = 3 };

/// The contact envelope of one tire: the arc's sample offsets, precomputed.
class ContactArc {
 public:
  static constexpr int kMaxSamples = 15;
  ContactArc(double radius_m, int samples, double half_angle_rad, double smoothing_m);

  struct Ground {
    double nadir_z_m = 0.0;  ///< envelope ground height at the hub's nadir [m]
    Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
    SoilType soil = SoilType::kWetGrass;
  };
  /// The ground under a hub at hub_W whose heading, projected on the horizontal, is heading_xy
  /// (unit).
  Ground ground(const Terrain& terrain, const Eigen::Vector3d& hub_W,
                const Eigen::Vector2d& heading_xy) const;

 private:
  int n_;
  double eps_;
  double offset_m_[kMaxSamples];
  double lift_m_[kMaxSamples];
  double bias_m_;  // soft-max excess on flat ground, removed so that flat ground is exact
};

/// Spin and slip states of one wheel.
struct WheelState {
  double omega_radps = 0.0;  ///< spin [rad/s]
  double slip_x = 0.0;       ///< longitudinal slip, + = driving [-]
  double slip_y = 0.0;       ///< lateral slip (tan of the slip angle, + = sliding right) [-]
};

/// Contact quantities of one tick, from the tractor's geometry.
struct WheelContact {
  double vx_mps = 0.0;              ///< contact-point velocity along the wheel [m/s]
  double vy_mps = 0.0;              ///< and to its left [m/s]
  double rolling_radius_m = 0.4;    ///< r_e [m]
  double load_n = 0.0;              ///< normal load [N]
  double fmax_n = 0.0;              ///< shear capacity [N]
  double lateral_ratio = 0.9;       ///< ellipse axes ratio [-]
  double length_over_modulus = 10;  ///< L / K [-]
  double damping_nspm = 0.0;        ///< contact damping d(V) [N s/m]
};

/// The implicit step of one wheel, in two halves around the drive line's torque split.
class WheelStep {
 public:
  /// First half: slip denominator, lateral slip update, linear spin response.
  void begin(const TireOptions& tire, double v_eps, const WheelState& state, const WheelContact& c,
             double dt_s);
  /// omega+ = freeOmega() + torqueGain() T for a drive torque T.
  double freeOmega() const { return free_omega_; }
  double torqueGain() const { return torque_gain_; }
  /// Second half, for the chosen omega+: new state and the ground's force on the wheel in the
  /// wheel frame (fx, fy) — the linearized force the spin update used — on the friction ellipse
  /// at most.
  void end(double omega_plus, WheelState& state, double& fx_n, double& fy_n) const;

 private:
  WheelContact c_;
  double dt_ = 0.0, sigma_x_ = 0.0, sigma_y_ = 0.0, v_ref_ = 0.0, a_x_ = 1.0;
  double slip_x0_ = 0.0, slip_y0_ = 0.0, slip_y1_ = 0.0;
  double free_omega_ = 0.0, torque_gain_ = 0.0;
  ShearForces f0_;    // shear at (s_x, s_y+)
  double g_x_ = 0.0;  // dF_x/ds_x with the contact damping
};

}  // namespace ft
