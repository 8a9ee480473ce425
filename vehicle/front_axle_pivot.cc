#include "vehicle/front_axle_pivot.h"

#include <algorithm>
#include <cmath>

#include "engine/angles.h"

namespace ft {
namespace {

// A hub's offset from the pivot, q in B at zero angle, rolled by (c, s) = (cos, sin) phi about
// x_B and taken to W.
inline Eigen::Vector3d rolledOffset_W(const Eigen::Matrix3d& R, const Eigen::Vector3d& q, double c,
                                      double s) {
  return Eigen::Vector3d(R * Eigen::Vector3d(q.x(), c * q.y() - s * q.z(), s * q.y() + c * q.z()));
}

}  // namespace

FrontAxlePivot::FrontAxlePivot(const Eigen::Vector3d& p_B_pivot, double track_m, double hub_below_m,
                               double stop_rad)
    : p_B_pivot_(p_B_pivot),
      p_P_left_hub_(0.0, 0.5 * track_m, -hub_below_m),
      p_P_right_hub_(0.0, -0.5 * track_m, -hub_below_m),
      track_m_(track_m),
      stop_rad_(stop_rad) {}

void FrontAxlePivot::hubs_W(const Eigen::Vector3d& pivot_W, const Eigen::Matrix3d& R_WB,
                            Eigen::Vector3d& left, Eigen::Vector3d& right) const {
  const double c = std::cos(angle_rad_), s = std::sin(angle_rad_);
  left = pivot_W + rolledOffset_W(R_WB, p_P_left_hub_, c, s);
  right = pivot_W + rolledOffset_W(R_WB, p_P_right_hub_, c, s);
}

void FrontAxlePivot::settle(double ground_left_m, double ground_right_m,
                            const Eigen::Matrix3d& R_WB, double dt_s) {
  const double q = (ground_left_m - ground_right_m) / track_m_;
  const double rzy = R_WB(2, 1), rzz = R_WB(2, 2);
  const double rho = std::hypot(rzy, rzz);
  const double phi = std::asin(std::clamp(q / rho, -1.0, 1.0)) - std::atan2(rzy, rzz);
  const double phi_new = std::clamp(wrapPi(phi), -stop_rad_, stop_rad_);
  rate_radps_ = (phi_new - angle_rad_) / dt_s;
  angle_rad_ = phi_new;
}

void FrontAxlePivot::passMoment(const Eigen::Vector3d& e_x_W, Eigen::Vector3d& moment) const {
  if (std::abs(angle_rad_) < stop_rad_) moment -= moment.dot(e_x_W) * e_x_W;
}

}  // namespace ft
