#include "estimator/mhe.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <new>
#include <utility>

#include "estimator/ekf.h"
#include "estimator/mhe_estimator.h"
#include "tests/estimator/estimator_test_util.h"
#include "tests/support/counting_allocator.h"

namespace ft {
namespace {

using test::kDeg;
using test::kTs;

constexpr double kConvergedTol = 1e-4;  // beta [rad], kappa, mu [-]

// Input of interval k of the noise-free drive: speed varies a little, delta follows curves().
ControlVec driveInput(int k) {
  const double t = k * kTs;
  return ControlVec(1.5 + 0.3 * std::sin(0.4 * t), (test::curves(t + kTs) - test::curves(t)) / kTs);
}

TEST(Mhe, NoiseFreeMeasurementsConvergeToTheTrueBetaKappaMuFromAPoorGuess) {
  const KinematicModel model;
  const MheOptions opt;
  Mhe mhe(model, opt);
  const Mhe::Integrator F(model, opt.sample_period_s, opt.integrator_steps);
  AugVec z_true;
  z_true << 0.0, 0.0, 0.3, test::curves(0.0), 0.9, 0.8;
  AugVec guess = z_true;
  guess(Ix::x) += 0.8;
  guess(Ix::y) -= 0.6;  // 1 m off
  guess(Ix::beta) += 20.0 * kDeg;
  guess(Ix::kappa) = guess(Ix::mu) = 1.0;
  mhe.start(guess, guess, opt.prior_sigma.cwiseInverse().asDiagonal());

  const int windows = 8, samples = windows * opt.horizon;
  int converged_at = -1;
  double worst_after = 0.0;
  ControlVec u_prev = ControlVec::Zero();
  for (int k = 0; k <= samples; ++k) {
    ASSERT_TRUE(mhe.feedback(model.hState(z_true), true, u_prev)) << "sample " << k;
    const AugVec& z = mhe.estimate();
    const double err = std::max({std::abs(z(Ix::beta) - z_true(Ix::beta)),
                                 std::abs(z(Ix::kappa) - z_true(Ix::kappa)),
                                 std::abs(z(Ix::mu) - z_true(Ix::mu))});
    if (err < kConvergedTol && converged_at < 0) converged_at = k;
    if (err >= kConvergedTol) converged_at = -1;
    if (k >= 5 * opt.horizon) worst_after = std::max(worst_after, err);
    const ControlVec u = driveInput(k);
    mhe.prepare(u);
    z_true = F.integrate(z_true, u);
    u_prev = u;
  }
  std::printf(
      "noise-free: converged (error < 1e-4 for good) at sample %d (window %.1f); "
      "worst error from window 5 on: %.3g\n",
      converged_at, converged_at / double(opt.horizon), worst_after);
  ASSERT_GE(converged_at, 0);
  EXPECT_LE(converged_at, 5 * opt.horizon);
  EXPECT_LT(worst_after, kConvergedTol);
}

TEST(Mhe, FixedParametersStayAtOne) {
  const KinematicModel model;
  MheOptions opt;
  MheEstimator est(model, opt, true);
  KinematicPlantOptions plant;
  plant.kappa = 0.9;
  plant.mu = 0.8;
  const auto run = test::drive(est, plant, 3, 30.0, test::weave);
  for (const auto& s : run) {
    EXPECT_EQ(s.estimate.p(Ix::p_kappa), 1.0);
    EXPECT_EQ(s.estimate.p(Ix::p_mu), 1.0);
  }
}

TEST(Mhe, EstimateIsMarkedInvalidUntilTheCourseIsKnownThenTheWindowGrows) {
  const KinematicModel model;
  const MheOptions opt;
  MheEstimator est(model, opt, false);
  KinematicPlantOptions plant;
  const auto run = test::drive(est, plant, 4, 10.0, test::weave);
  EXPECT_FALSE(run.front().estimate.valid);
  int first_valid = -1;
  for (int k = 0; k < static_cast<int>(run.size()); ++k)
    if (run[k].estimate.valid && first_valid < 0) first_valid = k;
  // 1.5 m/s: the antenna passes 0.5 m during the third interval.
  EXPECT_GE(first_valid, 2);
  EXPECT_LE(first_valid, 3);
  EXPECT_EQ(est.mhe().intervals(), opt.horizon);
  for (int k = first_valid; k < static_cast<int>(run.size()); ++k)
    EXPECT_TRUE(run[k].estimate.valid);
}

template <class E>
long worstAllocations(E& est, int samples, int from) {
  KinematicPlantOptions plant;
  plant.kappa = 0.9;
  plant.mu = 0.8;
  plant.sensors.gps.dropout_start_s = 8.0;
  plant.sensors.gps.dropout_duration_s = 3.0;
  KinematicPlant p(plant, StateVec(0, 0, 0.3, 0), 9);
  long worst = 0;
  for (int k = 0; k < samples; ++k) {
    const Measurement y = p.sample();
    const Command cmd = test::patternCommand(test::weave, k * kTs, 1.5);
    test::AllocationCounter counter;
    est.estimate(y);
    est.prepare(cmd);
    const long n = counter.stop();
    if (k >= from) worst = std::max(worst, n);
    p.actuate(cmd);
    for (int i = 0; i < 200; ++i) p.step(1e-3);
  }
  return worst;
}

TEST(Mhe, NoHeapAllocationInEstimationOrPreparation) {
  const KinematicModel model;
  test::AllocationCounter construction;
  MheEstimator est(model, MheOptions{}, false);
  ASSERT_GT(construction.stop(), 0);  // the counter sees the workspace
  // From the first sample on: the start-up replay, the growing window, a GPS dropout.
  EXPECT_EQ(worstAllocations(est, 100, 0), 0);
  EXPECT_TRUE(est.mhe().stats().qp_status == ocp::QpStatus::kOptimal);
}

TEST(Mhe, DeferringTheInverseGivesTheSameEstimatesToRoundingWithoutAllocating) {
  // mhe.defer_inverse: the unconstrained windows solved by triangular solves, the constrained
  // ones (held through a GPS dropout) from J0 as always; the estimates of the two must agree to
  // rounding over a run that has both, and the deferred estimator must not allocate.
  const KinematicModel model;
  KinematicPlantOptions plant;
  plant.kappa = 0.9;
  plant.mu = 0.8;
  plant.sensors.gps.dropout_start_s = 8.0;
  plant.sensors.gps.dropout_duration_s = 3.0;
  MheOptions deferred_options;
  deferred_options.defer_inverse = true;
  MheEstimator eager(model, MheOptions{}, false), deferred(model, deferred_options, false);
  const auto a = test::drive(eager, plant, 9, 30.0, test::weave);
  const auto b = test::drive(deferred, plant, 9, 30.0, test::weave);
  ASSERT_EQ(a.size(), b.size());
  int constrained = 0, unconstrained = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].estimate.valid, b[k].estimate.valid) << "sample " << k;
    EXPECT_EQ(a[k].health.qp_status, b[k].health.qp_status) << "sample " << k;
    EXPECT_LT((a[k].estimate.x - b[k].estimate.x).lpNorm<Eigen::Infinity>(), 1e-9)
        << "sample " << k;
    EXPECT_LT((a[k].estimate.p - b[k].estimate.p).lpNorm<Eigen::Infinity>(), 1e-9)
        << "sample " << k;
    (b[k].health.qp_iterations > 0 ? constrained : unconstrained) += 1;
  }
  EXPECT_GT(constrained, 5);
  EXPECT_GT(unconstrained, 100);
  MheEstimator fresh(model, deferred_options, false);
  EXPECT_EQ(worstAllocations(fresh, 100, 0), 0);
}

