// Tests of controller/reference: CSV references (analytic straight lines and circles first), the
// paper pattern's geometry, timing and labels, and the windowed nearest-point search.

#include "controller/reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "engine/angles.h"

// Counts every allocation of this test binary, so that a test can assert that a call allocates
// nothing. The replacements are kept out of line: inlined, GCC pairs the standard operator new it
// assumes with the free() inside and reports a mismatch (-Wmismatched-new-delete).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

[[gnu::noinline]] void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace ft {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Named tolerances.
constexpr double kExact = 1e-9;              // analytic cases, rounding only [m, rad, s]
constexpr double kCurvatureRelTol = 0.01;    // CSV curvature fit on a sampled circle [-]
constexpr double kHeadingSlopeTol = 1e-6;    // curvature vs d(heading)/ds on the pattern [1/m]
constexpr double kChordDirectionTol = 3e-5;  // (dx, dy)/ds vs (cos, sin) mean heading: on a
                                             // clothoid kappa' ds^2 / 12 = 1.4e-5 here [-]
constexpr double kMaxCurvatureJump = 0.005;  // between adjacent pattern points [1/m]
constexpr double kStripLengthTol = 1e-3;     // strip arc length vs its series value [m]
constexpr double kRadiusSeriesTol = 5e-3;    // turn radius vs its series approximation [m]

// The tractor (docs/design.md, sections 3 and 5).
constexpr double kWheelbase_m = 1.4;
constexpr double kSteeringRateLimit_radps = 35.0 * kDeg;
constexpr double kSteeringAngleLimit_rad = 35.0 * kDeg;

/// Writes a file into the test's temporary directory and returns its path.
/// Writes text to a file named after the running test and `name`: ctest runs every test (and
/// every instance of a parameterized one) in its own process, in parallel, so two tests must never
/// share a path.
std::string writeFile(const std::string& name, const std::string& text) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string tag = std::string(test->test_suite_name()) + "." + test->name();
  std::replace(tag.begin(), tag.end(), '/', '_');
  const std::string path = ::testing::TempDir() + "reference_test_" + tag + "_" + name;
  std::ofstream(path) << text;
  return path;
}

/// CSV text of points (x, y), header "x,y".
std::string csvOf(const std::vector<Eigen::Vector2d>& pts) {
  std::ostringstream text;
  text.precision(17);
  text << "x,y\n";
  for (const auto& p : pts) text << p.x() << "," << p.y() << "\n";
  return text.str();
}

/// Expects fn to throw a ReferenceError whose message contains `expected`.
void expectReferenceError(const std::function<void()>& fn, const std::string& expected) {
  try {
    fn();
    ADD_FAILURE() << "no ReferenceError; expected one containing '" << expected << "'";
  } catch (const ReferenceError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << "message: '" << e.what() << "'\nexpected to contain: '" << expected << "'";
  }
}

/// Maximal runs of equal labels: (label, first index, last index).
struct LabelRun {
  Segment segment;
  std::size_t first;
  std::size_t last;
};
std::vector<LabelRun> runsOf(const std::vector<ReferencePoint>& pts) {
  std::vector<LabelRun> runs;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (runs.empty() || runs.back().segment != pts[i].segment) {
      runs.push_back({pts[i].segment, i, i});
    } else {
      runs.back().last = i;
    }
  }
  return runs;
}

/// Largest |curvature - d(heading)/ds| over adjacent points (trapezoid on the curvature).
double maxHeadingSlopeError(const std::vector<ReferencePoint>& pts) {
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double ds = pts[i + 1].s_m - pts[i].s_m;
    const double slope = (pts[i + 1].heading_rad - pts[i].heading_rad) / ds;
    const double mean = 0.5 * (pts[i].curvature_1pm + pts[i + 1].curvature_1pm);
    worst = std::max(worst, std::abs(slope - mean));
  }
  return worst;
}

/// Largest |(dx, dy)/ds - (cos, sin)(mean heading)| over adjacent points.
double maxChordDirectionError(const std::vector<ReferencePoint>& pts) {
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double ds = pts[i + 1].s_m - pts[i].s_m;
    const double h = 0.5 * (pts[i].heading_rad + pts[i + 1].heading_rad);
    worst = std::max(worst, std::abs((pts[i + 1].x_m - pts[i].x_m) / ds - std::cos(h)));
    worst = std::max(worst, std::abs((pts[i + 1].y_m - pts[i].y_m) / ds - std::sin(h)));
  }
  return worst;
}

