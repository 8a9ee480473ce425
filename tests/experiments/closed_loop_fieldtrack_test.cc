// Closed-loop accuracy statements on the physical tractor for stack=fieldtrack, each one a
// measurement of docs/results.md ("stack=fieldtrack") asserted with a margin: terrain
// compensation on the cross slope, and the stack against the paper's on the paper field.
// Statements over seeds or over every strip of a run, never one number of one run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "experiments/run.h"

namespace ft {
namespace {

Scenario scenario(const std::string& stack, long long seed,
                  const std::vector<std::pair<std::string, std::string>>& set = {}) {
  Scenario sc = Scenario::defaults();
  sc.set("plant", "bullet", "test");
  sc.set("seed", std::to_string(seed), "test");
  sc.set("stack", stack, "test");
  for (const auto& [key, value] : set) sc.set(key, value, "test");
  return sc;
}

/// The [begin, end) sample ranges of each stretch of consecutive samples in `segment`.
std::vector<std::pair<std::size_t, std::size_t>> segmentRuns(const RunMetrics& m, Segment segment) {
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t k = 0; k < m.derived.size(); ++k) {
    if (m.derived[k].segment != segment) continue;
    if (runs.empty() || runs.back().second != k) runs.emplace_back(k, k);
    runs.back().second = k + 1;
  }
  return runs;
}

/// The signed lateral offset (+ left) of the true rear axle, averaged over each strip.
std::vector<double> stripOffsets(const RunMetrics& m) {
  std::vector<double> means;
  for (const auto& [begin, end] : segmentRuns(m, Segment::kStrip)) {
    double sum = 0.0;
    for (std::size_t k = begin; k < end; ++k) sum += m.derived[k].lateral_true_m;
    means.push_back(sum / static_cast<double>(end - begin));
  }
  return means;
}

double worstAbs(const std::vector<double>& v) {
  double w = 0.0;
  for (double x : v) w = std::max(w, std::abs(x));
  return w;
}

std::string list(const std::vector<double>& v) {
  std::string s;
  char buf[32];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, " %+.3f", x);
    s += buf;
  }
  return s;
}

constexpr int kSeeds = 8;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Per strip, the mean of an estimate's east error (est_x - true_x): on the paper pattern's
/// north-south strips, its lateral error.
std::vector<double> stripEstimateErrors(const RunResult& r) {
  std::vector<double> means;
  const auto& samples = r.recorder.samples();
  for (const auto& [begin, end] : segmentRuns(r.metrics, Segment::kStrip)) {
    double sum = 0.0;
    for (std::size_t k = begin; k < end; ++k) {
      sum += samples[k].estimate.x(Ix::x) - samples[k].truth.x(Ix::x);
    }
    means.push_back(sum / static_cast<double>(end - begin));
  }
  return means;
}

// The error budget's floor on stack=fieldtrack: every error source removed, the wheel-speed
// loop ideal (and so not compensated) and the sensors without noise. The wheel speed then sits
// exactly at its 2 m/s bound while the tractor catches up with the reference in the first seconds;
// a noise-free sensor holding one value is not a frozen one, so the run goes on to its end (a
// supervisor that watches the wheel-speed sensor although `sensors.wheel_speed.noise=false` turns
// its noise off safe-stops the run at 3.6 s).
TEST(ClosedLoopFieldtrackTest, ASensorWithItsOwnNoiseOffIsNotTakenForFrozen) {
  const Scenario sc = scenario("fieldtrack", 1,
                               {{"duration_s", "20"},
                                {"terrain.bump_rms_m", "0"},
                                {"sensors.gps.noise", "false"},
                                {"sensors.steer_angle.noise", "false"},
                                {"sensors.wheel_speed.noise", "false"},
                                {"sensors.steer_rate.noise", "false"},
                                {"vehicle.ideal_speed_loop", "true"},
                                {"speed_loop.gain", "0"},
                                {"estimator", "truth"}});
  const LoopSupervisorOptions o = supervisorOptionsFrom(sc);
  EXPECT_FALSE(o.gps_noisy);
  EXPECT_FALSE(o.delta_noisy);
  EXPECT_FALSE(o.u1_noisy);
  EXPECT_FALSE(o.u2_noisy);
  const RunResult r = runScenario(sc);
  EXPECT_TRUE(r.health.safe_stops.empty()) << r.health.verdict;
  // With the defaults every sensor is noisy and watched.
  const LoopSupervisorOptions d = supervisorOptionsFrom(scenario("fieldtrack", 1));
  EXPECT_TRUE(d.gps_noisy && d.delta_noisy && d.u1_noisy && d.u2_noisy);
}

