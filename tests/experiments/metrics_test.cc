// The run metrics (experiments/metrics.h) on synthetic records whose errors are known.

#include "experiments/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ft {
namespace {

/// Samples every 0.2 s over [0, 60] s whose true (and estimated) rear axle sits at the reference
/// point of its time shifted by `along` metres along the path and `lateral(k)` to its left.
template <class Lateral>
std::vector<SampleRecord> offsetRecord(const Reference& ref, double along, Lateral lateral) {
  std::vector<SampleRecord> out;
  for (int k = 0; k <= 300; ++k) {
    SampleRecord r;
    r.t_s = 0.2 * k;
    const ReferencePoint p = ref.at(r.t_s);
    const Eigen::Vector2d t(std::cos(p.heading_rad), std::sin(p.heading_rad));
    const Eigen::Vector2d n(-t.y(), t.x());
    const Eigen::Vector2d pos = Eigen::Vector2d(p.x_m, p.y_m) + along * t + lateral(k) * n;
    r.truth.x = StateVec(pos.x(), pos.y(), p.heading_rad, 0.0);
    r.estimate.x = r.truth.x;
    out.push_back(r);
  }
  return out;
}

TEST(Metrics, ALagAndAnOffsetAreSplitIntoTheirComponents) {
  const Reference ref = Reference::paperPattern();
  const RunMetrics m =
      computeMetrics(offsetRecord(ref, -0.3, [](int) { return 0.1; }), ref, MetricsOptions{});
  // Scored from 15 s: samples 75 .. 300.
  EXPECT_EQ(m.along_track_true.all.count, 226);
  EXPECT_NEAR(m.along_track_true.all.mean, -0.3, 1e-9);
  EXPECT_NEAR(m.along_track_true.all.sd, 0.0, 1e-9);
  EXPECT_NEAR(m.lateral_true.strips.mean, 0.1, 1e-9);
  EXPECT_NEAR(m.lateral_true.headlands.mean, 0.1, 1e-9);
  EXPECT_NEAR(m.time_error_true.all.mean, std::hypot(0.3, 0.1), 1e-9);
  EXPECT_GT(m.lateral_true.headlands.count, 0);
  for (const SampleDerived& d : m.derived) {
    EXPECT_NEAR(d.along_track_true_m, -0.3, 1e-9);
    EXPECT_NEAR(d.lateral_true_m, 0.1, 1e-9);
  }
}

TEST(Metrics, AWeaveHasNoLateralBiasAndItsAmplitudeAsSpread) {
  const Reference ref = Reference::paperPattern();
  const RunMetrics m = computeMetrics(
      offsetRecord(ref, 0.0, [](int k) { return k % 2 == 0 ? 0.2 : -0.2; }), ref, MetricsOptions{});
  EXPECT_NEAR(m.lateral_true.all.mean, 0.0, 1e-9);  // 113 samples at +0.2 m, 113 at -0.2 m
  EXPECT_NEAR(m.lateral_true.all.sd, 0.2, 1e-4);
  EXPECT_NEAR(m.time_error_true.all.mean, 0.2, 1e-9);
  EXPECT_NEAR(m.time_error_true.all.max, 0.2, 1e-9);
}

TEST(Metrics, SignedStatsOfAnEmptySetAreNaN) {
  const SignedStats s = signedStats({});
  EXPECT_EQ(s.count, 0);
  EXPECT_TRUE(std::isnan(s.mean));
  EXPECT_TRUE(std::isnan(s.sd));
}

}  // namespace
}  // namespace ft