TEST(Reference, ARestartedReferenceJumpsBackToItsStartAndRunsThePathAgain) {
  const Reference plain = Reference::paperPattern();
  const Reference r = plain.restartedAt(30.0);
  EXPECT_TRUE(std::isnan(plain.restart_s()));
  EXPECT_EQ(r.restart_s(), 30.0);
  for (const double t : {0.0, 10.0, 29.9}) {
    EXPECT_EQ(r.at(t).x_m, plain.at(t).x_m) << t;
    EXPECT_EQ(r.at(t).y_m, plain.at(t).y_m) << t;
  }
  for (const double t : {30.0, 45.0, 100.0, 1000.0}) {
    EXPECT_EQ(r.at(t).x_m, plain.at(t - 30.0).x_m) << t;
    EXPECT_EQ(r.at(t).y_m, plain.at(t - 30.0).y_m) << t;
    EXPECT_EQ(r.at(t).t_s, plain.at(t - 30.0).t_s) << t;
  }
  EXPECT_EQ(r.at(30.0).x_m, plain.points().front().x_m);
  EXPECT_EQ(r.atS(50.0).x_m, plain.atS(50.0).x_m) << "the path is unchanged";
  EXPECT_THROW(plain.restartedAt(-1.0), ReferenceError);
  EXPECT_THROW(plain.restartedAt(std::nan("")), ReferenceError);
}

// ----------------------------------------------------------------------------------------------
// CSV references.

TEST(ReferenceCsv, StraightLineHasConstantHeadingZeroCurvatureAllStripAndLengthOverSpeed) {
  const double heading = 30.0 * kDeg;
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back(Eigen::Vector2d(2.0, -1.0) + 0.5 * i * dir);
  const double speed = 1.25;
  const Reference ref = Reference::fromCsv(writeFile("line.csv", csvOf(pts)), speed);

  ASSERT_EQ(ref.points().size(), pts.size());
  EXPECT_NEAR(ref.length_m(), 10.0, kExact);
  EXPECT_DOUBLE_EQ(ref.duration_s(), ref.length_m() / speed);
  for (const ReferencePoint& p : ref.points()) {
    EXPECT_NEAR(p.heading_rad, heading, kExact);
    EXPECT_NEAR(p.curvature_1pm, 0.0, kExact);
    EXPECT_EQ(p.segment, Segment::kStrip);
    EXPECT_DOUBLE_EQ(p.speed_mps, speed);
    EXPECT_DOUBLE_EQ(p.t_s, p.s_m / speed);
  }
}

struct CircleCase {
  double radius_m;
  double direction;  // +1 counter-clockwise (left turn), -1 clockwise
  Segment expected;
};

class ReferenceCsvCircle : public ::testing::TestWithParam<CircleCase> {};

TEST_P(ReferenceCsvCircle, CurvatureIsSignedInverseRadiusAndLabelFollowsTheStripRadius) {
  const CircleCase c = GetParam();
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k <= 150; ++k) {  // 300 deg in steps of 2 deg
    const double a = c.direction * 2.0 * k * kDeg;
    pts.emplace_back(c.radius_m * std::cos(a), c.radius_m * std::sin(a));
  }
  const Reference ref = Reference::fromCsv(writeFile("circle.csv", csvOf(pts)), 1.5, 15.0);
  for (const ReferencePoint& p : ref.points()) {
    EXPECT_NEAR(p.curvature_1pm, c.direction / c.radius_m, kCurvatureRelTol / c.radius_m)
        << "at s = " << p.s_m;
    EXPECT_EQ(p.segment, c.expected) << "at s = " << p.s_m;
  }
  // Heading is the tangent: 90 deg ahead of the radius, in the direction of travel.
  const ReferencePoint& p = ref.points()[30];
  EXPECT_NEAR(p.heading_rad, c.direction * (60.0 + 90.0) * kDeg, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Radii, ReferenceCsvCircle,
                         ::testing::Values(CircleCase{8.0, 1.0, Segment::kHeadland},
                                           CircleCase{8.0, -1.0, Segment::kHeadland},
                                           CircleCase{30.0, 1.0, Segment::kStrip}));

