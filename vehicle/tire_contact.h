#pragma once
// One tire's contact with the ground in one physics tick (docs/design.md, section 8): the ground
// under the hub (the contact envelope of wheel.h), the tire's radial spring, the contact point and
// frame, the contact patch the shear forces act on, and rolling resistance. Frames: W (x east,
// y north, z up); the contact frame has e_f along the wheel's heading in the ground's tangent
// plane, e_l to its left, n the ground normal. SI units.
//
//   deflection d = (g + r - z_hub) n_z,   load W = max(k d + c d' + k_stop max(0, d - d_stop), 0)
//   (W = 0 off the ground, d' = -v_hub . n), effective rolling radius r_e = r - d / 3,
//   patch length L = max(2 sqrt(2 r d - d^2), L_min) with d clamped to [0, d_stop],
//   contact damping d(V) = d_0 min(W / W_0, 2) / (1 + (V / V_fade)^2),
//   rolling resistance F_rr = -c_rr(soil) W v_x / max(|v_x|, v_rr),
// W_0 the wheel's static load, V = max(|omega r_e|, |v_x|, v_eps) the slip denominator.

#include <Eigen/Core>

#include "terrain/terrain.h"
#include "vehicle/tractor_params.h"
#include "vehicle/wheel.h"

namespace ft {

/// Slip and contact numerics shared by the four tires.
struct TireContactNumerics {
  double slip_speed_eps_mps = 0.01;           ///< v_eps [m/s], > 0
  double bristle_damping_nspm = 2000.0;       ///< d_0 [N s/m], >= 0
  double bristle_damping_fade_mps = 0.2;      ///< V_fade [m/s], > 0
  double rolling_resistance_fade_mps = 0.05;  ///< v_rr [m/s], > 0
};

/// The rigid motion a wheel hangs on: the chassis (centre of mass p_W, velocity v_W, angular
/// velocity w_W) and, for a wheel on the oscillating front axle, the axle's roll rate about its
/// pivot's axis.
struct CarrierMotion {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d w_W = Eigen::Vector3d::Zero();  ///< [rad/s]
  bool on_pivot = false;
  Eigen::Vector3d pivot_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitX();  ///< the pivot's axis (unit) [-]
  double pivot_rate_radps = 0.0;                      ///< [rad/s]
  /// Velocity in W of the carrier's point at q_W [m/s].
  Eigen::Vector3d velocity_W(const Eigen::Vector3d& q_W) const {
    Eigen::Vector3d v = v_W + w_W.cross(q_W - p_W);
    if (on_pivot) v += pivot_rate_radps * axis_W.cross(q_W - pivot_W);
    return v;
  }
};

/// One tick's contact of one tire.
struct TireContactState {
  WheelContact wheel;                                      ///< what the wheel's implicit step needs
  Eigen::Vector3d p_W_contact = Eigen::Vector3d::Zero();   ///< contact point [m]
  Eigen::Vector3d e_W_forward = Eigen::Vector3d::UnitX();  ///< e_f [-]
  Eigen::Vector3d e_W_left = Eigen::Vector3d::UnitY();     ///< e_l [-]
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();          ///< ground normal [-]
  double load_n = 0.0;                                     ///< W [N]
  double deflection_m = 0.0;                               ///< d, >= 0 [m]
  double rolling_resistance_n = 0.0;                       ///< F_rr along e_f [N]
  /// The ground's force on the wheel in W [N] for the shear (fx, fy) along (e_f, e_l) [N].
  Eigen::Vector3d force_W(double fx_n, double fy_n) const {
    return (fx_n + rolling_resistance_n) * e_W_forward + fy_n * e_W_left + load_n * n_W;
  }
};

class TireContact {
 public:
  /// Shortest contact patch, against a vanishing patch at touch-down [m].
  static constexpr double kMinPatchLength_m = 0.02;
  /// The contact damping stops growing with the load at this multiple of the static load [-].
  static constexpr double kMaxDampingLoadRatio = 2.0;

  /// @param static_load_n W_0 [N], > 0
  TireContact(const TireOptions& tire, const TireContactNumerics& numerics, const ContactArc& arc,
              double static_load_n);

  /// The envelope ground under the hub at hub_W for the wheel heading heading_W (in W; its
  /// horizontal projection orients the arc).
  ContactArc::Ground ground(const Terrain& terrain, const Eigen::Vector3d& hub_W,
                            const Eigen::Vector3d& heading_W) const;
  /// The contact on that ground, into `out` (every field), for the hub at hub_W on the carrier,
  /// in the soil (with tan phi given), the wheel spinning as in `wheel`.
  void contact(const ContactArc::Ground& ground, const SoilParams& soil, double tan_phi,
               const Eigen::Vector3d& hub_W, const Eigen::Vector3d& heading_W,
               const CarrierMotion& carrier, const WheelState& wheel, TireContactState& out) const;

  const TireOptions& tire() const { return tire_; }
  const ContactArc& arc() const { return arc_; }
  double staticLoad_n() const { return static_load_n_; }
  /// Energy stored in the tire spring and the bump stop at deflection d [J].
  double springEnergy_j(double deflection_m) const;

 private:
  TireOptions tire_;
  TireContactNumerics numerics_;
  ContactArc arc_;
  double static_load_n_;
};

}  // namespace ft
