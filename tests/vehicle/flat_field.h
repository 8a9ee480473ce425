#pragma once
// A 10 m x 10 m field around the origin without bumps: analytic ground for the vehicle tests.

#include "terrain/terrain.h"

namespace ft {

inline TerrainOptions flatField() {
  TerrainOptions o;
  o.size_x_m = 10.0;
  o.size_y_m = 10.0;
  o.centre_x_m = 0.0;
  o.centre_y_m = 0.0;
  o.bump_rms_m = 0.0;
  return o;
}

}  // namespace ft