TEST(ReferenceCsv, TimeColumnSetsTimingRelativeToTheFirstRow) {
  // Intervals at 1, 2 and 3 m/s; the file's clock starts at 2 s.
  const Reference ref =
      Reference::fromCsv(writeFile("timed.csv", "x,y,t\n0,0,2\n1,0,3\n3,0,4\n6,0,5\n"), 99.0);
  const auto& pts = ref.points();
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_NEAR(ref.duration_s(), 3.0, kExact);
  EXPECT_NEAR(ref.length_m(), 6.0, kExact);
  const double t[] = {0.0, 1.0, 2.0, 3.0};
  const double speed[] = {1.0, 1.5, 2.5, 3.0};  // mean ds/dt of the neighbouring intervals
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(pts[i].t_s, t[i], kExact);
    EXPECT_NEAR(pts[i].speed_mps, speed[i], kExact);
  }
  EXPECT_NEAR(ref.at(0.5).x_m, 0.5, kExact);
  EXPECT_NEAR(ref.at(1.5).x_m, 2.0, kExact);
  EXPECT_NEAR(ref.at(2.25).x_m, 3.75, kExact);
  EXPECT_NEAR(ref.at(-1.0).x_m, 0.0, kExact);
  EXPECT_NEAR(ref.at(10.0).x_m, 6.0, kExact);
  EXPECT_EQ(ref.at(10.0).speed_mps, 0.0);
}

TEST(ReferenceCsv, ErrorsNameTheFileAndLine) {
  const std::string missing = ::testing::TempDir() + "reference_test_no_such_file.csv";
  expectReferenceError([&] { Reference::fromCsv(missing, 1.5); }, missing + ": cannot open");

  const std::string bad = writeFile("bad.csv", "x,y\n0,0\n1,0\n\n2,abc\n");
  expectReferenceError([&] { Reference::fromCsv(bad, 1.5); }, bad + ":5: expected 2 numbers");
  expectReferenceError([&] { Reference::fromCsv(bad, 1.5); }, "found 'abc'");

  const std::string one = writeFile("one.csv", "x,y\n0,0\n");
  expectReferenceError([&] { Reference::fromCsv(one, 1.5); },
                       one + ":2: expected at least 2 points, found 1");

  const std::string back = writeFile("back.csv", "x,y,t\n0,0,0\n1,0,1\n2,0,1\n");
  expectReferenceError([&] { Reference::fromCsv(back, 1.5); },
                       back + ":4: expected t to increase strictly");

  const std::string dup = writeFile("dup.csv", "x,y\n0,0\n1,0\n1,0\n");
  expectReferenceError([&] { Reference::fromCsv(dup, 1.5); }, dup + ":4: point (1, 0) repeats");

  const std::string headless = writeFile("headless.csv", "0,0\n1,0\n2,0\n");
  expectReferenceError([&] { Reference::fromCsv(headless, 1.5); },
                       headless + ":1: expected a header row");

  const std::string ragged = writeFile("ragged.csv", "x,y,t\n0,0,0\n1,0\n");
  expectReferenceError([&] { Reference::fromCsv(ragged, 1.5); },
                       ragged + ":3: expected 3 numbers (x,y,t, as in the header), found 2");

  const std::string ok = writeFile("ok.csv", "x,y\n0,0\n1,0\n");
  expectReferenceError([&] { Reference::fromCsv(ok, 0.0); }, ok + ": speed_mps must be positive");
}

// ----------------------------------------------------------------------------------------------
// The paper pattern with its pinned defaults.

// A point at 1e308 m once made the field infinite and the terrain index a NaN (SIGSEGV).
TEST(ReferenceCsv, AbsurdCoordinatesAreRejectedWithTheLine) {
  const std::string far = writeFile("far.csv", "x,y\n0,0\n1e308,0\n-1e308,0\n");
  expectReferenceError([&] { Reference::fromCsv(far, 1.5); },
                       far + ":3: expected x within +-100000 m of the field's origin");
  const std::string far_y = writeFile("far_y.csv", "x,y\n0,0\n1,200000\n");
  expectReferenceError([&] { Reference::fromCsv(far_y, 1.5); }, far_y + ":3: expected y within");
  const std::string edge = writeFile("edge.csv", "x,y\n0,0\n100000,0\n");
  EXPECT_EQ(Reference::fromCsv(edge, 1.5).length_m(), 1e5);
}

