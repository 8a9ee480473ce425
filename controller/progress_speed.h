#pragma once
// The longitudinal law of the geometric baselines, the LQR and the plug-in example: the wheel
// speed that follows the time-based reference's progress, with the estimated slip compensated,
//   u1 = clamp((v_ref(t) + k_s (s_ref(t) - s)) / kappa_hat, 0, u1_max),
// s the tractor's progress along the path (its windowed nearest point). Header-only, so a plug-in
// can use it without linking.

#include <algorithm>

#include "controller/reference.h"

namespace ft {

/// @param target            the time-based reference at t
/// @param progress_m        s, the tractor's arc length along the path [m]
/// @param kappa             kappa_hat, > 0 [-]
/// @param progress_gain_1ps k_s [1/s]
/// @param speed_max_mps     u1_max [m/s]
inline double progressSpeedCommand(const ReferencePoint& target, double progress_m, double kappa,
                                   double progress_gain_1ps, double speed_max_mps) {
  return std::clamp((target.speed_mps + progress_gain_1ps * (target.s_m - progress_m)) / kappa,
                    0.0, speed_max_mps);
}

}  // namespace ft
