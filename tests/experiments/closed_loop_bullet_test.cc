// Closed-loop accuracy statements on the physical tractor: the paper scenario with the
// MHE-NMPC on the Bullet tractor (wet, bumpy grass, the implement's draft, the GPS on the roll
// bar), and the paired comparisons on `mud`. Statements over seeds, never one run: medians, 95th
// percentiles and the sign of paired differences on most seeds. The true time-based error over
// the scoring window is scored (the paper's figure used the estimated position).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "experiments/run.h"

namespace ft {
namespace {

constexpr int kSeeds = 8;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Scenario scenario(const std::string& preset, int seed,
                  const std::vector<std::pair<std::string, std::string>>& set = {}) {
  Scenario sc = Scenario::defaults();
  sc.applyPreset(preset);
  sc.set("plant", "bullet", "test");
  sc.set("seed", std::to_string(seed), "test");
  for (const auto& [key, value] : set) sc.set(key, value, "test");
  return sc;
}

/// The metric `of` over kSeeds seeds of one configuration.
std::vector<double> overSeeds(const std::string& preset,
                              const std::vector<std::pair<std::string, std::string>>& set,
                              const std::function<double(const RunMetrics&)>& of) {
  std::vector<double> v;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    v.push_back(of(runScenario(scenario(preset, seed, set)).metrics));
  }
  return v;
}

std::string list(const std::vector<double>& v) {
  std::string s;
  char buf[32];
  for (double x : v) {
    std::snprintf(buf, sizeof buf, " %.3f", x);
    s += buf;
  }
  return s;
}

// The paper's real tractor: 0.26 m (strips) and 0.60 m (headland turns) mean, 0.68 / 1.54 m max.
// Targets: medians of at most 0.20 / 0.45 m (mean) and 0.50 / 1.15 m (p95), about a quarter
// better than those (0.195 m would be exactly a quarter on the strips).
TEST(ClosedLoopBullet, PaperScenarioTracksAQuarterBetterThanThePapersTractor) {
  std::vector<double> strip_mean, head_mean, strip_p95, head_p95, kappa_mae, kappa_mae_window;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const RunResult r = runScenario(scenario("paper", seed));
    const RunMetrics& m = r.metrics;
    strip_mean.push_back(m.time_error_true.strips.mean);
    head_mean.push_back(m.time_error_true.headlands.mean);
    strip_p95.push_back(m.time_error_true.strips.p95);
    head_p95.push_back(m.time_error_true.headlands.p95);
    kappa_mae.push_back(m.kappa_mae_strips);
    kappa_mae_window.push_back(m.kappa_mae_strips_window);
    // The bounds hold by construction; the record says so for every sample.
    EXPECT_EQ(m.param_bound_violations, 0) << "seed " << seed;
    EXPECT_FALSE(m.safe_stop) << "seed " << seed;
    EXPECT_EQ(m.qp_failures, 0) << "seed " << seed;
  }
  std::printf("paper, MHE-NMPC, Bullet, %d seeds (true time-based error, m)\n", kSeeds);
  std::printf("  strip mean    median %.3f:%s\n", median(strip_mean), list(strip_mean).c_str());
  std::printf("  headland mean median %.3f:%s\n", median(head_mean), list(head_mean).c_str());
  std::printf("  strip p95     median %.3f:%s\n", median(strip_p95), list(strip_p95).c_str());
  std::printf("  headland p95  median %.3f:%s\n", median(head_p95), list(head_p95).c_str());
  std::printf("  |kappa_hat - kappa| on strips median %.4f (against the 3 s window mean %.4f)\n",
              median(kappa_mae), median(kappa_mae_window));
  EXPECT_LE(median(strip_mean), 0.20);
  EXPECT_LE(median(head_mean), 0.45);
  EXPECT_LE(median(strip_p95), 0.50);
  EXPECT_LE(median(head_p95), 1.15);
  // The MHE's kappa follows the physics' kappa of each sample interval on strips.
  EXPECT_LE(median(kappa_mae), 0.03);
}

/// Paired differences b - a over the seeds, and how many are positive (a better).
struct Paired {
  std::vector<double> diff;
  int a_better = 0;
};

Paired paired(const std::vector<double>& a, const std::vector<double>& b) {
  Paired p;
  for (std::size_t i = 0; i < a.size(); ++i) {
    p.diff.push_back(b[i] - a[i]);
    if (b[i] > a[i]) ++p.a_better;
  }
  return p;
}

// "Most seeds": at least three quarters of them.
constexpr int kMost = (3 * kSeeds + 3) / 4;

TEST(ClosedLoopBullet, OnMudSlipAdaptationBeatsFixedParametersInHeadlandTurns) {
  auto head = [](const RunMetrics& m) { return m.time_error_true.headlands.mean; };
  const std::vector<double> mhe = overSeeds("mud", {}, head);
  const std::vector<double> fixed = overSeeds("mud", {{"nmpc.fixed_params", "true"}}, head);
  const Paired p = paired(mhe, fixed);
  std::printf(
      "mud headland mean: MHE-NMPC%s\n  fixed parameters%s\n  median difference %.3f m, "
      "MHE-NMPC better on %d of %d seeds\n",
      list(mhe).c_str(), list(fixed).c_str(), median(p.diff), p.a_better, kSeeds);
  EXPECT_GT(median(p.diff), 0.0);
  EXPECT_GE(p.a_better, kMost);
}