TEST(ReferenceCsv, ATimeColumnImplyingAnImpossibleSpeedIsRejectedWithTheLine) {
  // 1 km in 10 ms: 1e5 m/s.
  const std::string fast = writeFile("fast.csv", "x,y,t\n0,0,0\n1,0,1\n1001,0,1.01\n");
  expectReferenceError([&] { Reference::fromCsv(fast, 1.5); },
                       fast + ":4: the time column implies 1");
  expectReferenceError([&] { Reference::fromCsv(fast, 1.5); },
                       "m/s from line 3 to here, beyond the 10 m/s");
  const std::string ten = writeFile("ten.csv", "x,y,t\n0,0,0\n10,0,1\n");
  EXPECT_DOUBLE_EQ(Reference::fromCsv(ten, 1.5).points().back().speed_mps, 10.0);
}

TEST(ReferenceCsv, TheFirstStretchTighterThanARadiusIsFound) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 40; ++i) pts.emplace_back(0.25 * i, 0.0);  // 10 m straight
  for (int i = 1; i <= 60; ++i) {                                 // then a 2 m left U-turn
    const double a = -M_PI / 2 + M_PI * i / 60.0;
    pts.emplace_back(10.0 + 2.0 * std::cos(a), 2.0 + 2.0 * std::sin(a));
  }
  const Reference ref = Reference::fromCsv(writeFile("uturn.csv", csvOf(pts)), 1.5);
  EXPECT_FALSE(ref.firstStretchTighterThan(1.5).has_value());
  const auto t = ref.firstStretchTighterThan(3.0);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->radius_m, 2.0, 0.1);
  EXPECT_GT(t->s_begin_m, 9.0);
  EXPECT_LT(t->s_begin_m, 11.0);
  EXPECT_GT(t->s_end_m, 10.0 + M_PI * 2.0 - 1.5);
}

class PaperPattern : public ::testing::Test {
 protected:
  const PaperPatternOptions o{};
  const Reference ref = Reference::paperPattern(o);
};

TEST_F(PaperPattern, HasFourStripsAndThreeHeadlandsAlternating) {
  const std::vector<LabelRun> runs = runsOf(ref.points());
  ASSERT_EQ(runs.size(), 7u);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].segment, k % 2 == 0 ? Segment::kStrip : Segment::kHeadland) << "run " << k;
  }
}

TEST_F(PaperPattern, StripsAreSpacingApartAtTheirEndsAndAlternateNorthSouth) {
  const auto& pts = ref.points();
  const std::vector<LabelRun> runs = runsOf(pts);
  for (int i = 0; i < o.strips; ++i) {
    const LabelRun& r = runs[2 * i];
    const ReferencePoint& a = pts[r.first];
    const ReferencePoint& b = pts[r.last];
    const bool north = i % 2 == 0;
    EXPECT_NEAR(a.x_m, i * o.strip_spacing_m, kExact) << "strip " << i;
    EXPECT_NEAR(b.x_m, i * o.strip_spacing_m, kExact) << "strip " << i;
    EXPECT_NEAR(a.y_m, north ? 0.0 : o.strip_length_m, kExact) << "strip " << i;
    EXPECT_NEAR(b.y_m, north ? o.strip_length_m : 0.0, kExact) << "strip " << i;
    EXPECT_NEAR(a.heading_rad, north ? kPi / 2 : -kPi / 2, kExact) << "strip " << i;
    EXPECT_NEAR(b.heading_rad, north ? kPi / 2 : -kPi / 2, kExact) << "strip " << i;
  }
  EXPECT_NEAR(pts.front().x_m, 0.0, kExact);
  EXPECT_NEAR(pts.front().y_m, 0.0, kExact);
}