// The paper field: the fieldtrack stack (terrain compensation, the gyro's heading, the
// wheel-speed loop compensation, its tuned NMPC weights, the implement lifted in the turns) is
// better on the strips than the paper's on at least 7 of 8 seeds (8 of 8 measured), and its median
// strip mean over seeds 1-8 is at most 0.115 m (measured 0.100 m; 0.089 m over the 20 seeds of a
// batch in docs/results.md, against 0.169 m for the paper's stack).
TEST(ClosedLoopFieldtrackTest, FieldtrackStackBeatsThePaperStackOnTheStrips) {
  std::vector<double> paper, fieldtrack;
  int better = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    paper.push_back(runScenario(scenario("paper", seed)).metrics.time_error_true.strips.mean);
    fieldtrack.push_back(
        runScenario(scenario("fieldtrack", seed)).metrics.time_error_true.strips.mean);
    if (fieldtrack.back() < paper.back()) ++better;
  }
  std::printf("strips paper:%s\nstrips fieldtrack:%s\nmedians %.3f / %.3f m, better on %d\n",
              list(paper).c_str(), list(fieldtrack).c_str(), median(paper), median(fieldtrack),
              better);
  EXPECT_GE(better, 7);
  EXPECT_LE(median(fieldtrack), 0.115);
}

// The weights in the path frame: the stack's lateral factor of 2 (from `fieldtrack tune` with the
// baselines' budget) against the paper's isotropic weights, all else the stack's. Better on at
// least 6 of 8 seeds on the strips and on the turns (measured 7 and 7; over 60 seeds of a batch:
// 57 and 54).
TEST(ClosedLoopFieldtrackTest, TheLateralWeightFactorLowersTheErrorOnStripsAndTurns) {
  std::vector<double> strips_f, strips_1, turns_f, turns_1;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunMetrics f = runScenario(scenario("fieldtrack", seed)).metrics;
    const RunMetrics one =
        runScenario(scenario("fieldtrack", seed, {{"nmpc.lateral_weight_factor", "1"}})).metrics;
    strips_f.push_back(f.time_error_true.strips.mean);
    strips_1.push_back(one.time_error_true.strips.mean);
    turns_f.push_back(f.time_error_true.headlands.mean);
    turns_1.push_back(one.time_error_true.headlands.mean);
  }
  int strips_better = 0, turns_better = 0;
  for (int k = 0; k < kSeeds; ++k) {
    strips_better += strips_f[k] < strips_1[k] ? 1 : 0;
    turns_better += turns_f[k] < turns_1[k] ? 1 : 0;
  }
  std::printf("strips f=2:%s\nstrips f=1:%s\nturns f=2:%s\nturns f=1:%s\n", list(strips_f).c_str(),
              list(strips_1).c_str(), list(turns_f).c_str(), list(turns_1).c_str());
  EXPECT_GE(strips_better, 6);
  EXPECT_GE(turns_better, 6);
}

