#include "engine/ocp/rk4_sensitivity.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine/ocp/dispatched_kernels.h"
#include "engine/random.h"
#include "vehicle/kinematic_model.h"

namespace ft {
namespace {

using Integrator = ocp::Rk4Sensitivity<KinematicModel>;
constexpr double kTs = 0.2;

TEST(Rk4Sensitivity, SensitivitiesMatchCentralDifferencesOfTheDiscreteMap) {
  RandomStream r(21, "rk4");
  for (const bool polynomial : {false, true}) {
    KinematicModel m(1.4, 0.4);
    m.setPolynomialTrig(polynomial);
    for (int steps : {1, 3}) {
      const Integrator F(m, kTs, steps);
      for (int trial = 0; trial < 100; ++trial) {
        AugVec z;
        z << r.uniform(-5, 5), r.uniform(-5, 5), r.uniform(-3, 3), r.uniform(-0.6, 0.6),
            r.uniform(0.4, 1), r.uniform(0.4, 1);
        const ControlVec u(r.uniform(0, 3), r.uniform(-0.6, 0.6));
        AugVec zn;
        MatZZ A;
        MatZU B;
        F.integrate(z, u, zn, A, B);
        EXPECT_LT((zn - F.integrate(z, u)).norm(), 1e-14);
        const double h = 1e-6;
        for (int j = 0; j < kNz; ++j) {
          AugVec dz = AugVec::Zero();
          dz(j) = h;
          const AugVec fd = (F.integrate(z + dz, u) - F.integrate(z - dz, u)) / (2 * h);
          EXPECT_LT((fd - A.col(j)).norm(), 1e-8) << "steps " << steps << " column " << j;
        }
        for (int j = 0; j < kNu; ++j) {
          ControlVec du = ControlVec::Zero();
          du(j) = h;
          const AugVec fd = (F.integrate(z, u + du) - F.integrate(z, u - du)) / (2 * h);
          EXPECT_LT((fd - B.col(j)).norm(), 1e-8) << "steps " << steps << " column " << j;
        }
      }
    }
  }
}

// A state and a control from the whole range the solvers see.
void randomInterval(RandomStream& r, AugVec& z, ControlVec& u) {
  z << r.uniform(-50, 50), r.uniform(-50, 50), r.uniform(-7, 7), r.uniform(-0.6, 0.6),
      r.uniform(0.02, 1.2), r.uniform(0.3, 1.2);
  u = ControlVec(r.uniform(-1, 3), r.uniform(-0.6, 0.6));
}

// z_next, A and B of an interval equal to the generic loop's to the last bit.
void expectGenericBits(const Integrator& generic, const AugVec& z, const ControlVec& u,
                       const AugVec& zn, const MatZZ& A, const MatZU& B, const std::string& where) {
  AugVec zg;
  MatZZ Ag;
  MatZU Bg;
  generic.integrate(z, u, zg, Ag, Bg);
  for (int i = 0; i < kNz; ++i) {
    EXPECT_EQ(zn(i), zg(i)) << where << ", z(" << i << ")";
    for (int j = 0; j < kNz; ++j)
      EXPECT_EQ(A(i, j), Ag(i, j)) << where << ", A(" << i << ", " << j << ")";
    for (int j = 0; j < kNu; ++j)
      EXPECT_EQ(B(i, j), Bg(i, j)) << where << ", B(" << i << ", " << j << ")";
  }
}

// check(wide, generic, where) for the AVX2 path and the generic loop of the same integrator,
// with either trigonometry, for one and several steps and an interval of another length.
template <class Check>
void forEachAvx2AndGenericPair(Check check) {
  for (const bool polynomial : {false, true}) {
    KinematicModel m(1.4, 0.4);
    m.setPolynomialTrig(polynomial);
    for (const int steps : {1, 2, 5}) {
      for (const double dt : {kTs, 0.05}) {
        const Integrator wide(m, dt, steps);
        Integrator generic(m, dt, steps);
        generic.setAvx2Kernels(false);
        check(wide, generic,
              "polynomial " + std::to_string(polynomial) + ", steps " + std::to_string(steps) +
                  ", dt " + std::to_string(dt));
      }
    }
  }
}

TEST(Rk4Sensitivity, TheKinematicModelsAvx2IntervalGivesTheGenericLoopsBits) {
  // The AVX2 interval of the kinematic model against the generic RK4 loop with
  // fWithSensitivity, with either trigonometry.
  if (!ocp::kernels::avx2Available()) GTEST_SKIP() << "no AVX2 path on this CPU or build";
  RandomStream r(23, "rk4/avx2");
  forEachAvx2AndGenericPair(
      [&](const Integrator& wide, const Integrator& generic, const std::string& where) {
        for (int trial = 0; trial < 50; ++trial) {
          AugVec z, zn;
          ControlVec u;
          MatZZ A;
          MatZU B;
          randomInterval(r, z, u);
          wide.integrate(z, u, zn, A, B);
          expectGenericBits(generic, z, u, zn, A, B, where);
        }
      });
}

TEST(Rk4Sensitivity, TheKinematicModelsRunOfIntervalsGivesEachIntervalsGenericBits) {
  // integrateIntervals, four intervals in a register's lanes on the AVX2 path, against the
  // generic loop interval by interval, for runs of 1 to 9 intervals (whole and partial groups of
  // four), with the library's trigonometry and with the polynomials (engine/poly_trig.h).
  if (!ocp::kernels::avx2Available()) GTEST_SKIP() << "no AVX2 path on this CPU or build";
  RandomStream r(24, "rk4/intervals");
  forEachAvx2AndGenericPair([&](const Integrator& wide, const Integrator& generic,
                                const std::string& where) {
    for (int n = 1; n <= 9; ++n) {
      std::vector<AugVec> z(n), zn(n);
      std::vector<ControlVec> u(n);
      std::vector<MatZZ> A(n);
      std::vector<MatZU> B(n);
      for (int i = 0; i < n; ++i) randomInterval(r, z[i], u[i]);
      wide.integrateIntervals(z.data(), u.data(), n, zn.data(), A.data(), B.data());
      for (int i = 0; i < n; ++i) {
        expectGenericBits(generic, z[i], u[i], zn[i], A[i], B[i],
                          where + ", n " + std::to_string(n) + ", interval " + std::to_string(i));
      }
    }
  });
}

TEST(Rk4Sensitivity, OneStepPerIntervalIsWithinMicrometresOfAFineIntegration) {
  // One RK4 step per 0.2 s interval (docs/design.md, section 3) is accurate to about 1e-6 m here.
  // Checked over the paper's operating range: 1.5 m/s, up to the 35 deg/s and 35 deg bounds.
  const KinematicModel m(1.4, 0.4);
  const Integrator coarse(m, kTs, 1), fine(m, kTs, 1000);
  RandomStream r(22, "accuracy");
  double worst_pos = 0.0, worst_heading = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    AugVec z;
    z << 0, 0, r.uniform(-3, 3), r.uniform(-0.61, 0.61), r.uniform(0.6, 1), r.uniform(0.6, 1);
    const ControlVec u(r.uniform(0, 1.5), r.uniform(-0.61, 0.61));
    const AugVec d = coarse.integrate(z, u) - fine.integrate(z, u);
    worst_pos = std::max(worst_pos, d.head<2>().norm());
    worst_heading = std::max(worst_heading, std::abs(d(Ix::beta)));
  }
  RecordProperty("worst_position_error_m", std::to_string(worst_pos));
  EXPECT_LT(worst_pos, 5e-6);
  EXPECT_LT(worst_heading, 1e-5);
}

TEST(Rk4Sensitivity, ConstantCurvatureArcIsExactToIntegrationOrder) {
  // delta fixed (u2 = 0): a circle of radius l / tan(mu delta) traversed at kappa u1.
  const KinematicModel m(1.4, 0.4);
  const Integrator F(m, kTs, 1);
  const double delta = 0.3, kappa = 0.9, mu = 0.8, u1 = 1.5;
  AugVec z = augment(StateVec(0, 0, 0, delta), ParamVec(kappa, mu));
  const double R = 1.4 / std::tan(mu * delta);
  for (int k = 0; k < 50; ++k) z = F.integrate(z, ControlVec(u1, 0.0));
  const double heading = kappa * u1 * 50 * kTs / R;
  EXPECT_NEAR(z(Ix::beta), heading, 1e-12);
  EXPECT_NEAR(z(Ix::x), R * std::sin(heading), 1e-4);
  EXPECT_NEAR(z(Ix::y), R * (1 - std::cos(heading)), 1e-4);
}

}  // namespace
}  // namespace ft