TEST_F(PaperPattern, StripLengthAndBulgeAreAsSpecified) {
  const auto& pts = ref.points();
  const std::vector<LabelRun> runs = runsOf(pts);
  // Arc length of x = A sin^4(pi y / L) over L: L + (1/2) int f'^2 dy + O(f'^4) = L + 5 pi^2 A^2
  // / (16 L).
  const double A = o.curve_amplitude_m;
  const double L = o.strip_length_m;
  const double expected = L + 5.0 * kPi * kPi * A * A / (16.0 * L);
  for (int i = 0; i < o.strips; ++i) {
    const LabelRun& r = runs[2 * i];
    EXPECT_NEAR(pts[r.last].s_m - pts[r.first].s_m, expected, kStripLengthTol) << "strip " << i;
    double bulge = 0.0;
    for (std::size_t k = r.first; k <= r.last; ++k) {
      bulge = std::max(bulge, pts[k].x_m - i * o.strip_spacing_m);
      EXPECT_GT(1.0 / std::max(std::abs(pts[k].curvature_1pm), 1e-12), 15.0) << "strip radius";
    }
    EXPECT_NEAR(bulge, A, 1e-6) << "strip " << i;
  }
}

TEST_F(PaperPattern, MinimumRadiusIsTheSolvedArcJustUnderFiveMetres) {
  const HeadlandTurn turn = Reference::paperTurn(o);
  double k_max = 0.0;
  for (const ReferencePoint& p : ref.points()) k_max = std::max(k_max, std::abs(p.curvature_1pm));
  const double r_min = 1.0 / k_max;
  EXPECT_NEAR(r_min, turn.arc_radius_m, kExact);
  // Width of a clothoid-arc-clothoid U-turn, W ~ 2R + T^2 / (12 R), solved for W = 10 m.
  const double W = o.strip_spacing_m;
  const double T = o.transition_length_m;
  const double series = (W + std::sqrt(W * W - 2.0 * T * T / 3.0)) / 4.0;
  EXPECT_NEAR(r_min, series, kRadiusSeriesTol);
  EXPECT_LT(r_min, o.turn_radius_m);
  EXPECT_GT(r_min, 4.9);
  EXPECT_EQ(turn.apex_straight_m, 0.0);
  EXPECT_NEAR(turn.length_m, kPi * turn.arc_radius_m + T, kExact);
}

TEST_F(PaperPattern, CurvatureIsContinuous) {
  const auto& pts = ref.points();
  double worst = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    worst = std::max(worst, std::abs(pts[i + 1].curvature_1pm - pts[i].curvature_1pm));
  }
  // A step of 1/R into a bare arc would be 0.2 1/m; the clothoid ramps it over 3 m.
  EXPECT_LT(worst, kMaxCurvatureJump);
  EXPECT_NEAR(pts.front().curvature_1pm, 0.0, kExact);
  EXPECT_NEAR(pts.back().curvature_1pm, 0.0, kExact);
}

TEST_F(PaperPattern, CurvatureEqualsHeadingDerivative) {
  EXPECT_LT(maxHeadingSlopeError(ref.points()), kHeadingSlopeTol);
}

TEST_F(PaperPattern, PositionsFollowHeadings) {
  EXPECT_LT(maxChordDirectionError(ref.points()), kChordDirectionTol);
  for (std::size_t i = 0; i + 1 < ref.points().size(); ++i) {
    const double ds = ref.points()[i + 1].s_m - ref.points()[i].s_m;
    ASSERT_GT(ds, 0.0);
    ASSERT_LE(ds, 1.01 * o.spacing_ds_m);
  }
}

TEST_F(PaperPattern, NeededSteeringRateIsUnderHalfTheLimit) {
  const auto& pts = ref.points();
  double rate_max = 0.0;
  double delta_max = 0.0;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double d0 = std::atan(kWheelbase_m * pts[i].curvature_1pm);
    const double d1 = std::atan(kWheelbase_m * pts[i + 1].curvature_1pm);
    rate_max = std::max(rate_max, std::abs(d1 - d0) / (pts[i + 1].t_s - pts[i].t_s));
    delta_max = std::max(delta_max, std::abs(d1));
  }
  EXPECT_LT(rate_max, 0.5 * kSteeringRateLimit_radps);
  EXPECT_NEAR(rate_max, 0.142, 0.002);  // l v / (R T), documented in reference.h
  EXPECT_LT(delta_max, kSteeringAngleLimit_rad);
}

