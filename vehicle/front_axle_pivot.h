#pragma once
// The tractor's oscillating front axle (docs/design.md, section 8): a massless beam on a pivot on
// the chassis' x_B axis, carrying the two front hubs, free to roll relative to the chassis up to a
// mechanical stop. Frames: W (x east, y north, z up); chassis B (x forward, y left, z up). SI
// units; angles in rad.
//
// A massless axle carries equal tire deflections on both sides until it reaches its stop, so its
// angle phi about x_B follows the two envelope grounds g_L, g_R under the hubs:
//   g_L - g_R = z_L - z_R = t (R_zy cos phi + R_zz sin phi)
//   phi = asin(q / rho) - atan2(R_zy, R_zz),   q = (g_L - g_R) / t,   rho = hypot(R_zy, R_zz)
// clamped to +-stop. Off the stop the pivot passes no moment about its axis.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ft {

class FrontAxlePivot {
 public:
  /// @param p_B_pivot   the pivot in B [m]
  /// @param track_m     front track t [m], > 0
  /// @param hub_below_m hubs below the pivot [m]
  /// @param stop_rad    oscillation stop [rad], > 0
  FrontAxlePivot(const Eigen::Vector3d& p_B_pivot, double track_m, double hub_below_m,
                 double stop_rad);

  /// The pivot in W for the chassis' centre of mass p_W and rotation R_WB [m].
  Eigen::Vector3d pivot_W(const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_WB) const {
    return p_W + R_WB * p_B_pivot_;
  }
  /// The left and right hubs in W at the present angle, for the pivot at pivot_W [m].
  void hubs_W(const Eigen::Vector3d& pivot_W, const Eigen::Matrix3d& R_WB, Eigen::Vector3d& left,
              Eigen::Vector3d& right) const;
  /// Sets the angle for the envelope grounds under the left and right hubs [m] (equation above);
  /// the angle's rate is the one-step difference over dt_s, for the tire dampers.
  void settle(double ground_left_m, double ground_right_m, const Eigen::Matrix3d& R_WB,
              double dt_s);
  /// The moment the pivot passes to the chassis of a moment about it: all of it on the stop,
  /// otherwise all but the part about the axle's axis x_B (unit, in W).
  void passMoment(const Eigen::Vector3d& e_x_W, Eigen::Vector3d& moment) const;

  double angle_rad() const { return angle_rad_; }
  double rate_radps() const { return rate_radps_; }

 private:
  Eigen::Vector3d p_B_pivot_;
  Eigen::Vector3d p_P_left_hub_, p_P_right_hub_;  // from the pivot, at zero angle, in B
  double track_m_;
  double stop_rad_;
  double angle_rad_ = 0.0;
  double rate_radps_ = 0.0;
};

}  // namespace ft
