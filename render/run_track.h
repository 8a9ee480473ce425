#pragma once
// What the video shows of a recorded run (docs/design.md, section 10: samples.csv), one entry per
// 0.2 s sample, and the interpolation that turns 5 Hz samples into smooth motion at the video's
// rate: the true pose through a cubic Hermite spline whose tangents are central differences of the
// samples (Catmull–Rom on the sample times), so position and heading are C1 across samples; the
// rest (estimates, errors) linearly. The heading is unwrapped on reading. The tractor's height,
// roll and pitch are not recorded at the sample rate; the renderer takes them from the ground
// under the wheels at every frame (render/tractor_model.h: placeOnTerrain), which is exact for
// the drawn terrain and finer than the 5 Hz record.
// Frames: W (x east, y north, z up). SI units.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "render/csv_table.h"

namespace ft {

/// Largest |coordinate| of a position in a recorded run [m]: a reference lies within 100 km of
/// its origin (controller/reference.h) and a run lasts at most an hour, so anything beyond 1000 km
/// is not a record of this program (a NaN, an infinity or a corrupted number).
inline constexpr double kRecordCoordinateLimit_m = 1e6;

/// The interpolated state at one time.
struct TrackState {
  Eigen::Vector2d p_W_true = Eigen::Vector2d::Zero();  ///< rear-axle centre [m]
  Eigen::Vector2d p_W_est = Eigen::Vector2d::Zero();   ///< its estimate [m]
  double heading_rad = 0.0;                            ///< true heading, unwrapped
  double steer_rad = 0.0;                              ///< true bicycle-equivalent angle
  double travel_m = 0.0;                               ///< distance along the true path
  double kappa_hat = 1.0, mu_hat = 1.0;                ///< estimates [-]
  double error_true_m = 0.0;  ///< time-based tracking error with the true position [m]
  double error_est_m = 0.0;   ///< with the estimated position [m]
  std::size_t k = 0;          ///< the sample interval [t_k, t_k+1) holding the time
};

struct RunTrack {
  std::vector<double> t_s;
  std::vector<Eigen::Vector2d> p_W_true, p_W_est, p_W_ref, p_W_gps;
  std::vector<std::uint8_t> gps_valid;
  std::vector<double> heading_rad, steer_rad, travel_m, kappa_hat, mu_hat, error_true_m,
      error_est_m;

  /// Reads samples.csv's columns t_s, true_x_m, true_y_m, true_heading_rad, true_delta_rad,
  /// est_x_m, est_y_m, est_kappa, est_mu, ref_x_m, ref_y_m, meas_gps_x_m, meas_gps_y_m, gps_valid,
  /// time_error_true_m, time_error_est_m. Throws CsvError naming the line and column for a missing
  /// column, a time that is not finite or does not increase, or a position or angle that is not
  /// finite or lies beyond kRecordCoordinateLimit_m; std::runtime_error for fewer than two samples.
  /// A GPS fix beyond the limit (a faulted sensor's NaN) is read as invalid, at the true position.
  static RunTrack fromSamples(const CsvTable& samples);
  /// Fills travel_m and unwraps heading_rad, then checks the sizes and times as fromSamples does.
  void finish();

  std::size_t size() const { return t_s.size(); }
  double startTime() const { return t_s.front(); }
  double endTime() const { return t_s.back(); }
  /// The interval k with t_k <= t < t_k+1 (clamped to the first and last interval).
  std::size_t intervalAt(double t) const;
  /// The state at time t, clamped to [startTime(), endTime()]. No allocation.
  TrackState at(double t) const;
};

}  // namespace ft