TEST(Ekf, NoHeapAllocationInEstimation) {
  const KinematicModel model;
  EkfEstimator est(model, EkfOptions{}, false);
  EXPECT_EQ(worstAllocations(est, 100, 0), 0);
}

/// The MHE after 30 samples weaving on the kinematic plant (kappa 0.9, mu 0.8), prepared for the
/// next sample; the last of the 30 fixes lost where `last_fix_lost`. Also that next measurement.
std::pair<Mhe, Measurement> weavingMhe(bool last_fix_lost) {
  const KinematicModel model;
  const MheOptions opt;
  MheEstimator est(model, opt, false);
  KinematicPlantOptions plant;
  plant.kappa = 0.9;
  plant.mu = 0.8;
  KinematicPlant p(plant, StateVec(0, 0, 0.3, 0), 11);
  for (int k = 0; k < 30; ++k) {
    Measurement y = p.sample();
    if (last_fix_lost && k == 29) y.gps_valid = false;
    est.estimate(y);
    const Command cmd = test::patternCommand(test::weave, k * kTs, 1.5);
    est.prepare(cmd);
    p.actuate(cmd);
    for (int i = 0; i < 200; ++i) p.step(1e-3);
  }
  return {est.mhe(), p.sample()};
}

TEST(Mhe, Chi2IsTheMeasurementsCostAfterTheStepWhenReadOrAfterThePreparation) {
  // chi2 and step_norm are not part of the estimation phase: they are computed when stats() is
  // first read after a feedback, or at the start of the next preparation, from what the
  // feedback left. Either way they have the same bits; and chi2 is the measurements' part of
  // the window's cost at the new solution (the Gauss-Newton model's value, so to the model's
  // second-order error).
  const auto [mhe, y] = weavingMhe(false);
  const ControlVec yu(y.u1_mps, y.u2_radps);
  const Vec3 ys(y.gps_W_m.x(), y.gps_W_m.y(), y.delta_rad);
  Mhe a = mhe, b = mhe;
  ASSERT_TRUE(a.feedback(ys, true, yu));
  const MheStats read_now = a.stats();
  ASSERT_TRUE(b.feedback(ys, true, yu));
  b.prepare(yu);
  EXPECT_EQ(b.stats().chi2, read_now.chi2);
  EXPECT_EQ(b.stats().step_norm, read_now.step_norm);
  EXPECT_GT(read_now.step_norm, 0.0);

  const MheWindow win = a.window();
  a.applyStep();
  const AugVec& z0 = a.states()[0];
  const double prior = (win.prior_root * (z0 - win.z_prior)).squaredNorm();
  const double measurements = a.windowCost(win, z0, a.controls()) - prior;
  EXPECT_NEAR(read_now.chi2, measurements, 1e-3 * measurements);
}

