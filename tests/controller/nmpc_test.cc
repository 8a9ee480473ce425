#include "controller/nmpc.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>

#include "controller/nmpc_controller.h"
#include "engine/ocp/qp_kkt.h"
#include "tests/support/counting_allocator.h"
#include "vehicle/kinematic_plant.h"

namespace ft {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kBoundTol = 1e-8;

// References along the x axis at 1.5 m/s from x = x0 + 1.5 t.
void straightReferences(Nmpc& nmpc, double t_s) {
  for (int i = 0; i <= nmpc.horizon(); ++i) {
    nmpc.references()(0, i) = 1.5 * (t_s + i * nmpc.options().sample_period_s);
    nmpc.references()(1, i) = 0.0;
  }
}

TEST(Nmpc, NoHeapAllocationInPreparationOrFeedback) {
  const KinematicModel model;
  long at_construction = 0;
  std::unique_ptr<Nmpc> owned;
  {
    test::AllocationCounter counter;
    owned = std::make_unique<Nmpc>(model, NmpcOptions{});
    at_construction = counter.stop();
  }
  ASSERT_GT(at_construction, 0);  // the counter sees the workspace allocated
  Nmpc& nmpc = *owned;
  AugVec z0 = augment(StateVec(0, 1.0, 0.2, 0), ParamVec(0.9, 0.8));
  nmpc.initialize(z0, 1.5);
  straightReferences(nmpc, 0);
  nmpc.prepare(false);
  nmpc.feedback(z0, 1.5);  // warm-up
  const Nmpc::Integrator F(model, 0.2, 1);
  long worst = 0;
  for (int k = 1; k < 40; ++k) {
    z0 = F.integrate(z0, nmpc.controls()[0]);
    straightReferences(nmpc, 0.2 * k);
    test::AllocationCounter counter;
    nmpc.prepare(true);
    nmpc.feedback(z0, 1.5);
    worst = std::max(worst, counter.stop());
  }
  EXPECT_EQ(worst, 0);
}

// The path frame's weights: the lateral error counts f times the along-track error, whichever
// way the path lies on the map, so a larger f plans a faster return to the line, the same plan
// for the same problem turned; and still no allocation.
TEST(Nmpc, ALateralWeightFactorPullsThePlanOntoThePathWhicheverWayItLies) {
  constexpr double kLateralShare = 0.7;  // f = 8 leaves at most this share of f = 1's lateral error
  constexpr double kTurnedTol = 1e-9;    // [m^2] the turned problem's lateral error
  constexpr double kTurnedControlTol = 1e-7;  // [m/s, rad/s] the turned problem's plan
  const KinematicModel model;
  struct Plan {
    double lateral = 0.0;  // sum of squares of the planned nodes' lateral errors [m^2]
    std::vector<ControlVec> u;
  };
  auto plan = [&](double factor, double heading) {
    const double c = std::cos(heading), s = std::sin(heading);
    // The tractor 1 m behind the reference and 0.6 m to its right, on the reference's heading.
    const AugVec z0 =
        augment(StateVec(-1.0 * c + 0.6 * s, -1.0 * s - 0.6 * c, heading, 0), ParamVec::Ones());
    NmpcOptions o;
    o.lateral_weight_factor = factor;
    Nmpc nmpc(model, o);
    nmpc.initialize(z0, 1.5);
    for (int i = 0; i <= nmpc.horizon(); ++i) {
      const double d = 1.5 * i * o.sample_period_s;
      nmpc.references()(0, i) = d * c;
      nmpc.references()(1, i) = d * s;
      nmpc.referenceHeadings()(i) = heading;
    }
    EXPECT_GE(nmpc.solveToConvergence(z0, 1.5, 200, 1e-9), 0) << "f = " << factor;
    Plan p;
    p.u = nmpc.controls();
    for (int i = 1; i <= nmpc.horizon(); ++i) {
      const AugVec& z = nmpc.states()[i];
      const double ex = z(Ix::x) - nmpc.references()(0, i), ey = z(Ix::y) - nmpc.references()(1, i);
      p.lateral += std::pow(-s * ex + c * ey, 2);
    }
    test::AllocationCounter counter;
    nmpc.prepare(true);
    nmpc.feedback(z0, 1.5);
    EXPECT_EQ(counter.stop(), 0) << "f = " << factor;
    return p;
  };
  const Plan one = plan(1.0, 30 * kDeg), eight = plan(8.0, 30 * kDeg);
  EXPECT_LT(eight.lateral, kLateralShare * one.lateral) << one.lateral << " " << eight.lateral;
  const Plan turned = plan(8.0, 120 * kDeg);
  EXPECT_NEAR(turned.lateral, eight.lateral, kTurnedTol);
  for (int i = 0; i < static_cast<int>(eight.u.size()); ++i) {
    EXPECT_LT((turned.u[i] - eight.u[i]).cwiseAbs().maxCoeff(), kTurnedControlTol) << "node " << i;
  }
  // Unequal x and y weights have no path frame: the Nmpc refuses them.
  NmpcOptions unequal;
  unequal.lateral_weight_factor = 2.0;
  unequal.weight_y = 2.0;
  EXPECT_THROW(Nmpc(model, unequal), std::invalid_argument);
}

TEST(Nmpc, SteeringAngleBoundIsSoftSoAnEstimateBeyondItStillSolves) {
  const KinematicModel model;
  Nmpc nmpc(model, NmpcOptions{});
  const AugVec z0 = augment(StateVec(0, 0, 0, 45 * kDeg), ParamVec::Ones());
  nmpc.initialize(z0, 1.5);
  straightReferences(nmpc, 0);
  nmpc.prepare(false);
  const Command cmd = nmpc.feedback(z0, 1.5);
  EXPECT_EQ(nmpc.stats().qp_status, ocp::QpStatus::kOptimal);
  EXPECT_FALSE(nmpc.stats().fallback);
  // 45 deg cannot get back under 35 deg in one sample at 35 deg/s: the slack carries the excess.
  EXPECT_GT(nmpc.stats().slack_rad, 0.0);
  EXPECT_NEAR(cmd.u2_radps, -35 * kDeg, 1e-9);  // full counter-steering
}

TEST(Nmpc, BoundsHoldInEveryPlanFromAFarStart) {
  const KinematicModel model;
  const NmpcOptions o;
  Nmpc nmpc(model, o);
  const Nmpc::Integrator F(model, 0.2, 1);
  AugVec z = augment(StateVec(0, 5.0, 1.0, 0), ParamVec::Ones());
  nmpc.initialize(z, 1.5);
  straightReferences(nmpc, 0);
  nmpc.prepare(false);
  for (int k = 0; k < 100; ++k) {
    const Command c = nmpc.feedback(z, 1.5);
    ASSERT_EQ(nmpc.stats().qp_status, ocp::QpStatus::kOptimal) << k;
    for (const ControlVec& u : nmpc.controls()) {
      EXPECT_LE(std::abs(u(Ix::u2)), o.steer_rate_max_radps + kBoundTol) << k;
      EXPECT_GE(u(Ix::u1), o.speed_min_mps - kBoundTol);
      EXPECT_LE(u(Ix::u1), o.speed_max_mps + kBoundTol);
    }
    for (int i = 1; i <= nmpc.horizon(); ++i)
      EXPECT_LE(std::abs(nmpc.states()[i](Ix::delta)),
                o.steer_angle_max_rad + nmpc.stats().slack_rad + kBoundTol)
          << k;
    z = F.integrate(z, ControlVec(c.u1_mps, c.u2_radps));
    straightReferences(nmpc, 0.2 * (k + 1));
    nmpc.prepare(true);
  }
  EXPECT_NEAR(z(Ix::y), 0.0, 0.05);  // it got there
}

TEST(Nmpc, ThePlanIsTheSameWhetherItsStatesAreReadBeforeTheNextPreparationOrNot) {
  // The feedback phase leaves the states' expansion to the next preparation; reading the states
  // in between applies it early. Either way the next samples must be the same bits, and the
  // plan's steering angles that the feedback reports for the health must be the states' own.
  const KinematicModel model;
  const NmpcOptions o;
  Nmpc read(model, o), unread(model, o);
  const Nmpc::Integrator F(model, 0.2, 1);
  AugVec z = augment(StateVec(0, 3.0, 0.8, 0), ParamVec(0.9, 0.8));  // far: bounds active
  for (Nmpc* n : {&read, &unread}) {
    n->initialize(z, 1.5);
    straightReferences(*n, 0);
    n->prepare(false);
  }
  double largest_delta = 0.0;
  int active = 0;
  for (int k = 0; k < 60; ++k) {
    const Command a = read.feedback(z, 1.5);
    const Command b = unread.feedback(z, 1.5);
    ASSERT_EQ(read.stats().qp_status, ocp::QpStatus::kOptimal) << k;
    ASSERT_EQ(a.u1_mps, b.u1_mps) << k;
    ASSERT_EQ(a.u2_radps, b.u2_radps) << k;
    active += read.stats().active_constraints > 1;
    double max_delta = 0.0;
    for (int i = 1; i <= read.horizon(); ++i) {
      max_delta = std::max(max_delta, std::abs(read.states()[i](Ix::delta)));
    }
    ASSERT_EQ(read.stats().plan_max_abs_delta_rad, max_delta) << k;
    ASSERT_EQ(unread.stats().plan_max_abs_delta_rad, max_delta) << k;
    largest_delta = std::max(largest_delta, max_delta);
    z = F.integrate(z, ControlVec(a.u1_mps, a.u2_radps));
    for (Nmpc* n : {&read, &unread}) {
      straightReferences(*n, 0.2 * (k + 1));
      n->prepare(true);
    }
  }
  for (int i = 0; i <= read.horizon(); ++i) {
    for (int r = 0; r < kNz; ++r) ASSERT_EQ(read.states()[i](r), unread.states()[i](r)) << i;
  }
  EXPECT_GT(largest_delta, 0.1);  // the plan did steer
  EXPECT_GT(active, 0);           // and some QPs had more than the slack active
}

// NmpcOptions::riccati_step: where the QP's solution has no constraint active but the slack's
// bound, the Riccati recursion's step is that solution; where one is, the dense QP takes over in
// the same feedback and in the preparations after it. From a far start (bounds active for the
// first samples) with a Levenberg–Marquardt term and a speed reference that moves between the
// preparation and the feedback, both routes must give the dense QP's commands and plans to
// rounding, and neither may allocate.
TEST(Nmpc, TheRiccatiStepGivesTheDenseQpsPlansAndFallsBackWhereAConstraintIsActive) {
  const KinematicModel model;
  NmpcOptions o;
  o.levenberg_marquardt = 1e-3;
  NmpcOptions r = o;
  r.riccati_step = true;
  Nmpc dense(model, o), riccati(model, r);
  const Nmpc::Integrator F(model, 0.2, 1);
  AugVec z = augment(StateVec(0, 3.0, 0.8, 0), ParamVec(0.9, 0.8));
  for (Nmpc* n : {&dense, &riccati}) {
    n->initialize(z, 1.5);
    straightReferences(*n, 0);
    n->prepare(false);
  }
  int riccati_steps = 0, dense_with_active = 0;
  long allocations = 0;
  for (int k = 0; k < 80; ++k) {
    const double u1_hat = 1.5 + 0.1 * std::sin(0.7 * k);
    const Command a = dense.feedback(z, u1_hat);
    Command b;
    {
      test::AllocationCounter counter;
      b = riccati.feedback(z, u1_hat);
      allocations += counter.stop();
    }
    ASSERT_EQ(dense.stats().qp_status, ocp::QpStatus::kOptimal) << k;
    ASSERT_EQ(riccati.stats().qp_status, ocp::QpStatus::kOptimal) << k;
    EXPECT_NEAR(a.u1_mps, b.u1_mps, 1e-9) << k;
    EXPECT_NEAR(a.u2_radps, b.u2_radps, 1e-9) << k;
    EXPECT_NEAR(dense.stats().plan_max_abs_delta_rad, riccati.stats().plan_max_abs_delta_rad, 1e-9)
        << k;
    for (int i = 0; i < dense.horizon(); ++i) {
      EXPECT_LT((dense.controls()[i] - riccati.controls()[i]).cwiseAbs().maxCoeff(), 1e-9) << k;
    }
    if (riccati.stats().riccati_step) {
      ++riccati_steps;
      EXPECT_EQ(riccati.stats().qp_iterations, 0) << k;
      EXPECT_EQ(dense.stats().active_constraints, 1) << k << ": the QP had a constraint active";
    } else {
      dense_with_active += riccati.stats().active_constraints > 1;
    }
    z = F.integrate(z, ControlVec(a.u1_mps, a.u2_radps));
    straightReferences(dense, 0.2 * (k + 1));
    straightReferences(riccati, 0.2 * (k + 1));
    dense.prepare(true);
    test::AllocationCounter counter;
    riccati.prepare(true);
    allocations += counter.stop();
  }
  for (int i = 0; i <= dense.horizon(); ++i) {
    EXPECT_LT((dense.states()[i] - riccati.states()[i]).cwiseAbs().maxCoeff(), 1e-9) << i;
  }
  EXPECT_GT(riccati_steps, 40);     // the Riccati step in steady tracking
  EXPECT_GT(dense_with_active, 0);  // and the dense QP while bounds were active
  EXPECT_EQ(allocations, 0);
}

TEST(Nmpc, AWarmStartedQpGivesTheColdPlansInFewerIterationsWithoutAllocating) {
  // warm_start_qp: from a far start whose catch-up holds the steering rate's and the wheel
  // speed's bounds over many nodes, every plan equal to the cold solver's to 1e-9 (the same QP
  // solution to its tolerances, driven in the same closed loop), fewer QP iterations where
  // several constraints stay active, and no allocation in either phase.
  const KinematicModel model;
  NmpcOptions o;
  o.speed_max_mps = 1.8;  // the catch-up holds the wheel speed at its bound
  NmpcOptions w = o;
  w.warm_start_qp = true;
  Nmpc cold(model, o), warm(model, w);
  const Nmpc::Integrator F(model, 0.2, 1);
  AugVec z = augment(StateVec(-2.0, 3.0, 0.8, 0), ParamVec(0.9, 0.8));
  for (Nmpc* n : {&cold, &warm}) {
    n->initialize(z, 1.5);
    straightReferences(*n, 0);
    n->prepare(false);
  }
  long cold_iterations = 0, warm_iterations = 0, allocations = 0;
  int constrained = 0;
  for (int k = 0; k < 60; ++k) {
    const Command a = cold.feedback(z, 1.5);
    Command b;
    {
      test::AllocationCounter counter;
      b = warm.feedback(z, 1.5);
      allocations += counter.stop();
    }
    ASSERT_EQ(cold.stats().qp_status, ocp::QpStatus::kOptimal) << k;
    ASSERT_EQ(warm.stats().qp_status, ocp::QpStatus::kOptimal) << k;
    EXPECT_EQ(cold.stats().active_constraints, warm.stats().active_constraints) << k;
    EXPECT_NEAR(a.u1_mps, b.u1_mps, 1e-9) << k;
    EXPECT_NEAR(a.u2_radps, b.u2_radps, 1e-9) << k;
    for (int i = 0; i < cold.horizon(); ++i) {
      EXPECT_LT((cold.controls()[i] - warm.controls()[i]).cwiseAbs().maxCoeff(), 1e-9) << k;
    }
    if (cold.stats().active_constraints >= 3) {
      ++constrained;
      cold_iterations += cold.stats().qp_iterations;
      warm_iterations += warm.stats().qp_iterations;
    }
    z = F.integrate(z, ControlVec(a.u1_mps, a.u2_radps));
    straightReferences(cold, 0.2 * (k + 1));
    straightReferences(warm, 0.2 * (k + 1));
    cold.prepare(true);
    test::AllocationCounter counter;
    warm.prepare(true);
    allocations += counter.stop();
  }
  RecordProperty("cold_iterations", std::to_string(cold_iterations));
  RecordProperty("warm_iterations", std::to_string(warm_iterations));
  EXPECT_GT(constrained, 5) << "the far start must hold several bounds for a while";
  EXPECT_LT(2 * warm_iterations, cold_iterations)
      << "cold " << cold_iterations << ", warm " << warm_iterations << " iterations";
  EXPECT_EQ(allocations, 0);
}

TEST(Nmpc, FailedSampleAppliesTheShiftedPlanAndRepeatedFailuresStopSafely) {
  const KinematicModel model;
  NmpcOptions o;
  Nmpc nmpc(model, o);
  AugVec z0 = augment(StateVec(0, 0.5, 0, 0), ParamVec::Ones());
  nmpc.initialize(z0, 1.5);
  straightReferences(nmpc, 0);
  nmpc.prepare(false);
  nmpc.feedback(z0, 1.5);
  const ControlVec planned_next = nmpc.controls()[1];
  straightReferences(nmpc, 0.2);
  nmpc.prepare(true);
  AugVec bad = z0;
  bad(Ix::beta) = std::numeric_limits<double>::quiet_NaN();
  const Command c = nmpc.feedback(bad, 1.5);
  EXPECT_TRUE(nmpc.stats().fallback);
  EXPECT_EQ(nmpc.stats().qp_status, ocp::QpStatus::kNonFinite);
  EXPECT_DOUBLE_EQ(c.u1_mps, planned_next(Ix::u1));
  EXPECT_DOUBLE_EQ(c.u2_radps, planned_next(Ix::u2));
  EXPECT_FALSE(c.brake);
  // Every sample, failed and stopped ones included, reports the steering angles of the plan it
  // leaves (the shifted previous one).
  auto planDelta = [&] {
    double d = 0.0;
    for (int i = 1; i <= nmpc.horizon(); ++i)
      d = std::max(d, std::abs(nmpc.states()[i](Ix::delta)));
    return d;
  };
  EXPECT_EQ(nmpc.stats().plan_max_abs_delta_rad, planDelta());
  Command last;
  for (int k = 2; k <= o.max_failures; ++k) {
    straightReferences(nmpc, 0.2 * k);
    nmpc.prepare(true);
    last = nmpc.feedback(bad, 1.5);
    ASSERT_TRUE(std::isfinite(last.u1_mps) && std::isfinite(last.u2_radps));
    EXPECT_EQ(nmpc.stats().plan_max_abs_delta_rad, planDelta()) << k;
  }
  EXPECT_TRUE(nmpc.stats().safe_stop);
  EXPECT_TRUE(last.brake);
  EXPECT_EQ(last.u1_mps, 0.0);
  // A safe stop is final: even a good estimate now keeps the tractor stopped.
  nmpc.prepare(true);
  EXPECT_TRUE(nmpc.feedback(z0, 1.5).brake);
  EXPECT_EQ(nmpc.stats().plan_max_abs_delta_rad, planDelta());
}

TEST(Nmpc, ASecondFeedbackWithoutAPreparationStartsFromTheFirstOnesExpandedPlan) {
  // A caller may repeat the feedback phase within a sample (the Python Simulation's feedback()
  // and then step() without a command). The second one must start from the plan the first one
  // left, expanded, as it does when its states are read in between.
  const KinematicModel model;
  const NmpcOptions o;
  Nmpc repeated(model, o), read(model, o);
  AugVec z = augment(StateVec(0, 2.0, 0.5, 0), ParamVec(0.9, 0.8));
  for (Nmpc* n : {&repeated, &read}) {
    n->initialize(z, 1.5);
    straightReferences(*n, 0);
    n->prepare(false);
  }
  const AugVec z_later = augment(StateVec(0.05, 1.98, 0.49, 0.01), ParamVec(0.9, 0.8));
  repeated.feedback(z, 1.5);
  read.feedback(z, 1.5);
  (void)read.states();  // applies the first expansion now
  const Command a = repeated.feedback(z_later, 1.5);
  const Command b = read.feedback(z_later, 1.5);
  EXPECT_EQ(a.u1_mps, b.u1_mps);
  EXPECT_EQ(a.u2_radps, b.u2_radps);
  EXPECT_EQ(repeated.stats().plan_max_abs_delta_rad, read.stats().plan_max_abs_delta_rad);
  for (Nmpc* n : {&repeated, &read}) {
    straightReferences(*n, 0.2);
    n->prepare(true);
  }
  const Command a2 = repeated.feedback(z_later, 1.5);
  const Command b2 = read.feedback(z_later, 1.5);
  EXPECT_EQ(a2.u1_mps, b2.u1_mps);
  EXPECT_EQ(a2.u2_radps, b2.u2_radps);
  for (int i = 0; i <= o.horizon; ++i) {
    for (int r = 0; r < kNz; ++r) ASSERT_EQ(repeated.states()[i](r), read.states()[i](r)) << i;
  }
}

TEST(Nmpc, HeadlandTurnQpsSatisfyTheirOptimalityConditions) {
  // QPs harvested from the closed loop in the paper pattern's headland turns: the solver's
  // (x, y) must satisfy the KKT conditions to 1e-8 relative to the problem's scale (qp_kkt.h).
  const Reference ref = Reference::paperPattern();
  const KinematicModel model;
  NmpcController ctrl(model, NmpcOptions{}, ref, false);
  KinematicPlantOptions po;
  po.kappa = 0.9;
  po.mu = 0.8;
  po.sensors.noise = false;
  const Eigen::Vector3d s = ref.startPose(2.0, 20 * kDeg);
  KinematicPlant plant(po, StateVec(s(0), s(1), s(2), 0), 1);
  int harvested = 0;
  double worst = 0.0;
  for (int k = 0; k * 0.2 < ref.duration_s(); ++k) {
    plant.sample();
    const Truth t = plant.truth();
    Estimate e;
    e.x = t.x;
    e.p = ParamVec(t.kappa, t.mu);
    e.u1_hat_mps = t.u1_mps;
    const Command c = ctrl.feedback(e, 0.2 * k);
    ASSERT_FALSE(ctrl.health().fallback) << "sample " << k;
    if (ref.at(0.2 * k).segment == Segment::kHeadland) {
      const NmpcQp& q = ctrl.nmpc().lastQp();
      const auto& solver = ctrl.nmpc().qpSolver();
      const ocp::KktResiduals r =
          ocp::kktResiduals(q.H, q.g, q.lb, q.ub, q.A, q.lbA, q.ubA, solver.x(), solver.y_bounds(),
                            solver.y_general());
      worst = std::max(worst, r.max());
      ++harvested;
    }
    ctrl.prepare(0.2 * (k + 1));
    plant.actuate(c);
    for (int i = 0; i < 200; ++i) plant.step(1e-3);
  }
  EXPECT_GT(harvested, 100);
  EXPECT_LT(worst, 1e-8);
  RecordProperty("worst_kkt_residual", std::to_string(worst));
}

}  // namespace
}  // namespace ft