TEST_F(PaperPattern, SpeedIsConstantAndTimeIsArcLengthOverSpeed) {
  for (const ReferencePoint& p : ref.points()) {
    EXPECT_DOUBLE_EQ(p.speed_mps, o.speed_mps);
    EXPECT_DOUBLE_EQ(p.t_s, p.s_m / o.speed_mps);
  }
  EXPECT_DOUBLE_EQ(ref.duration_s(), ref.length_m() / o.speed_mps);
  EXPECT_GT(ref.duration_s(), 140.0);
  EXPECT_LT(ref.duration_s(), 160.0);
}

TEST_F(PaperPattern, AtIsContinuousAndMonotoneInS) {
  const double dt = 0.01;
  ReferencePoint prev = ref.at(-1.0);
  EXPECT_EQ(prev.s_m, 0.0);
  EXPECT_EQ(prev.speed_mps, o.speed_mps);
  for (double t = -1.0 + dt; t < ref.duration_s() + 1.0; t += dt) {
    const ReferencePoint p = ref.at(t);
    ASSERT_GE(p.s_m, prev.s_m) << "t = " << t;
    const double step = std::hypot(p.x_m - prev.x_m, p.y_m - prev.y_m);
    ASSERT_LE(step, o.speed_mps * dt * (1.0 + 1e-6)) << "t = " << t;
    ASSERT_LE(std::abs(p.heading_rad - prev.heading_rad), 0.3 * o.speed_mps * dt) << "t = " << t;
    if (t > 0.0 && t < ref.duration_s()) {
      ASSERT_NEAR(p.t_s, t, kExact);
      ASSERT_NEAR(p.s_m, o.speed_mps * t, 1e-6);
    }
    prev = p;
  }
  const ReferencePoint end = ref.at(ref.duration_s() + 5.0);
  EXPECT_EQ(end.speed_mps, 0.0);
  EXPECT_EQ(end.s_m, ref.length_m());
  // Midway between two points: the mean of both.
  const auto& pts = ref.points();
  const ReferencePoint mid = ref.at(0.5 * (pts[100].t_s + pts[101].t_s));
  EXPECT_NEAR(mid.x_m, 0.5 * (pts[100].x_m + pts[101].x_m), kExact);
  EXPECT_NEAR(mid.y_m, 0.5 * (pts[100].y_m + pts[101].y_m), kExact);
}

TEST_F(PaperPattern, HeadlandLabelSpansFromStripEndToNextStripStart) {
  const auto& pts = ref.points();
  const std::vector<LabelRun> runs = runsOf(pts);
  const double t_end = pts[runs[0].last].t_s;
  const double t_next = pts[runs[2].first].t_s;
  EXPECT_EQ(ref.at(t_end).segment, Segment::kStrip);
  EXPECT_EQ(ref.at(t_end + 1e-6).segment, Segment::kHeadland);
  EXPECT_EQ(ref.at(0.5 * (t_end + t_next)).segment, Segment::kHeadland);
  EXPECT_EQ(ref.at(t_next - 1e-6).segment, Segment::kHeadland);
  EXPECT_EQ(ref.at(t_next).segment, Segment::kStrip);
}

TEST_F(PaperPattern, StartPoseIsShiftedLeftAndRotated) {
  const Eigen::Vector3d pose = ref.startPose(2.0, 20.0 * kDeg);
  EXPECT_NEAR(pose.x(), -2.0, kExact);  // heading north: left is west
  EXPECT_NEAR(pose.y(), 0.0, kExact);
  EXPECT_NEAR(pose.z(), kPi / 2 + 20.0 * kDeg, kExact);
}

TEST_F(PaperPattern, AtAndProjectDoNotAllocate) {
  double sink = 0.0;
  const long before = g_allocations.load();
  for (int k = 0; k < 1000; ++k) {
    const double t = 0.157 * k;
    sink += ref.at(t).x_m;
    sink += ref.atS(o.speed_mps * t).y_m;
    sink += ref.project(Eigen::Vector2d(1.0, 0.01 * k), 0.2 * k, 5.0).lateral_m;
  }
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_TRUE(std::isfinite(sink));
}

// ----------------------------------------------------------------------------------------------
// Other pattern options: each of the three ways of shaping the turn.