TEST(MheEstimator, ItsHealthIsTheSameReadAfterTheEstimateOrAfterThePreparation) {
  // The estimator reads its solver's health outside the estimation phase: health() right after
  // estimate() and health() after prepare() give the same QP status, iterations and chi2.
  const KinematicModel model;
  MheEstimator a(model, MheOptions{}, false), b(model, MheOptions{}, false);
  KinematicPlantOptions plant;
  plant.kappa = 0.9;
  plant.mu = 0.8;
  KinematicPlant p(plant, StateVec(0, 0, 0.3, 0), 11);
  int compared = 0;
  for (int k = 0; k < 40; ++k) {
    const Measurement y = p.sample();
    a.estimate(y);
    b.estimate(y);
    const EstimatorHealth early = a.health();
    const Command cmd = test::patternCommand(test::weave, k * kTs, 1.5);
    a.prepare(cmd);
    b.prepare(cmd);
    const EstimatorHealth late = b.health();
    EXPECT_EQ(early.chi2, late.chi2) << "sample " << k;
    EXPECT_EQ(early.qp_iterations, late.qp_iterations) << "sample " << k;
    EXPECT_EQ(early.qp_status, late.qp_status) << "sample " << k;
    if (a.started() && early.chi2 > 0.0) ++compared;
    p.actuate(cmd);
    for (int i = 0; i < 200; ++i) p.step(1e-3);
  }
  EXPECT_GT(compared, 20);
}

TEST(Mhe, DuringADropoutThePreparationFactorizesForTheNextInvalidFix) {
  // After one invalid fix the preparation factorizes the Hessian without the next fix, so a
  // second invalid fix costs the estimation phase no refactorization, and its position still
  // cannot matter. (That the estimates are those of a refactorization in the estimation phase,
  // bit for bit, the paper run's unchanged samples.csv shows: docs/results.md, Speed.)
  const auto [mhe, y] = weavingMhe(true);
  const ControlVec yu(y.u1_mps, y.u2_radps);
  Mhe a = mhe, b = mhe;
  ASSERT_TRUE(a.feedback(Vec3(y.gps_W_m.x(), y.gps_W_m.y(), y.delta_rad), false, yu));
  EXPECT_TRUE(a.stats().gps_lost_prepared);
  EXPECT_FALSE(a.stats().refactorized);
  ASSERT_TRUE(
      b.feedback(Vec3(y.gps_W_m.x() + 100.0, y.gps_W_m.y() - 50.0, y.delta_rad), false, yu));
  EXPECT_EQ(a.estimate(), b.estimate());
  // A valid fix after a lost one uses the Hessian with its rows, as always.
  Mhe c = mhe;
  ASSERT_TRUE(c.feedback(Vec3(y.gps_W_m.x() + 0.1, y.gps_W_m.y(), y.delta_rad), true, yu));
  EXPECT_FALSE(c.stats().refactorized);
  EXPECT_GT((c.estimate() - a.estimate()).norm(), 1e-3);
}

TEST(Mhe, AnInvalidFixHasZeroWeightWhateverItsValue) {
  // The estimation phase prepared for a valid fix receives an invalid one: its rows leave the
  // Hessian and the gradient, so the reported position cannot matter.
  const auto [mhe, y] = weavingMhe(false);
  Mhe a = mhe, b = mhe;
  const ControlVec yu(y.u1_mps, y.u2_radps);
  ASSERT_TRUE(a.feedback(Vec3(y.gps_W_m.x(), y.gps_W_m.y(), y.delta_rad), false, yu));
  ASSERT_TRUE(
      b.feedback(Vec3(y.gps_W_m.x() + 100.0, y.gps_W_m.y() - 50.0, y.delta_rad), false, yu));
  EXPECT_TRUE(a.stats().refactorized);
  EXPECT_FALSE(a.stats().gps_lost_prepared);
  EXPECT_EQ(a.estimate(), b.estimate());
  EXPECT_EQ(a.stats().chi2, b.stats().chi2);
  // And with the fix valid the estimate does move with it.
  Mhe c = mhe;
  ASSERT_TRUE(c.feedback(Vec3(y.gps_W_m.x() + 0.1, y.gps_W_m.y(), y.delta_rad), true, yu));
  EXPECT_GT((c.estimate() - a.estimate()).norm(), 1e-3);
}

}  // namespace
}  // namespace ft
