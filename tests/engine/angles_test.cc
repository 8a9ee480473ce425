// wrapPi on exact cases: angles already in range, whole turns added, the ends of the range.
#include "engine/angles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ft {
namespace {

// Rounding of k * 2 pi for the few turns added below [rad].
constexpr double kTurnRounding_rad = 1e-14;

TEST(WrapPi, LeavesAnglesInsideTheRangeUnchanged) {
  for (double a : {0.0, 0.5, -0.5, 3.0, -3.0, M_PI - 1e-12, -(M_PI - 1e-12)}) {
    EXPECT_EQ(wrapPi(a), a) << a;
  }
}

TEST(WrapPi, RemovesWholeTurns) {
  for (int k : {-3, -1, 1, 2, 5}) {
    for (double a : {0.0, 1.0, -2.5, 3.1}) {
      EXPECT_NEAR(wrapPi(a + 2.0 * M_PI * k), a, kTurnRounding_rad) << a << " + " << k << " turns";
    }
  }
}

TEST(WrapPi, MapsIntoMinusPiToPi) {
  for (double a = -50.0; a <= 50.0; a += 0.37) {
    const double w = wrapPi(a);
    EXPECT_LE(std::abs(w), M_PI) << a;
    // Same direction: the wrapped angle differs by whole turns only.
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12) << a;
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12) << a;
  }
}

TEST(WrapPi, OddMultiplesOfPiLandOnAnEnd) {
  EXPECT_EQ(std::abs(wrapPi(M_PI)), M_PI);
  EXPECT_EQ(std::abs(wrapPi(-M_PI)), M_PI);
  EXPECT_NEAR(std::abs(wrapPi(3.0 * M_PI)), M_PI, kTurnRounding_rad);
}

}  // namespace
}  // namespace ft
