#include "vehicle/tractor_geometry.h"

namespace ft {
namespace {

// Static load per wheel of an axle [N].
double staticWheelLoad(const TractorOptions& o, bool front) {
  const double w = o.mass_kg * o.gravity_mps2;
  const double front_share = o.cg_ahead_of_rear_axle_m / o.wheelbase_m;
  return 0.5 * w * (front ? front_share : 1.0 - front_share);
}

}  // namespace

TractorGeometry tractorGeometry(const TractorOptions& o) {
  TractorGeometry g;
  const double l = o.wheelbase_m, a = o.cg_ahead_of_rear_axle_m, h = o.cg_height_m;
  const double load_f = staticWheelLoad(o, true), load_r = staticWheelLoad(o, false);
  g.static_load_n = {load_f, load_f, load_r, load_r};
  const double defl_f = load_f / o.front.radial_stiffness_npm;
  const double defl_r = load_r / o.rear.radial_stiffness_npm;
  g.static_deflection_front_m = defl_f;
  g.static_deflection_rear_m = defl_r;
  g.hub_front_z_B_m = o.front.radius_m - defl_f - h;
  g.hub_rear_z_B_m = o.rear.radius_m - defl_r - h;
  g.sensor_radius_m = o.rear.radius_m - defl_r / 3.0;
  g.p_B_rear_axle = Eigen::Vector3d(-a, 0.0, g.hub_rear_z_B_m);
  g.p_B_pivot = Eigen::Vector3d(l - a, 0.0, g.hub_front_z_B_m + o.pivot_above_front_hub_m);
  g.p_B_rear_left_hub = g.p_B_rear_axle + Eigen::Vector3d(0.0, 0.5 * o.track_rear_m, 0.0);
  g.p_B_rear_right_hub = g.p_B_rear_axle + Eigen::Vector3d(0.0, -0.5 * o.track_rear_m, 0.0);
  // The antenna's and the hitch's heights are over the ground at rest, the rear hubs r - d above.
  g.p_B_antenna =
      g.p_B_rear_axle +
      Eigen::Vector3d(-o.antenna_offset_m, 0.0, o.antenna_height_m - (o.rear.radius_m - defl_r));
  g.p_B_hitch =
      g.p_B_rear_axle + Eigen::Vector3d(-o.implement.hitch_behind_rear_axle_m, 0.0,
                                        o.implement.hitch_height_m - (o.rear.radius_m - defl_r));
  const ChassisBoxOptions& b = o.chassis_box;
  g.box.x_lo_m = -a - b.behind_rear_axle_m;
  g.box.x_hi_m = l - a + b.ahead_of_front_axle_m;
  g.box.y_half_m = b.half_width_m;
  g.box.z_lo_m = b.clearance_m - h;
  g.box.z_hi_m = b.top_m - h;
  g.box.friction = b.friction;
  return g;
}

}  // namespace ft