// The wheel-speed loop in the NMPC's model (nmpc.wheel_lag_s = 0.6 s, the observer's gain 0.3),
// with the weights `fieldtrack tune` gives it from the stack's with the baselines' budget, against
// the stack's NMPC on Eq. 1 with the weights the same procedure gave that model: better on the
// strips and on the turns on at least 6 of 8 seeds each (over 60 seeds of a batch, docs/results.md:
// 57 and 57).
TEST(ClosedLoopFieldtrackTest, TheWheelSpeedLoopInTheModelLowersTheErrorOnStripsAndTurns) {
  const std::vector<std::pair<std::string, std::string>> lag = {
      {"nmpc.wheel_lag_s", "0.6"},        {"nmpc.wheel_observer_gain", "0.3"},
      {"nmpc.weight_u1", "0.883883"},     {"nmpc.weight_u2", "0.3125"},
      {"nmpc.lateral_weight_factor", "5.65685"}};
  std::vector<double> strips_eq1, strips_lag, turns_eq1, turns_lag;
  int strips_better = 0, turns_better = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunMetrics eq1 = runScenario(scenario("fieldtrack", seed)).metrics;
    const RunMetrics with_lag = runScenario(scenario("fieldtrack", seed, lag)).metrics;
    strips_eq1.push_back(eq1.time_error_true.strips.mean);
    strips_lag.push_back(with_lag.time_error_true.strips.mean);
    turns_eq1.push_back(eq1.time_error_true.headlands.mean);
    turns_lag.push_back(with_lag.time_error_true.headlands.mean);
    strips_better += strips_lag.back() < strips_eq1.back() ? 1 : 0;
    turns_better += turns_lag.back() < turns_eq1.back() ? 1 : 0;
  }
  std::printf("strips Eq. 1:%s\nstrips lag:%s\nturns Eq. 1:%s\nturns lag:%s\n",
              list(strips_eq1).c_str(), list(strips_lag).c_str(), list(turns_eq1).c_str(),
              list(turns_lag).c_str());
  EXPECT_GE(strips_better, 6);
  EXPECT_GE(turns_better, 6);
}

// Mud (four-wheel drive), every controller on the fieldtrack stack: the MHE-NMPC, tuned on the
// paper field, against pure pursuit tuned on mud by `fieldtrack tune` with the same budget (the
// gains docs/results.md gives). The NMPC is better on the strips on at least 6 of 8 seeds and its
// median strip mean at least 20 % below pure pursuit's (measured: better on 7, 0.248 m against
// 0.319 m; over the 20 seeds of a batch: better on 19, 0.217 m against 0.339 m).
TEST(ClosedLoopFieldtrackTest, OnMudTheNmpcBeatsTunedPurePursuitOnTheStrips) {
  const std::vector<std::pair<std::string, std::string>> mud = {
      {"soil", "mud"}, {"vehicle.four_wheel_drive", "true"}};
  std::vector<std::pair<std::string, std::string>> pp = mud;
  pp.insert(pp.end(), {{"controller", "pure_pursuit"},
                       {"tracker.steer_gain_1ps", "3.53553"},
                       {"tracker.progress_gain_1ps", "0.707107"},
                       {"tracker.lookahead_m", "3"},
                       {"tracker.lookahead_gain_s", "0.707107"}});
  std::vector<double> nmpc, pursuit;
  int better = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    nmpc.push_back(
        runScenario(scenario("fieldtrack", seed, mud)).metrics.time_error_true.strips.mean);
    pursuit.push_back(
        runScenario(scenario("fieldtrack", seed, pp)).metrics.time_error_true.strips.mean);
    if (nmpc.back() < pursuit.back()) ++better;
  }
  std::printf(
      "mud strips nmpc:%s\nmud strips pure pursuit:%s\nmedians %.3f / %.3f m, better on %d\n",
      list(nmpc).c_str(), list(pursuit).c_str(), median(nmpc), median(pursuit), better);
  EXPECT_GE(better, 6);
  EXPECT_LE(median(nmpc), 0.8 * median(pursuit));
}

// The mean over a run's headland turns of |the turn's mean estimated mu - its mean true mu|, over
// the samples that steer more than 0.2 rad (where the plant's mu is defined and observable).
double turnMuError(const RunResult& r) {
  const auto& samples = r.recorder.samples();
  double total = 0.0;
  int turns = 0;
  for (const auto& [begin, end] : segmentRuns(r.metrics, Segment::kHeadland)) {
    double est = 0.0, truth = 0.0;
    int n = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const SampleRecord& s = samples[k];
      if (std::isfinite(s.truth.mu) && std::abs(s.truth.x(Ix::delta)) > 0.2) {
        est += s.estimate.p(Ix::p_mu);
        truth += s.truth.mu;
        ++n;
      }
    }
    if (n == 0) continue;
    total += std::abs(est - truth) / n;
    ++turns;
  }
  return turns > 0 ? total / turns : NAN;
}

