#pragma once
// Tire–soil shear forces (docs/design.md, section 8): the Janosi–Hanamoto shear curve of the
// contact patch on combined slip, capped by a friction ellipse. Wheel frame: x forward along the
// wheel's heading in the ground plane, y to its left. SI units.
//
//   s = |(s_x, s_y)|,   x = s L / K,   g(x) = 1 - (1 - e^{-x}) / x      (Janosi & Hanamoto 1961)
//   F_max = grip min(A c + W tan(phi), mu_s W),   A = b L
//   F = F_max(theta) g(x) (s_x, s_y) / s,   F_max(theta) on the ellipse (F_max, lateral F_max)
//
// g rises as x/2 near 0 and tends to 1: the shear force builds over the patch as the shear
// displacement j = s L grows against the soil's shear deformation modulus K.

#include "terrain/soil.h"

namespace ft {

/// g(x) = 1 - (1 - e^{-x}) / x, for x >= 0, written with expm1 (exact near 0).
double janosiHanamotoShape(double x);
/// dg/dx, for x >= 0.
double janosiHanamotoShapeSlope(double x);

/// The contact patch and the wheel's grip factors.
struct ShearPatch {
  double normal_load_n = 0.0;  ///< W [N], >= 0
  double length_m = 0.2;       ///< L, contact length [m], > 0
  double width_m = 0.2;        ///< b, contact width [m], > 0
  double grip = 1.0;           ///< tread factor on F_max [-]
  double lateral_ratio = 0.9;  ///< lateral / longitudinal F_max (the ellipse's axes) [-]
};

/// Shear forces and their local slopes.
struct ShearForces {
  double fx_n = 0.0;      ///< longitudinal force on the wheel from the ground [N]
  double fy_n = 0.0;      ///< lateral force [N]
  double dfx_dsx = 0.0;   ///< dFx/ds_x [N]
  double dfy_dsy = 0.0;   ///< dFy/ds_y [N]
  double fmax_x_n = 0.0;  ///< longitudinal axis of the friction ellipse [N]
  double fmax_y_n = 0.0;  ///< lateral axis [N]
};

/// Longitudinal shear capacity F_max = grip min(A c + W tan(phi), mu_s W) [N].
double shearCapacity(const SoilParams& soil, const ShearPatch& patch);
/// The same with tan(phi) given (the tires' inner loop).
double shearCapacity(const SoilParams& soil, double tan_phi, const ShearPatch& patch);

/// Forces of the combined slip (s_x, s_y) on one patch. The derivatives are those of the
/// isotropic curve (the direction dependence of the ellipse's radius is left out): they only
/// serve the implicit integration.
ShearForces soilShear(const SoilParams& soil, const ShearPatch& patch, double s_x, double s_y);
/// The same with the capacity F_max and L / K computed once (the tires' inner loop).
ShearForces soilShear(double fmax_n, double lateral_ratio, double length_over_modulus, double s_x,
                      double s_y);

/// Scales (fx, fy) onto the friction ellipse when it lies outside.
void clampToEllipse(double fmax_x, double fmax_y, double& fx, double& fy);

}  // namespace ft