// The baselines keep their default gains, as the NMPC keeps the paper's weights: one controller on
// every soil, only the estimator adapting. On the kinematic plant with kappa = 0.9, mu = 0.8 those
// gains are within 20 % of what `fieldtrack tune` finds there (README, "Baselines"). This is the
// statement that holds: re-tuned on mud itself, pure pursuit beats the MHE-NMPC there (README),
// and no test here claims otherwise.
TEST(ClosedLoopBullet, OnMudTheMheNmpcBeatsPurePursuitAndStanleyAtTheirDefaultGains) {
  auto all = [](const RunMetrics& m) { return m.time_error_true.all.mean; };
  const std::vector<double> mhe = overSeeds("mud", {}, all);
  for (const char* baseline : {"pure_pursuit", "stanley"}) {
    const std::vector<double> b = overSeeds("mud", {{"controller", baseline}}, all);
    const Paired p = paired(mhe, b);
    std::printf(
        "mud time-based error mean: MHE-NMPC%s\n  %s%s\n  median difference %.3f m, "
        "MHE-NMPC better on %d of %d seeds\n",
        list(mhe).c_str(), baseline, list(b).c_str(), median(p.diff), p.a_better, kSeeds);
    EXPECT_GT(median(p.diff), 0.0) << baseline;
    EXPECT_GE(p.a_better, kMost) << baseline;
  }
}

}  // namespace
}  // namespace ft

namespace ft {
namespace {

// At actuation periods of 0.1 and 0.2 s the tractor once never drove: its wheels spun at
// -2.5 m/s while +2 m/s was commanded (the wheel-speed PID held for a whole period). At every
// period from the paper's 5 ms to the 0.2 s sample period the realized wheel speed follows the
// command and the tractor tracks the paper pattern.
TEST(ClosedLoopBullet, ActuationPeriodsUpTo200msDriveTheTractorAsCommanded) {
  for (const char* period : {"0.005", "0.02", "0.05", "0.1", "0.2"}) {
    const Scenario sc =
        scenario("paper", 1, {{"actuation.period_s", period}, {"duration_s", "60"}});
    const RunResult r = runScenario(sc);
    double commanded = 0.0, realized = 0.0, travelled = 0.0;
    int n = 0;
    const auto& s = r.recorder.samples();
    for (std::size_t k = 1; k < s.size(); ++k) {
      travelled += std::hypot(s[k].truth.x(Ix::x) - s[k - 1].truth.x(Ix::x),
                              s[k].truth.x(Ix::y) - s[k - 1].truth.x(Ix::y));
      if (s[k].t_s < 10.0) continue;
      commanded += s[k].command.u1_mps;
      realized += s[k].truth.u1_mps;
      ++n;
    }
    ASSERT_GT(n, 0);
    commanded /= n;
    realized /= n;
    EXPECT_NEAR(realized, commanded, 0.1) << "actuation.period_s " << period;
    // 60 s at the reference's 1.5 m/s is 90 m; the tractor drives most of it.
    EXPECT_GT(travelled, 80.0) << "actuation.period_s " << period;
    EXPECT_LT(r.metrics.time_error_true.strips.mean, 0.5) << "actuation.period_s " << period;
  }
}

// The physics rate is converged at the default 1 kHz: on the paper field, doubling it moves
// no run's strip or turn mean by more than 0.6 / 0.7 mm over 20 seeds, and 400 Hz none by more
// than 1.1 / 1.7 mm (docs/results.md, "The physics rate"). Asserted on every one of three seeds,
// each run at all three rates, with about twice the measured differences as the bound.
TEST(ClosedLoopBullet, ThePaperFieldsErrorsAreConvergedInThePhysicsRate) {
  for (int seed = 1; seed <= 3; ++seed) {
    const auto at = [&](const char* rate_hz) {
      return runScenario(scenario("paper", seed, {{"physics.rate_hz", rate_hz}}))
          .metrics.time_error_true;
    };
    const auto base = at("1000");
    for (const auto& [rate, bound_m] : {std::pair{"2000", 0.0015}, std::pair{"400", 0.003}}) {
      const auto e = at(rate);
      std::printf("seed %d, %s Hz against 1 kHz: strips %+.4f m, turns %+.4f m\n", seed, rate,
                  e.strips.mean - base.strips.mean, e.headlands.mean - base.headlands.mean);
      EXPECT_NEAR(e.strips.mean, base.strips.mean, bound_m) << "seed " << seed << ", " << rate;
      EXPECT_NEAR(e.headlands.mean, base.headlands.mean, bound_m)
          << "seed " << seed << ", " << rate;
    }
  }
}

}  // namespace
}  // namespace ft