// The gyro's steering slip (gyro_steering.tau_s) brings the estimate's mu in mud's turns to the
// plant's: over four seeds the turns' mean error at most 0.6 of the MHE's own (measured over 20
// seeds of a batch: 0.029 against 0.063).
TEST(ClosedLoopFieldtrackTest, TheGyrosSteeringSlipBringsMuToThePlantsInMudsTurns) {
  const std::vector<std::pair<std::string, std::string>> mud = {
      {"soil", "mud"}, {"vehicle.four_wheel_drive", "true"}};
  double off = 0.0, on = 0.0;
  for (int seed = 1; seed <= 4; ++seed) {
    off += turnMuError(runScenario(scenario("fieldtrack", seed, mud)));
    std::vector<std::pair<std::string, std::string>> fused = mud;
    fused.emplace_back("gyro_steering.tau_s", "1");
    on += turnMuError(runScenario(scenario("fieldtrack", seed, fused)));
  }
  std::printf("mean turn mu error: MHE %.3f, with the gyro's fit %.3f\n", off / 4, on / 4);
  ASSERT_TRUE(std::isfinite(off) && std::isfinite(on));
  EXPECT_LE(on, 0.6 * off);
}

// At Ts 0.1 s with N = 30 the NMPC's QP at the start of a run, while the tractor catches up with
// the reference against its bounds, takes more iterations than a limit of 100 allows (this mud
// run: 4 failed QPs at 100, up to 121 iterations without a limit); the default limit holds it.
TEST(ClosedLoopFieldtrackTest, AtTheFasterRateTheDefaultQpLimitHoldsTheCatchUpAtTheStart) {
  const RunResult r = runScenario(scenario("fieldtrack", 3665167895775976LL,
                                           {{"soil", "mud"},
                                            {"vehicle.four_wheel_drive", "true"},
                                            {"sample.period_s", "0.1"},
                                            {"nmpc.horizon", "30"}}));
  int most = 0;
  for (const SampleRecord& s : r.recorder.samples())
    most = std::max(most, s.controller.qp_iterations);
  std::printf("largest QP iterations %d, QP failures %d\n", most, r.health.qp_failures);
  EXPECT_GT(most, 100);
  EXPECT_EQ(r.health.qp_failures, 0) << r.health.verdict;
}

// The cross slope (terrain.slope = 0.10, strips on the contour, seed 3): the paper's estimate
// sits h sin(phi) = 0.16 m downhill on every strip, the compensated one within 0.03 m (measured
// 0.010 m); and with the lateral integral (0.3 /s; the stack lifts the implement in the turns),
// every strip's mean lateral offset is within the target's +-0.03 m (measured 0.013 m at worst)
// and the all-segment mean is at most the target's 0.30 m (measured 0.224 m).
TEST(ClosedLoopFieldtrackTest, CrossSlopeEstimateAndStripsHoldTheContour) {
  const std::vector<std::pair<std::string, std::string>> slope = {{"terrain.slope", "0.10"}};
  const std::vector<double> paper = stripEstimateErrors(runScenario(scenario("paper", 3, slope)));
  const std::vector<double> comp =
      stripEstimateErrors(runScenario(scenario("fieldtrack", 3, slope)));
  std::printf("est - true per strip, paper:%s\nfieldtrack:%s\n", list(paper).c_str(),
              list(comp).c_str());
  ASSERT_EQ(paper.size(), 4u);
  ASSERT_EQ(comp.size(), 4u);
  for (double e : paper) EXPECT_GT(std::abs(e), 0.12);
  EXPECT_LT(worstAbs(comp), 0.03);

  const RunResult held = runScenario(scenario(
      "fieldtrack", 3, {{"terrain.slope", "0.10"}, {"nmpc.lateral_integral_gain_1ps", "0.3"}}));
  const std::vector<double> offsets = stripOffsets(held.metrics);
  std::printf("lateral offset per strip:%s\nall-segment mean %.3f m\n", list(offsets).c_str(),
              held.metrics.time_error_true.all.mean);
  ASSERT_EQ(offsets.size(), 4u);
  EXPECT_LE(worstAbs(offsets), 0.03);
  EXPECT_LE(held.metrics.time_error_true.all.mean, 0.30);
}

}  // namespace
}  // namespace ft
