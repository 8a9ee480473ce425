// Accuracy of the MHE (and, for comparison, the EKF) on the kinematic plant with the paper's
// Gaussian sensors (Sec. 5), the plant driven open-loop (no controller in the loop): field-like
// turns (25 deg held for 7 s, alternating, with straight stretches between) for the accuracy,
// weaving for the bounds and the dropout.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "estimator/ekf.h"
#include "estimator/mhe_estimator.h"
#include "tests/estimator/estimator_test_util.h"

namespace ft {
namespace {

using test::kDeg;

constexpr int kSeeds = 10;
constexpr double kDuration = 60.0;   // [s]
constexpr double kScoreFrom = 15.0;  // [s], the scoring window's default start
constexpr double kTurn = 15.0 * kDeg;
// Limits on the median over seeds of the per-seed RMSE, over samples with |delta| > 15.
constexpr double kKappaRmseMax = 0.025;
constexpr double kBetaRmseMax = 2.0 * kDeg;
constexpr double kMuRmseMax = 0.08;
constexpr double kParamBoundTol = 1e-9;

KinematicPlantOptions slipPlant(double kappa, double mu) {
  KinematicPlantOptions p;
  p.kappa = kappa;
  p.mu = mu;
  return p;
}

TEST(EstimatorAccuracy, PaperNoiseMedianRmseOverTenSeedsIsWithinTheIssuesLimits) {
  const KinematicModel model;
  std::vector<double> kappa, beta, mu, kappa_ekf, beta_ekf, mu_ekf;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MheEstimator mhe(model, MheOptions{}, false);
    EkfEstimator ekf(model, EkfOptions{}, false);
    const auto plant = slipPlant(0.9, 0.8);
    const test::Rmse m =
        test::rmse(test::drive(mhe, plant, seed, kDuration, test::turns), kScoreFrom, kTurn);
    const test::Rmse e =
        test::rmse(test::drive(ekf, plant, seed, kDuration, test::turns), kScoreFrom, kTurn);
    std::printf(
        "seed %2d  MHE kappa %.4f beta %.3f deg mu %.4f | EKF kappa %.4f beta %.3f deg "
        "mu %.4f  (%d samples)\n",
        seed, m.kappa, m.beta_rad / kDeg, m.mu, e.kappa, e.beta_rad / kDeg, e.mu, m.samples);
    kappa.push_back(m.kappa);
    beta.push_back(m.beta_rad);
    mu.push_back(m.mu);
    kappa_ekf.push_back(e.kappa);
    beta_ekf.push_back(e.beta_rad);
    mu_ekf.push_back(e.mu);
  }
  std::printf(
      "median  MHE kappa %.4f beta %.3f deg mu %.4f | EKF kappa %.4f beta %.3f deg mu "
      "%.4f\n",
      test::median(kappa), test::median(beta) / kDeg, test::median(mu), test::median(kappa_ekf),
      test::median(beta_ekf) / kDeg, test::median(mu_ekf));
  EXPECT_LE(test::median(kappa), kKappaRmseMax);
  EXPECT_LE(test::median(beta), kBetaRmseMax);
  EXPECT_LE(test::median(mu), kMuRmseMax);
}

TEST(EstimatorAccuracy, WithoutSlipTheMheStaysAtOrBelowOneAndTheEkfIsCounted) {
  const KinematicModel model;
  int ekf_over = 0, ekf_samples = 0, mhe_samples = 0;
  double ekf_max = 0.0, mhe_max = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MheEstimator mhe(model, MheOptions{}, false);
    EkfEstimator ekf(model, EkfOptions{}, false);
    const auto plant = slipPlant(1.0, 1.0);
    for (const auto& s : test::drive(mhe, plant, seed, kDuration, test::weave)) {
      if (!s.estimate.valid) continue;
      ++mhe_samples;
      mhe_max = std::max(mhe_max, s.estimate.p.maxCoeff());
      ASSERT_LE(s.estimate.p.maxCoeff(), 1.0 + kParamBoundTol)
          << "seed " << seed << " t " << s.truth.t_s;
    }
    for (const auto& s : test::drive(ekf, plant, seed, kDuration, test::weave)) {
      if (!s.estimate.valid) continue;
      ++ekf_samples;
      const double raw = s.health.p_raw.maxCoeff();
      if (raw > 1.0) ++ekf_over;
      ekf_max = std::max(ekf_max, raw);
    }
  }
  std::printf(
      "no slip, %d seeds: MHE max p %.12f over %d samples; EKF raw p > 1 at %d of %d "
      "samples (%.1f %%), max %.4f\n",
      kSeeds, mhe_max, mhe_samples, ekf_over, ekf_samples, 100.0 * ekf_over / ekf_samples, ekf_max);
  EXPECT_GT(ekf_over, 0);  // the comparison shows what the bounds buy
}

TEST(EstimatorAccuracy, ThreeSecondGpsDropoutStaysBoundedAndRecovers) {
  const KinematicModel model;
  constexpr double kStart = 30.0, kLength = 3.0, kSettle = 3.0;  // [s]
  constexpr double kMaxDuring = 0.3;                             // [m]
  // Recovered: from kSettle after the dropout on, no worse than the same seed without a dropout
  // over the same span, plus this margin [m].
  constexpr double kRecoveryMargin = 0.02;
  double worst_during = 0.0, worst_excess = -1.0, worst_ekf = 0.0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    auto plant = slipPlant(0.9, 0.8);
    MheEstimator clean(model, MheOptions{}, false);
    const auto run_clean = test::drive(clean, plant, seed, 45.0, test::weave);
    plant.sensors.gps.dropout_start_s = kStart;
    plant.sensors.gps.dropout_duration_s = kLength;
    MheEstimator mhe(model, MheOptions{}, false);
    EkfEstimator ekf(model, EkfOptions{}, false);
    const auto run = test::drive(mhe, plant, seed, 45.0, test::weave);
    const auto run_ekf = test::drive(ekf, plant, seed, 45.0, test::weave);
    auto error = [](const test::SampleResult& s) {
      return (s.estimate.x.head<2>() - s.truth.x.head<2>()).norm();
    };
    double after = 0.0, after_clean = 0.0;
    for (std::size_t k = 0; k < run.size(); ++k) {
      const double t = run[k].truth.t_s;
      if (t >= kStart - 1e-9 && t < kStart + kLength + kSettle) {
        worst_during = std::max(worst_during, error(run[k]));
        worst_ekf = std::max(worst_ekf, error(run_ekf[k]));
      }
      if (t >= kStart + kLength + kSettle) {
        after = std::max(after, error(run[k]));
        after_clean = std::max(after_clean, error(run_clean[k]));
      }
    }
    worst_excess = std::max(worst_excess, after - after_clean);
  }
  std::printf(
      "GPS dropout 3 s, %d seeds: MHE worst position error %.3f m during it and the 3 s "
      "after; from then on at most %.3f m worse than without the dropout; EKF worst "
      "during %.3f m\n",
      kSeeds, worst_during, worst_excess, worst_ekf);
  EXPECT_LE(worst_during, kMaxDuring);
  EXPECT_LE(worst_excess, kRecoveryMargin);
}

}  // namespace
}  // namespace ft
