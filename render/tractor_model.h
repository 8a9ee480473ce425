#pragma once
// The tractor as the video draws it (docs/design.md, section 8 for its geometry): a compact tractor
// after the paper's New Holland TZ25DA — chassis and bonnet, fenders, seat, a roll bar carrying the
// GPS antenna, four wheels (the front ones steered with Ackermann geometry), and a mounted weeding
// implement behind. Pure geometry on the CPU, so that it can be tested without a GL context.
// Frames: world W (x east, y north, z up); body frame B at the rear-axle centre, x forward,
// y left, z up. The renderer draws relative to a scene origin (the field's centre), in float.

#include <Eigen/Core>

#include <array>
#include <vector>

#include "terrain/terrain.h"

namespace ft {

/// A vertex of lit, vertex-coloured geometry: position, unit normal, RGB colour as displayed (no
/// gamma step).
struct LitVertex {
  float p[3];
  float n[3];
  float c[3];
};

/// Dimensions of the drawn tractor [m].
struct TractorGeometry {
  double wheelbase_m = 1.4;         ///< rear to front axle
  double rear_track_m = 1.1;        ///< between the rear wheels' centre planes
  double front_track_m = 1.0;       ///< between the front wheels' centre planes
  double rear_radius_m = 0.45;      ///< rear tyre radius
  double front_radius_m = 0.30;     ///< front tyre radius
  double rear_width_m = 0.28;       ///< rear tyre width
  double front_width_m = 0.18;      ///< front tyre width
  double antenna_offset_m = 0.4;    ///< GPS antenna behind the rear axle
  double antenna_height_m = 2.0;    ///< GPS antenna above the ground
  double implement_offset_m = 1.3;  ///< toolbar behind the rear axle
  double implement_width_m = 1.8;   ///< toolbar width
};

/// Where the tractor is: rear-axle centre in W, attitude and steering.
struct TractorPose {
  Eigen::Vector3d p_W_axle = Eigen::Vector3d::Zero();  ///< rear-axle centre [m]
  double yaw_rad = 0.0;                                ///< heading, from east, CCW
  double roll_rad = 0.0;                               ///< + = left side up
  double pitch_rad = 0.0;                              ///< + = nose up
  double steer_rad = 0.0;  ///< bicycle-equivalent front steering angle, + = left
  double travel_m = 0.0;   ///< distance rolled so far (spins the wheels)
};

/// The pose of a tractor standing on `terrain` at (x, y) with heading yaw: the rear axle at its
/// wheels' radius above the ground under the rear wheels, roll from the rear axle (the front axle
/// pivots), pitch from the mean ground height under each axle.
TractorPose placeOnTerrain(const Terrain& terrain, const TractorGeometry& g, double x_m, double y_m,
                           double yaw_rad, double steer_rad, double travel_m);

/// Road-wheel angles of the front wheels for a bicycle-equivalent angle: Ackermann geometry,
/// tan(delta_i) = l tan(delta) / (l -+ t/2 tan(delta)), left first.
std::array<double, 2> ackermannAngles(const TractorGeometry& g, double steer_rad);

/// Index of each wheel in the part transforms.
enum TractorPart { kBody = 0, kWheelFL = 1, kWheelFR = 2, kWheelRL = 3, kWheelRR = 4 };
inline constexpr int kTractorParts = 5;

/// The tractor's meshes (triangles, in their part frames) and the transforms that place them.
class TractorModel {
 public:
  explicit TractorModel(const TractorGeometry& g = TractorGeometry{});

  const TractorGeometry& geometry() const { return g_; }
  /// Chassis, roll bar, antenna and implement, in B.
  const std::vector<LitVertex>& body() const { return body_; }
  /// A wheel about its own centre, axle along y; the front mesh for FL and FR, the rear for RL, RR.
  const std::vector<LitVertex>& frontWheel() const { return front_wheel_; }
  const std::vector<LitVertex>& rearWheel() const { return rear_wheel_; }

  /// Column-major model matrices of the parts (index: TractorPart), relative to `origin_W`.
  std::array<Eigen::Matrix4f, kTractorParts> partTransforms(const TractorPose& pose,
                                                            const Eigen::Vector3d& origin_W) const;
  /// The antenna's phase centre in W for a pose.
  Eigen::Vector3d antenna_W(const TractorPose& pose) const;

  /// Body colours, for tests that look for them in a frame (RGB as displayed).
  static Eigen::Vector3f chassisColour() { return {0.78f, 0.07f, 0.05f}; }

 private:
  TractorGeometry g_;
  std::vector<LitVertex> body_, front_wheel_, rear_wheel_;
};

}  // namespace ft