struct TurnCase {
  double spacing_m;
  int radius_vs_requested;  // -1 tightened, 0 exactly the requested radius, +1 widened
  bool apex_straight;
};

class PaperPatternSpacing : public ::testing::TestWithParam<TurnCase> {};

TEST_P(PaperPatternSpacing, TurnJoinsStripsExactlySpacingApartWithConsistentGeometry) {
  PaperPatternOptions o;
  o.strip_spacing_m = GetParam().spacing_m;
  const Reference ref = Reference::paperPattern(o);
  const HeadlandTurn turn = Reference::paperTurn(o);
  const auto& pts = ref.points();
  const std::vector<LabelRun> runs = runsOf(pts);
  ASSERT_EQ(runs.size(), 7u);
  for (int i = 0; i < o.strips; ++i) {
    EXPECT_NEAR(pts[runs[2 * i].first].x_m, i * o.strip_spacing_m, kExact);
    EXPECT_NEAR(pts[runs[2 * i].last].x_m, i * o.strip_spacing_m, kExact);
  }
  EXPECT_LT(maxHeadingSlopeError(pts), kHeadingSlopeTol);
  EXPECT_LT(maxChordDirectionError(pts), kChordDirectionTol);
  double k_max = 0.0;
  for (const ReferencePoint& p : pts) k_max = std::max(k_max, std::abs(p.curvature_1pm));
  EXPECT_NEAR(1.0 / k_max, turn.arc_radius_m, kExact);
  switch (GetParam().radius_vs_requested) {
    case -1:
      EXPECT_LT(turn.arc_radius_m, o.turn_radius_m);
      break;
    case 0:
      EXPECT_NEAR(turn.arc_radius_m, o.turn_radius_m, kExact);
      break;
    default:
      EXPECT_GT(turn.arc_radius_m, o.turn_radius_m);
  }
  EXPECT_EQ(turn.apex_straight_m > 0.0, GetParam().apex_straight);
  const double turn_length = pts[runs[2].first].s_m - pts[runs[0].last].s_m;
  EXPECT_NEAR(turn_length, turn.length_m, kExact);
}

INSTANTIATE_TEST_SUITE_P(Spacings, PaperPatternSpacing,
                         ::testing::Values(TurnCase{10.0, -1, false}, TurnCase{11.0, 1, false},
                                           TurnCase{16.0, 0, true}));

TEST(PaperPatternOptionsCheck, InvalidOptionsNameTheOption) {
  PaperPatternOptions o;
  o.strips = 0;
  expectReferenceError([&] { Reference::paperPattern(o); }, "PaperPatternOptions.strips");
  o = PaperPatternOptions{};
  o.strip_spacing_m = -1.0;
  expectReferenceError([&] { Reference::paperPattern(o); },
                       "PaperPatternOptions.strip_spacing_m must be positive, found -1");
  o = PaperPatternOptions{};
  o.strip_spacing_m = 1.0;
  expectReferenceError([&] { Reference::paperPattern(o); }, "is narrower than a U-turn");
  o = PaperPatternOptions{};
  o.speed_mps = std::numeric_limits<double>::quiet_NaN();
  expectReferenceError([&] { Reference::paperPattern(o); }, "PaperPatternOptions.speed_mps");
}

// ----------------------------------------------------------------------------------------------
// Nearest-point search.

TEST(ReferenceProject, StraightLineGivesPerpendicularDistanceSignedLeft) {
  const double heading = 30.0 * kDeg;
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d left(-dir.y(), dir.x());
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 20; ++i) pts.push_back(0.5 * i * dir);
  const Reference ref = Reference::fromCsv(writeFile("pline.csv", csvOf(pts)), 1.5);

  Projection p = ref.project(4.2 * dir + 3.0 * left, 4.0, 2.0);
  EXPECT_NEAR(p.s_m, 4.2, 1e-5);
  EXPECT_NEAR(p.lateral_m, 3.0, 1e-5);
  EXPECT_NEAR(p.distance_m, 3.0, 1e-5);
  EXPECT_NEAR(p.point.x_m, 4.2 * dir.x(), 1e-5);

  p = ref.project(7.7 * dir - 2.0 * left, 8.0, 2.0);
  EXPECT_NEAR(p.s_m, 7.7, 1e-5);
  EXPECT_NEAR(p.lateral_m, -2.0, 1e-5);
  EXPECT_NEAR(p.distance_m, 2.0, 1e-5);

  // The window clips the search: the nearest point within [1, 3] is s = 3.
  p = ref.project(6.0 * dir, 2.0, 1.0);
  EXPECT_NEAR(p.s_m, 3.0, 1e-5);
  EXPECT_NEAR(p.distance_m, 3.0, 1e-5);

  // Beyond the end: the end point.
  p = ref.project(12.0 * dir + 1.0 * left, 9.0, 5.0);
  EXPECT_NEAR(p.s_m, ref.length_m(), kExact);
  EXPECT_NEAR(p.distance_m, std::hypot(2.0, 1.0), 1e-5);
}

