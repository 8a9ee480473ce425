// Interpolation of a 5 Hz record for the video (render/run_track.h).

#include "render/run_track.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/angles.h"
#include "tests/render/video_test_support.h"

namespace ft {
namespace {

constexpr double kExact = 1e-12;

TEST(RunTrack, PassesThroughTheSamples) {
  const RunTrack r = testing::circleTrack(4.0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const TrackState s = r.at(r.t_s[i]);
    EXPECT_NEAR((s.p_W_true - r.p_W_true[i]).norm(), 0.0, kExact) << "sample " << i;
    EXPECT_NEAR(s.heading_rad, r.heading_rad[i], kExact) << "sample " << i;
  }
}

TEST(RunTrack, FollowsTheCircleBetweenSamples) {
  // Straight lines between 5 Hz samples of a 12 m circle would cut inside it by the chord's
  // sagitta at mid-interval; the cubic must stay ten times closer.
  const double radius = 12.0;
  const RunTrack r = testing::circleTrack(4.0, radius);
  const double chord_sagitta = radius * (1.0 - std::cos(0.5 * 1.5 * 0.2 / radius));
  for (double t = 0.3; t < 3.7; t += 0.04) {
    const TrackState s = r.at(t);
    const double off = std::abs((s.p_W_true - Eigen::Vector2d(15.0, 22.5)).norm() - radius);
    EXPECT_LT(off, 0.1 * chord_sagitta) << "t = " << t;
    EXPECT_NEAR(s.heading_rad, 1.5 * t / radius + M_PI / 2, 1e-4) << "t = " << t;
  }
}

TEST(RunTrack, UnwrapsTheHeadingAndCountsTheDistance) {
  RunTrack r = testing::circleTrack(2.0);
  for (double& h : r.heading_rad) h = wrapPi(h + 3.0);  // wraps at ±pi
  r.finish();
  for (std::size_t i = 1; i < r.size(); ++i) {
    EXPECT_LT(std::abs(r.heading_rad[i] - r.heading_rad[i - 1]), 0.1);
  }
  EXPECT_NEAR(r.travel_m.back(), 1.5 * 2.0, 1e-3);
  EXPECT_NEAR(r.at(1.0).travel_m, 1.5, 1e-3);
}

TEST(RunTrack, ClampsOutsideTheRecordAndRejectsBadTimes) {
  const RunTrack r = testing::circleTrack(2.0);
  EXPECT_EQ(r.at(-5.0).k, 0u);
  EXPECT_NEAR((r.at(99.0).p_W_true - r.p_W_true.back()).norm(), 0.0, kExact);
  RunTrack bad = testing::circleTrack(1.0);
  bad.t_s[3] = bad.t_s[2];
  EXPECT_THROW(bad.finish(), std::runtime_error);
}

}  // namespace
}  // namespace ft
