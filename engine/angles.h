#pragma once
// Planar angles [rad]: headings about z (up), counter-clockwise from x (east).

#include <cmath>

namespace ft {

/// The angle `a` [rad] wrapped into [-pi, pi]: a - 2 pi k with k the integer nearest a / (2 pi)
/// (IEEE remainder, exact but for the rounding of 2 pi itself). Both ends can occur: an odd
/// multiple of pi keeps its sign. The difference of two headings is wrapPi(a - b).
inline double wrapPi(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace ft
