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

}  // namespace ft
