#pragma once
// Shared by the video tests and the benchmark: a synthetic record (a tractor driving a circle
// arc, as samples.csv would hold it at 5 Hz) and a small field.

#include <cmath>

#include "render/run_track.h"
#include "terrain/terrain.h"

namespace ft::testing {

/// A record of `duration_s` at 5 Hz: the rear axle on a circle of `radius_m` about (cx, cy) at
/// 1.5 m/s, starting due east of the centre heading north; the estimate 0.2 m outside; a
/// GPS fix every sample, every tenth one invalid; errors growing linearly.
inline RunTrack circleTrack(double duration_s, double radius_m = 12.0, double cx = 15.0,
                            double cy = 22.5) {
  RunTrack r;
  const double speed = 1.5, dt = 0.2;
  for (int i = 0; i * dt <= duration_s + 1e-9; ++i) {
    const double t = i * dt, a = speed * t / radius_m;
    const Eigen::Vector2d radial(std::cos(a), std::sin(a));
    r.t_s.push_back(t);
    r.p_W_true.push_back(Eigen::Vector2d(cx, cy) + radius_m * radial);
    r.p_W_est.push_back(Eigen::Vector2d(cx, cy) + (radius_m + 0.2) * radial);
    const double ar = speed * (t + 0.2) / radius_m;
    r.p_W_ref.push_back(Eigen::Vector2d(cx, cy) +
                        radius_m * Eigen::Vector2d(std::cos(ar), std::sin(ar)));
    r.p_W_gps.push_back(Eigen::Vector2d(cx, cy) + (radius_m + 0.05) * radial);
    r.gps_valid.push_back(i % 10 == 9 ? 0 : 1);
    r.heading_rad.push_back(a + M_PI / 2);
    r.steer_rad.push_back(std::atan(1.4 / radius_m));
    r.kappa_hat.push_back(0.9);
    r.mu_hat.push_back(0.8);
    r.error_true_m.push_back(0.01 * t);
    r.error_est_m.push_back(0.012 * t);
  }
  r.finish();
  return r;
}

/// The paper field's default terrain with mud patches, as the paper scenario makes it.
inline TerrainOptions paperField() {
  TerrainOptions o;
  o.size_x_m = 70.0;
  o.size_y_m = 86.0;
  o.patch_fraction = 0.15;
  return o;
}

}  // namespace ft::testing
