#include "vehicle/tire_contact.h"

#include <algorithm>
#include <cmath>

#include "vehicle/tire_soil.h"

namespace ft {

TireContact::TireContact(const TireOptions& tire, const TireContactNumerics& numerics,
                         const ContactArc& arc, double static_load_n)
    : tire_(tire), numerics_(numerics), arc_(arc), static_load_n_(static_load_n) {}

ContactArc::Ground TireContact::ground(const Terrain& terrain, const Eigen::Vector3d& hub_W,
                                       const Eigen::Vector3d& heading_W) const {
  Eigen::Vector2d hxy(heading_W.x(), heading_W.y());
  const double norm = hxy.norm();
  hxy = norm > 1e-9 ? Eigen::Vector2d(hxy / norm) : Eigen::Vector2d(1.0, 0.0);
  return arc_.ground(terrain, hub_W, hxy);
}

void TireContact::contact(const ContactArc::Ground& ground, const SoilParams& soil, double tan_phi,
                          const Eigen::Vector3d& hub_W, const Eigen::Vector3d& heading_W,
                          const CarrierMotion& carrier, const WheelState& wheel,
                          TireContactState& s) const {
  const TireOptions& tire = tire_;
  const Eigen::Vector3d& n = ground.normal_W;
  s.n_W = n;
  const Eigen::Vector3d v_hub = carrier.velocity_W(hub_W);
  const double defl = (ground.nadir_z_m + tire.radius_m - hub_W.z()) * n.z();
  double load = 0.0;
  if (defl > 0.0) {
    const double defl_rate = -v_hub.dot(n);
    load = tire.radial_stiffness_npm * defl + tire.radial_damping_nspm * defl_rate +
           tire.bump_stop_stiffness_npm * std::max(0.0, defl - tire.bump_stop_deflection_m);
    load = std::max(load, 0.0);
  }
  s.deflection_m = std::max(defl, 0.0);
  s.load_n = load;
  const double d = std::clamp(defl, 0.0, tire.bump_stop_deflection_m);
  const double r_e = tire.radius_m - d / 3.0;
  const double half_chord = std::sqrt(std::max(2.0 * tire.radius_m * d - d * d, 0.0));
  const double length = std::max(2.0 * half_chord, kMinPatchLength_m);
  s.p_W_contact = hub_W - (tire.radius_m - d) * n;
  Eigen::Vector3d f = heading_W - heading_W.dot(n) * n;
  s.e_W_forward = f.normalized();
  s.e_W_left = n.cross(s.e_W_forward);
  const Eigen::Vector3d v_c = carrier.velocity_W(s.p_W_contact);
  ShearPatch patch;
  patch.normal_load_n = load;
  patch.length_m = length;
  patch.width_m = tire.width_m;
  patch.grip = tire.grip;
  patch.lateral_ratio = tire.lateral_ratio;
  WheelContact& c = s.wheel;
  c.vx_mps = v_c.dot(s.e_W_forward);
  c.vy_mps = v_c.dot(s.e_W_left);
  c.rolling_radius_m = r_e;
  c.load_n = load;
  c.fmax_n = shearCapacity(soil, tan_phi, patch);
  c.lateral_ratio = tire.lateral_ratio;
  c.length_over_modulus = length / soil.shear_modulus_m;
  const double v_ref = std::max(
      {std::abs(wheel.omega_radps * r_e), std::abs(c.vx_mps), numerics_.slip_speed_eps_mps});
  const double fade = v_ref / numerics_.bristle_damping_fade_mps;
  c.damping_nspm = numerics_.bristle_damping_nspm *
                   std::min(load / static_load_n_, kMaxDampingLoadRatio) / (1.0 + fade * fade);
  s.rolling_resistance_n = -soil.rolling_resistance * load * c.vx_mps /
                           std::max(std::abs(c.vx_mps), numerics_.rolling_resistance_fade_mps);
}

double TireContact::springEnergy_j(double deflection_m) const {
  const double d = deflection_m;
  const double stop = std::max(0.0, d - tire_.bump_stop_deflection_m);
  return 0.5 * tire_.radial_stiffness_npm * d * d +
         0.5 * tire_.bump_stop_stiffness_npm * stop * stop;
}

}  // namespace ft
