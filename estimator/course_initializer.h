#pragma once
// Start-up of an estimator that knows no heading (docs/design.md, section 4): the tractor's heading
// is taken from the GPS course once the antenna has moved far enough from its first valid fix.
// Until then the estimators report the GPS position with a guessed heading and p = 1 ("standing").
// Frames: world x east, y north; headings counter-clockwise from +x. SI units.

#include <Eigen/Core>

#include <cmath>

#include "engine/types.h"

namespace ft {

/// Options of the start-up, shared by the MHE and the EKF.
struct StartupOptions {
  /// Antenna displacement from the first valid fix that fixes the course [m]. At GPS sigma
  /// 0.03 m a 0.5 m baseline gives the heading to about 5 deg, well inside the MHE's prior.
  double course_min_distance_m = 0.5;
  /// Heading reported before the course is known [rad].
  double heading_guess_rad = 0.0;
};

/// Watches the GPS fixes until the course is known.
class CourseInitializer {
 public:
  explicit CourseInitializer(const StartupOptions& options) : options_(options) {}

  /// Feeds one sample; true once the course is known (this sample included).
  bool add(const Measurement& y);
  bool ready() const { return ready_; }
  /// Course of the antenna from its first valid fix to the latest one [rad]; reversed when the
  /// wheels turned backwards on the way. Only meaningful once ready().
  double heading_rad() const { return heading_rad_; }
  const StartupOptions& options() const { return options_; }

 private:
  StartupOptions options_;
  bool have_first_ = false;
  bool ready_ = false;
  Eigen::Vector2d first_fix_ = Eigen::Vector2d::Zero();
  // Sum of the measured wheel speeds since the first fix; only its sign is used (driving backwards
  // turns the course around), so the sample period is left out.
  double wheel_travel_m_ = 0.0;
  double heading_rad_ = 0.0;
};

/// Rear-axle position from the antenna position and the heading (inverse of Eq. 6's GPS rows).
inline Eigen::Vector2d rearAxleFromAntenna(const Eigen::Vector2d& antenna_W_m, double beta_rad,
                                           double antenna_offset_m) {
  return antenna_W_m + antenna_offset_m * Eigen::Vector2d(std::cos(beta_rad), std::sin(beta_rad));
}

/// The state of a start from a fix: the rear axle from the antenna position `antenna_W_m`, the
/// heading `beta_rad` and the steering angle `delta_rad`.
///
/// Written element by element: a comma initializer that starts with a 2-vector and goes on with
/// scalars makes GCC 12 at -O3 -mavx2 warn -Warray-bounds about a 4-wide load it never executes
/// (the native build's -Werror turned that into an error).
inline StateVec stateFromFix(const Eigen::Vector2d& antenna_W_m, double beta_rad, double delta_rad,
                             double antenna_offset_m) {
  const Eigen::Vector2d p_W = rearAxleFromAntenna(antenna_W_m, beta_rad, antenna_offset_m);
  StateVec x;
  x(Ix::x) = p_W.x();
  x(Ix::y) = p_W.y();
  x(Ix::beta) = beta_rad;
  x(Ix::delta) = delta_rad;
  return x;
}

/// stateFromFix() augmented with kappa = mu = 1 (no slip, full steering authority).
inline AugVec augStateFromFix(const Eigen::Vector2d& antenna_W_m, double beta_rad,
                              double delta_rad, double antenna_offset_m) {
  AugVec z;
  z.head<kNx>() = stateFromFix(antenna_W_m, beta_rad, delta_rad, antenna_offset_m);
  z(Ix::kappa) = 1.0;
  z(Ix::mu) = 1.0;
  return z;
}

}  // namespace ft
