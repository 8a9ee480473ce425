#include "controller/path_tracker.h"

#include <gtest/gtest.h>

#include <cmath>

#include "vehicle/kinematic_plant.h"

namespace ft {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Drives the kinematic plant (true slip kappa, mu known to the tracker) along the paper pattern
// and returns the mean time-based error over t >= 15 s.
double meanError(PathTrackerOptions::Law law, double kappa, double mu, double kappa_told = -1,
                 double mu_told = -1) {
  if (kappa_told < 0) kappa_told = kappa;
  if (mu_told < 0) mu_told = mu;
  const Reference ref = Reference::paperPattern();
  PathTrackerOptions o;
  o.law = law;
  // kappa = 0.7 needs 2.14 m/s of wheel speed for the reference's 1.5 m/s: above the default
  // bound of 2 m/s (set for soft soil, where more wheel speed digs in); this plant has no soil.
  o.speed_max_mps = 3.0;
  PathTracker ctrl(o, ref, false);
  KinematicPlantOptions po;
  po.kappa = kappa;
  po.mu = mu;
  po.sensors.noise = false;
  const Eigen::Vector3d s = ref.startPose(2.0, 20 * kDeg);
  KinematicPlant plant(po, StateVec(s(0), s(1), s(2), 0), 1);
  double sum = 0;
  int n = 0;
  for (int k = 0; k * 0.2 < ref.duration_s(); ++k) {
    const double t = 0.2 * k;
    plant.sample();
    const Truth tr = plant.truth();
    Estimate e;
    e.x = tr.x;
    e.p = ParamVec(kappa_told, mu_told);
    e.u1_hat_mps = tr.u1_mps;
    const Command c = ctrl.feedback(e, t);
    EXPECT_LE(std::abs(c.u2_radps), o.steer_rate_max_radps + 1e-12);
    if (t >= 15.0) {
      const ReferencePoint r = ref.at(t);
      sum += std::hypot(tr.x(Ix::x) - r.x_m, tr.x(Ix::y) - r.y_m);
      ++n;
    }
    plant.actuate(c);
    for (int i = 0; i < 200; ++i) plant.step(1e-3);
  }
  return sum / n;
}

TEST(PathTracker, PurePursuitTracksThePaperPatternToCentimetres) {
  EXPECT_LT(meanError(PathTrackerOptions::Law::kPurePursuit, 0.9, 0.8), 0.03);
}

TEST(PathTracker, StanleyTracksThePaperPatternToWithinATenthOfAMetre) {
  // Not to centimetres like pure pursuit: Stanley keeps the front axle on the path, and the rear
  // axle, which is scored, runs about 0.2 m inside the 5 m turns.
  const double e = meanError(PathTrackerOptions::Law::kStanley, 0.9, 0.8);
  EXPECT_LT(e, 0.1);
}

TEST(PathTracker, SlipCompensationMattersWhenTheSlipIsStrong) {
  // The same law told kappa = mu = 1 against a plant with kappa = 0.7, mu = 0.6 lags and cuts.
  const double compensated = meanError(PathTrackerOptions::Law::kPurePursuit, 0.7, 0.6);
  const double blind = meanError(PathTrackerOptions::Law::kPurePursuit, 0.7, 0.6, 1.0, 1.0);
  EXPECT_LT(compensated, 0.05);
  EXPECT_GT(blind, 1.5 * compensated) << "compensated " << compensated << " blind " << blind;
}

}  // namespace
}  // namespace ft
