#pragma once
// Where the tractor's parts sit on the chassis (docs/design.md, section 8), from its numbers at
// static load on flat ground: the hubs at their tires' static deflections, the front-axle pivot,
// the antenna, the hitch and the chassis' collision box. Chassis frame B: x forward, y left, z up,
// origin at the centre of mass. SI units; wheels FL, FR, RL, RR.
//
//   static wheel load  W_f = m g a / (2 l),  W_r = m g (l - a) / (2 l)   (a: COM ahead of the
//   rear axle), static deflection d = W / k, hub height over the ground r - d.

#include <Eigen/Core>

#include <array>

#include "vehicle/bullet_chassis.h"
#include "vehicle/tractor_params.h"
#include "vehicle/wheel.h"

namespace ft {

struct TractorGeometry {
  std::array<double, 4> static_load_n{};   ///< per wheel [N]
  double static_deflection_front_m = 0.0;  ///< [m]
  double static_deflection_rear_m = 0.0;   ///< [m]
  double hub_front_z_B_m = 0.0;            ///< front hub line's height in B [m]
  double hub_rear_z_B_m = 0.0;             ///< rear hub line's height in B [m]
  /// Static rolling radius of the rear wheels, the wheel-speed sensor's: r - d / 3 [m].
  double sensor_radius_m = 0.0;
  Eigen::Vector3d p_B_rear_axle = Eigen::Vector3d::Zero();       ///< rear-axle centre [m]
  Eigen::Vector3d p_B_pivot = Eigen::Vector3d::Zero();           ///< front-axle pivot [m]
  Eigen::Vector3d p_B_rear_left_hub = Eigen::Vector3d::Zero();   ///< [m]
  Eigen::Vector3d p_B_rear_right_hub = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d p_B_antenna = Eigen::Vector3d::Zero();         ///< GPS antenna [m]
  Eigen::Vector3d p_B_hitch = Eigen::Vector3d::Zero();           ///< implement hitch [m]
  ChassisBox box;                                                ///< collision box [m]
};

/// The geometry of a tractor with these numbers.
TractorGeometry tractorGeometry(const TractorOptions& options);

}  // namespace ft
