// The LQR on the path-error model (controller/lqr_controller.h): the discretization, the Riccati
// solution and the closed loop, analytic cases first.
#include "controller/lqr_controller.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "vehicle/kinematic_plant.h"

namespace ft {
namespace {

constexpr double kRiccatiTol = 1e-8;

TEST(LqrDesign, TheDiscreteModelIsTheExactZeroOrderHoldOfThePathErrorModel) {
  LqrOptions o;
  const double v = 1.5, mu = 1.0, T = o.sample_period_s, l = o.wheelbase_m;
  const LqrDesign d = designLqr(o, v, mu, 0.0, Eigen::Matrix3d::Zero());
  // A constant steering rate u2 from rest: delta = u2 t, psi = g u2 t^2 / 2, e = v g u2 t^3 / 6.
  const double g = v / l;
  const Eigen::Vector3d x1 = d.B_d;  // u2 = 1 for one period from xi = 0
  EXPECT_NEAR(x1(2), T, 1e-15);
  EXPECT_NEAR(x1(1), g * T * T / 2.0, 1e-15);
  EXPECT_NEAR(x1(0), v * g * T * T * T / 6.0, 1e-15);
  EXPECT_NEAR(d.A_d(0, 2), v * g * T * T / 2.0, 1e-15);
}

TEST(LqrDesign, TheGainSolvesTheRiccatiEquationAndStabilizesOverTheOperatingRange) {
  const LqrOptions o;
  const Eigen::Matrix3d Q =
      Eigen::Vector3d(o.weight_lateral_1pm2, o.weight_heading_1prad2, o.weight_steer_1prad2)
          .asDiagonal();
  for (double v : {0.3, 0.8, 1.5, 2.0}) {
    for (double mu : {0.5, 0.8, 1.0}) {
      for (double ff : {0.0, 0.25}) {
        const LqrDesign d = designLqr(o, v, mu, ff, Eigen::Matrix3d::Zero());
        ASSERT_TRUE(d.converged) << v << " " << mu;
        const Eigen::Vector3d PB = d.P * d.B_d;
        const Eigen::Matrix3d residual = Q + d.A_d.transpose() * d.P * d.A_d -
                                         d.A_d.transpose() * PB * PB.transpose() * d.A_d /
                                             (o.weight_steer_rate_s2prad2 + d.B_d.dot(PB)) -
                                         d.P;
        EXPECT_LT(residual.norm(), kRiccatiTol * d.P.norm()) << v << " " << mu;
        const Eigen::Matrix3d closed = d.A_d - d.B_d * d.K;
        const double radius = closed.eigenvalues().cwiseAbs().maxCoeff();
        EXPECT_LT(radius, 1.0) << "v " << v << " mu " << mu;
      }
    }
  }
}

TEST(LqrDesign, AWarmStartConvergesToTheSameGainInFewerIterations) {
  const LqrOptions o;
  const LqrDesign cold = designLqr(o, 1.5, 0.9, 0.1, Eigen::Matrix3d::Zero());
  const LqrDesign warm = designLqr(o, 1.5, 0.9, 0.1, cold.P);
  EXPECT_LT(warm.iterations, cold.iterations / 10);
  EXPECT_LT((warm.K - cold.K).norm(), 1e-6 * cold.K.norm());
}

/// The kinematic plant with the true state fed back, on a straight reference north from 0.
Reference straightNorth() {
  PaperPatternOptions p;
  p.strips = 1;
  p.curve_amplitude_m = 0.0;
  return Reference::paperPattern(p);
}

TEST(LqrController, PullsAnOffsetTractorOntoAStraightPathAndHoldsIt) {
  const Reference ref = straightNorth();
  LqrOptions o;
  LqrController c(o, ref, false);
  KinematicPlantOptions po;
  po.sensors.noise = false;
  KinematicPlant plant(po, StateVec(1.0, 0.0, M_PI / 2, 0.0), 1);  // 1 m right of the path
  double worst_late = 0.0;
  for (int k = 0; k < 150; ++k) {
    plant.sample();
    const Truth t = plant.truth();
    Estimate e;
    e.x = t.x;
    e.u1_hat_mps = t.u1_mps;
    const Command cmd = c.feedback(e, k * o.sample_period_s);
    ASSERT_LE(std::abs(cmd.u2_radps), o.steer_rate_max_radps);
    plant.actuate(cmd);
    for (int i = 0; i < 200; ++i) plant.step(0.001);
    if (k * o.sample_period_s > 20.0) worst_late = std::max(worst_late, std::abs(t.x(Ix::x)));
  }
  EXPECT_LT(worst_late, 0.01);  // 1 cm after 20 s, on a path of 45 m
}

}  // namespace
}  // namespace ft
