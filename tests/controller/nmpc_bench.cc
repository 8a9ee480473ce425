// Google Benchmark of the NMPC's phases and their parts, on the paper's problem (N = 15) in a
// headland-like state. Compare ratios within one run: the machines are shared and noisy.
#include <benchmark/benchmark.h>

#include <chrono>

#include "controller/nmpc.h"
#include "engine/ocp/riccati.h"

namespace ft {
namespace {

constexpr double kDeg = M_PI / 180.0;

void setArcReferences(Nmpc& n, double t0) {
  const double R = 5.0, v = 1.5;
  for (int i = 0; i <= n.horizon(); ++i) {
    const double a = v * (t0 + 0.2 * i) / R;
    n.references()(0, i) = R * std::sin(a);
    n.references()(1, i) = R * (1 - std::cos(a));
  }
}

struct Loop {
  KinematicModel model;
  Nmpc nmpc{model, NmpcOptions{}};
  Nmpc::Integrator F{model, 0.2, 1};
  AugVec z = augment(StateVec(0, 0.1, 0.05, 10 * kDeg), ParamVec(0.9, 0.8));
  double t = 0;
  Loop() {
    nmpc.initialize(z, 1.5);
    setArcReferences(nmpc, t);
    nmpc.prepare(false);
    for (int k = 0; k < 20; ++k) step();
  }
  Command step() {
    const Command c = nmpc.feedback(z, 1.5);
    z = F.integrate(z, ControlVec(c.u1_mps, c.u2_radps));
    t += 0.2;
    setArcReferences(nmpc, t);
    nmpc.prepare(true);
    return c;
  }
};

// Each iteration is one closed-loop sample; only the phase named is timed (manual time), so
// the solver always sees a fresh, realistic problem.
template <bool kFeedback>
void BM_NmpcPhase(benchmark::State& st) {
  Loop l;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    const Command c = l.nmpc.feedback(l.z, 1.5);
    const auto t1 = std::chrono::steady_clock::now();
    l.z = l.F.integrate(l.z, ControlVec(c.u1_mps, c.u2_radps));
    l.t += 0.2;
    setArcReferences(l.nmpc, l.t);
    const auto t2 = std::chrono::steady_clock::now();
    l.nmpc.prepare(true);
    const auto t3 = std::chrono::steady_clock::now();
    st.SetIterationTime(std::chrono::duration<double>(kFeedback ? t1 - t0 : t3 - t2).count());
    if (l.t > 6.0) {  // keep the problem in the turn: restart the arc
      l = Loop();
    }
  }
}
BENCHMARK_TEMPLATE(BM_NmpcPhase, false)->Name("BM_NmpcPreparation")->UseManualTime();
BENCHMARK_TEMPLATE(BM_NmpcPhase, true)->Name("BM_NmpcFeedback")->UseManualTime();

void BM_Rk4WithSensitivities15Intervals(benchmark::State& st) {
  const KinematicModel model;
  const Nmpc::Integrator F(model, 0.2, 1);
  AugVec z = augment(StateVec(0, 0.1, 0.05, 10 * kDeg), ParamVec(0.9, 0.8)), zn;
  MatZZ A;
  MatZU B;
  for (auto _ : st) {
    for (int i = 0; i < 15; ++i) {
      F.integrate(z, ControlVec(1.5, 0.1), zn, A, B);
      benchmark::DoNotOptimize(A);
    }
  }
}
BENCHMARK(BM_Rk4WithSensitivities15Intervals);

// The same 15 intervals as one run (Rk4Sensitivity::integrateIntervals): on the model's AVX2
// path, four intervals in the lanes of a register.
// Arg 1: with engine/poly_trig.h's polynomials (KinematicModel::setPolynomialTrig).
void BM_Rk4WithSensitivities15IntervalsAtOnce(benchmark::State& st) {
  KinematicModel model;
  model.setPolynomialTrig(st.range(0) != 0);
  const Nmpc::Integrator F(model, 0.2, 1);
  std::vector<AugVec> z(15), zn(15);
  std::vector<ControlVec> u(15);
  std::vector<MatZZ> A(15);
  std::vector<MatZU> B(15);
  for (int i = 0; i < 15; ++i) {
    z[i] = augment(StateVec(0, 0.1, 0.05, 10 * kDeg), ParamVec(0.9, 0.8));
    u[i] = ControlVec(1.5, 0.1);
  }
  for (auto _ : st) {
    F.integrateIntervals(z.data(), u.data(), 15, zn.data(), A.data(), B.data());
    benchmark::DoNotOptimize(A.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Rk4WithSensitivities15IntervalsAtOnce)->Arg(0)->Arg(1);

using Cond15 = ocp::Condensing<kNz, kNu, 2>;

/// The NMPC's problem (N = 15): RK4 linearizations along a turn, its two position rows per node
/// (the last node's weighted by the terminal weight) and its input rows.
void linearizeTurn(Cond15& cond) {
  const KinematicModel model;
  const Nmpc::Integrator F(model, 0.2, 1);
  AugVec z = augment(StateVec(0, 0.1, 0.05, 10 * kDeg), ParamVec(0.9, 0.8)), zn;
  for (int i = 0; i <= 15; ++i) {
    cond.Rz(i).setZero();
    cond.Rz(i)(0, Ix::x) = cond.Rz(i)(1, Ix::y) = i == 15 ? std::sqrt(10.0) : 1.0;
    cond.r0(i).setConstant(0.1 * i);
    if (i == 15) break;
    F.integrate(z, ControlVec(1.5, 0.1), zn, cond.A(i), cond.B(i));
    cond.c(i).setConstant(1e-3);
    cond.Ru(i) = Eigen::Vector2d(std::sqrt(5.0), std::sqrt(5.0)).asDiagonal();
    cond.q0(i).setConstant(0.01);
    z = zn;
  }
}

// The condensing alone (N = 15, the NMPC's two position rows per node), on RK4 linearizations
// along a turn; with the fixed initial state (H for the inputs only) as the NMPC condenses.
template <bool kFixedInitialState>
void BM_Condense15(benchmark::State& st) {
  Cond15 cond(15);
  linearizeTurn(cond);
  for (auto _ : st) {
    cond.condense(kFixedInitialState);
    benchmark::DoNotOptimize(cond.H().data());
  }
}
BENCHMARK_TEMPLATE(BM_Condense15, false)->Name("BM_Condense15");
BENCHMARK_TEMPLATE(BM_Condense15, true)->Name("BM_Condense15FixedInitialState");

void BM_QpFactorize31(benchmark::State& st) {
  Loop l;
  ocp::DenseQpSolver qp(31, 30);
  for (auto _ : st) benchmark::DoNotOptimize(qp.factorize(l.nmpc.lastQp().H));
}
BENCHMARK(BM_QpFactorize31);

// The two routes to the unconstrained step, on the same linearization: the dense one, the NMPC's
// preparation by default (condense with the initial state fixed, then the inputs' H = L L' and
// J0 = L^{-T} of the dual active-set QP), and the backward Riccati recursion
// (engine/ocp/riccati.h; NmpcOptions::riccati_step), whose forward rollout is the feedback's.
void BM_DenseCondenseAndFactorize15(benchmark::State& st) {
  Cond15 cond(15);
  linearizeTurn(cond);
  ocp::DenseQpSolver qp(30, 30);
  for (auto _ : st) {
    cond.condense(true);
    benchmark::DoNotOptimize(qp.factorize(cond.H().bottomRightCorner(30, 30)));
  }
}
BENCHMARK(BM_DenseCondenseAndFactorize15);

void BM_RiccatiFactorize15(benchmark::State& st) {
  Cond15 cond(15);
  linearizeTurn(cond);
  ocp::RiccatiRecursion<kNz, kNu, 2> ric(15);
  for (auto _ : st) benchmark::DoNotOptimize(ric.factorize(cond));
}
BENCHMARK(BM_RiccatiFactorize15);

void BM_RiccatiSolve15(benchmark::State& st) {
  Cond15 cond(15);
  linearizeTurn(cond);
  ocp::RiccatiRecursion<kNz, kNu, 2> ric(15);
  ric.factorize(cond);
  Eigen::Matrix<double, 30, 1> du;
  const AugVec dz0 = AugVec::Constant(0.01);
  for (auto _ : st) {
    ric.solve(cond, dz0, du);
    benchmark::DoNotOptimize(du.data());
  }
}
BENCHMARK(BM_RiccatiSolve15);

}  // namespace
}  // namespace ft

BENCHMARK_MAIN();
