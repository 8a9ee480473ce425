#include "controller/wheel_lag_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "controller/nmpc.h"
#include "engine/ocp/rk4_sensitivity.h"
#include "tests/support/counting_allocator.h"
#include "vehicle/kinematic_model.h"

namespace ft {
namespace {

using LagIntegrator = ocp::Rk4Sensitivity<WheelLagModel>;
using Vz = WheelLagModel::Vz;

Vz sampleState() {
  Vz z;
  z << 1.0, -2.0, 0.7, 0.3, 1.2, 0.9, 0.8;
  return z;
}

// The structured sensitivity product is J_f_z S + [0 J_f_u]: the RK4 map's A and B agree with
// central differences of the map itself in every entry, with either trigonometry.
class WheelLagTrig : public ::testing::TestWithParam<bool> {};

TEST_P(WheelLagTrig, TheSensitivitiesAreThoseOfTheDiscreteMap) {
  const WheelLagModel model = withPolynomialTrig(WheelLagModel(1.4, 0.6), GetParam());
  const LagIntegrator F(model, 0.2, 2);
  const Vz z = sampleState();
  const ControlVec u(1.6, 0.2);
  Vz z_next;
  Eigen::Matrix<double, 7, 7> A;
  Eigen::Matrix<double, 7, 2> B;
  F.integrate(z, u, z_next, A, B);
  EXPECT_LT((z_next - F.integrate(z, u)).norm(), 1e-14);
  // Column c of [A B] against the central difference of F in (z, u) entry c.
  Eigen::Matrix<double, 7, 9> AB;
  AB << A, B;
  constexpr double h = 1e-6;
  for (int c = 0; c < 9; ++c) {
    Eigen::Matrix<double, 9, 1> step = Eigen::Matrix<double, 9, 1>::Zero();
    step(c) = h;
    auto at = [&](double sign) {
      return F.integrate(z + sign * step.head<7>(), u + sign * step.tail<2>());
    };
    const Vz d = (at(1.0) - at(-1.0)) / (2 * h);
    for (int r = 0; r < 7; ++r)
      EXPECT_NEAR(AB(r, c), d(r), 1e-7) << "[A B](" << r << ", " << c << ")";
  }
  // The wheel speed reaches toward the command by 1 - exp(-Ts / tau) (RK4's error aside).
  const double a = std::exp(-0.2 / 0.6);
  EXPECT_NEAR(z_next(LagIx::v), u(Ix::u1) + (z(LagIx::v) - u(Ix::u1)) * a, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(LibraryAndPolynomials, WheelLagTrig, ::testing::Bool());

// The polynomials' motion is the library's to rounding, and it is not the library's bits: the
// option switches the trigonometry, not only a flag.
TEST(WheelLagModel, ThePolynomialTrigonometryGivesTheLibrarysMotionToRounding) {
  const WheelLagModel library(1.4, 0.6);
  const WheelLagModel poly = withPolynomialTrig(library, true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> heading(-40.0, 40.0), steer(-0.6, 0.6);
  int differing = 0;
  for (int k = 0; k < 2000; ++k) {
    Vz z = sampleState();
    z(Ix::beta) = heading(rng);
    z(Ix::delta) = steer(rng);
    const ControlVec u(1.6, 0.2);
    const Vz a = library.f(z, u), b = poly.f(z, u);
    for (int r = 0; r < 7; ++r) {
      EXPECT_NEAR(a(r), b(r),
                  8 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(a(r))))
          << "row " << r << ", beta " << z(Ix::beta);
    }
    differing += a != b;
  }
  EXPECT_GT(differing, 0);
}

// With a lag far below the sample period the delivered wheel speed is the command, and the
// motion is Eq. 1's.
TEST(WheelLagModel, AShortLagGivesTheMotionOfTheKinematicModel) {
  const WheelLagModel lag(1.4, 1e-3);
  const KinematicModel paper(1.4, 0.4);
  // 200 steps: the lag's stiff mode needs h well below tau for RK4.
  const LagIntegrator F(lag, 0.2, 200);
  const ocp::Rk4Sensitivity<KinematicModel> G(paper, 0.2, 200);
  Vz z = sampleState();
  AugVec y = augment(z.head<kNx>(), z.tail<kNp>());
  const ControlVec u(1.6, -0.1);
  for (int k = 0; k < 5; ++k) {
    z = F.integrate(z, u);
    y = G.integrate(y, u);
  }
  EXPECT_NEAR(z(LagIx::v), u(Ix::u1), 1e-12);
  for (int r = 0; r < kNx; ++r) EXPECT_NEAR(z(r), y(r), 2e-3) << r;
  EXPECT_GT((z.head<kNx>() - y.head<kNx>()).norm(), 0.0);  // the first millisecond's lag shows
}

// The observer's prediction is the lag's exact response, so readings of the interval means of
// a lag plant bring it to the plant's wheel speed whatever the gain (from the first reading,
// which is a mean taken as the end value, the error shrinks geometrically); noisy readings give
// an estimate closer to the plant than the readings are.
TEST(WheelSpeedObserver, ExactReadingsGiveThePlantsSpeedAndNoisyOnesAreSmoothed) {
  const double tau = 0.6, Ts = 0.2, a = std::exp(-Ts / tau);
  const double mean_factor = tau * (1.0 - a) / Ts;
  for (const double gain : {1.0, 0.3}) {
    WheelSpeedObserver exact(tau, Ts, gain), noisy(tau, Ts, gain);
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.1);
    double v = 0.0;
    double sq_est = 0.0, sq_raw = 0.0;
    int n = 0;
    for (int k = 0; k < 400; ++k) {
      const double c = 1.5 + 0.4 * std::sin(0.3 * k);
      exact.commanded(c);
      noisy.commanded(c);
      const double mean = c + (v - c) * mean_factor;
      v = c + (v - c) * a;
      const double y = mean + noise(rng);
      const double est_exact = exact.update(mean);
      const double est = noisy.update(y);
      if (k == 0) {
        EXPECT_GT(std::abs(est_exact - v), 0.1);
      }
      if (k >= 40) {
        EXPECT_NEAR(est_exact, v, 1e-12) << "gain " << gain << ", k " << k;
      }
      if (k >= 20) {
        sq_est += (est - v) * (est - v);
        sq_raw += (y - v) * (y - v);
        ++n;
      }
    }
    if (gain < 1.0) {
      EXPECT_LT(std::sqrt(sq_est / n), 0.6 * std::sqrt(sq_raw / n)) << gain;
    }
  }
  // Without a command before it a reading is taken as it is.
  WheelSpeedObserver o(tau, Ts, 0.3);
  EXPECT_EQ(o.update(1.1), 1.1);
  EXPECT_EQ(o.update(0.7), 0.7);
  o.commanded(1.0);
  EXPECT_NE(o.update(0.7), 0.7);
  o.reset();
  o.commanded(1.0);
  EXPECT_EQ(o.update(0.4), 0.4);
}

// The NMPC on the lag model: from a start below the reference's speed it commands more than the
// NMPC on Eq. 1 from the same start (it knows the drive is slow), catches up with the reference
// on a lag plant and, as on Eq. 1, allocates nothing in either phase.
TEST(WheelLagNmpc, CommandsMoreThanEq1sNmpcFromASlowStartAndAllocatesNothing) {
  const WheelLagModel model(1.4, 0.6);
  std::unique_ptr<WheelLagNmpc> owned;
  {
    test::AllocationCounter counter;
    owned = std::make_unique<WheelLagNmpc>(model, NmpcOptions{});
    ASSERT_GT(counter.stop(), 0);
  }
  WheelLagNmpc& nmpc = *owned;
  const LagIntegrator F(model, 0.2, 1);
  auto refs = [&](double t) {
    for (int i = 0; i <= nmpc.horizon(); ++i) {
      nmpc.references()(0, i) = 1.5 * (t + i * 0.2);
      nmpc.references()(1, i) = 0.0;
    }
  };
  Vz z0;
  z0 << 0.0, 0.0, 0.0, 0.0, 0.5, 1.0, 1.0;  // at the reference's start, 1 m/s slow
  nmpc.initialize(z0, 1.5);
  refs(0);
  nmpc.prepare(false);
  const Command first = nmpc.feedback(z0, 0.5);
  EXPECT_EQ(nmpc.stats().qp_status, ocp::QpStatus::kOptimal);
  Nmpc paper(KinematicModel(1.4, 0.4), NmpcOptions{});
  const AugVec y0 = augment(z0.head<kNx>(), z0.tail<kNp>());
  paper.initialize(y0, 1.5);
  for (int i = 0; i <= paper.horizon(); ++i) paper.references().col(i) = nmpc.references().col(i);
  paper.prepare(false);
  const Command paper_first = paper.feedback(y0, 0.5);
  EXPECT_GT(first.u1_mps, paper_first.u1_mps + 0.1);
  long worst = 0;
  for (int k = 1; k < 30; ++k) {
    z0 = F.integrate(z0, nmpc.controls()[0]);
    refs(0.2 * k);
    test::AllocationCounter counter;
    nmpc.prepare(true);
    nmpc.feedback(z0, z0(LagIx::v));
    worst = std::max(worst, counter.stop());
  }
  EXPECT_EQ(worst, 0);
  EXPECT_LT(std::abs(z0(Ix::x) - 1.5 * 29 * 0.2), 0.1);  // caught up with the reference
  EXPECT_NEAR(z0(LagIx::v), 1.5, 0.1);
}

}  // namespace
}  // namespace ft