TEST(ReferenceProject, CircleGivesRadialDistance) {
  const double R = 8.0;
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k <= 150; ++k)
    pts.emplace_back(R * std::cos(2.0 * k * kDeg), R * std::sin(2.0 * k * kDeg));
  const Reference ref = Reference::fromCsv(writeFile("pcircle.csv", csvOf(pts)), 1.5);
  // Chords of 2 deg lie inside the circle by at most the sagitta.
  const double sagitta = R * (1.0 - std::cos(1.0 * kDeg));
  const double a = 41.0 * kDeg;  // midway between two points: the worst case
  const Eigen::Vector2d radial(std::cos(a), std::sin(a));

  Projection p = ref.project((R + 0.5) * radial, R * a, 3.0);
  EXPECT_NEAR(p.distance_m, 0.5, sagitta + 1e-5);
  EXPECT_NEAR(p.lateral_m, -p.distance_m, kExact);  // outside a left turn is right
  EXPECT_NEAR(p.s_m, R * a, 1e-3);

  p = ref.project((R - 0.5) * radial, R * a, 3.0);
  EXPECT_NEAR(p.distance_m, 0.5, sagitta + 1e-5);
  EXPECT_NEAR(p.lateral_m, p.distance_m, kExact);
}

TEST(ReferenceProject, FigureEightWindowPicksTheBranchNearTheHint) {
  // Lemniscate of Gerono, x = 10 sin(phi), y = 5 sin(2 phi): it crosses itself at the origin, at
  // phi = pi (heading 135 deg) and phi = 2 pi (heading 45 deg), half the curve apart.
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < 720; ++k) {
    const double phi = kPi / 2 + 0.5 * k * kDeg;
    pts.emplace_back(10.0 * std::sin(phi), 5.0 * std::sin(2.0 * phi));
  }
  const Reference ref = Reference::fromCsv(writeFile("eight.csv", csvOf(pts)), 1.5);
  const double s_first = ref.points()[180].s_m;   // phi = pi
  const double s_second = ref.points()[540].s_m;  // phi = 2 pi
  ASSERT_GT(s_second - s_first, 20.0);

  // (0.3, 0.1) is 0.2 / sqrt(2) from the 45 deg branch and 0.4 / sqrt(2) from the 135 deg one.
  const Eigen::Vector2d q(0.3, 0.1);
  const double near_branch = 0.2 / std::sqrt(2.0);
  const double far_branch = 0.4 / std::sqrt(2.0);
  const double tol = 1e-3;

  const Projection global = ref.project(q, std::numeric_limits<double>::quiet_NaN(), 0.0);
  EXPECT_NEAR(global.distance_m, near_branch, tol);
  EXPECT_NEAR(global.s_m, s_second, 0.5);

  const Projection first = ref.project(q, s_first + 1.0, 3.0);
  EXPECT_NEAR(first.s_m, s_first, 0.5);
  EXPECT_NEAR(first.distance_m, far_branch, tol);
  EXPECT_NEAR(wrapPi(first.point.heading_rad - 135.0 * kDeg), 0.0, 0.05);

  const Projection second = ref.project(q, s_second - 1.0, 3.0);
  EXPECT_NEAR(second.s_m, s_second, 0.5);
  EXPECT_NEAR(second.distance_m, near_branch, tol);
  EXPECT_NEAR(wrapPi(second.point.heading_rad - 45.0 * kDeg), 0.0, 0.05);
}

}  // namespace
}  // namespace ft
