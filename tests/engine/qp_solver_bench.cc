// Timings of DenseQpSolver on NMPC- and MHE-shaped problems (docs/design.md, section 6): the
// feedback phase (solve) for a given number of constraints active at the solution, and the
// preparation phase (factorize). Besides Google Benchmark's mean per iteration, every call is timed
// on its own and the median of those is reported as call_median_ns.

#include "engine/ocp/qp_solver.h"

#include "engine/random.h"
#include "tests/engine/qp_test_problems.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <vector>

namespace ft::ocp {
namespace {

constexpr std::uint64_t kSeed = 20130601;

testing::QpProblem nmpcProblem(int active) {
  RandomStream rng(kSeed, "bench/nmpc");
  return testing::makeNmpcLikeProblem(rng, active / 2, active - active / 2);
}

testing::QpProblem mheProblem(int active) {
  RandomStream rng(kSeed, "bench/mhe");
  return testing::makeMheLikeProblem(rng, active);
}

/// Median of the individually timed calls: robust against the preemption and co-tenants that
/// inflate the mean on a shared machine.
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

template <typename Call>
void timedLoop(benchmark::State& state, Call&& call) {
  using Clock = std::chrono::steady_clock;
  constexpr std::size_t kMaxSamples = 1 << 20;
  std::vector<double> samples;
  samples.reserve(kMaxSamples);
  for (auto _ : state) {
    const auto t0 = Clock::now();
    call();
    const auto t1 = Clock::now();
    if (samples.size() < kMaxSamples) {
      samples.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    }
  }
  state.counters["call_median_ns"] = median(std::move(samples));
}

QpOptions options(bool defer_inverse) {
  QpOptions o;
  o.defer_inverse = defer_inverse;
  return o;
}

void solveLoop(benchmark::State& state, const testing::QpProblem& p, bool defer_inverse = false) {
  DenseQpSolver solver(p.n(), p.m(), options(defer_inverse));
  if (solver.factorize(p.H) != QpStatus::kOptimal) std::abort();
  timedLoop(state, [&] {
    const QpStatus status = solver.solve(p.g, p.lb, p.ub, p.A, p.lbA, p.ubA);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(solver.x().data());
  });
  if (solver.stats().status != QpStatus::kOptimal) std::abort();
  state.counters["iterations"] = solver.stats().iterations;
  state.counters["active"] = solver.stats().active_constraints;
}

void factorizeLoop(benchmark::State& state, const testing::QpProblem& p,
                   bool defer_inverse = false) {
  DenseQpSolver solver(p.n(), p.m(), options(defer_inverse));
  timedLoop(state, [&] {
    const QpStatus status = solver.factorize(p.H);
    benchmark::DoNotOptimize(status);
  });
}

void BM_NmpcSolve(benchmark::State& state) {
  solveLoop(state, nmpcProblem(static_cast<int>(state.range(0))));
}
void BM_MheSolve(benchmark::State& state) {
  solveLoop(state, mheProblem(static_cast<int>(state.range(0))));
}
void BM_NmpcFactorize(benchmark::State& state) { factorizeLoop(state, nmpcProblem(0)); }
void BM_MheFactorize(benchmark::State& state) { factorizeLoop(state, mheProblem(0)); }
// defer_inverse: the Cholesky factor alone, and the unconstrained solve by triangular solves.
void BM_MheFactorizeDeferred(benchmark::State& state) {
  factorizeLoop(state, mheProblem(0), true);
}
void BM_MheSolveDeferred(benchmark::State& state) { solveLoop(state, mheProblem(0), true); }

BENCHMARK(BM_NmpcSolve)->ArgName("active")->Arg(0)->Arg(2)->Arg(4)->Arg(8);
BENCHMARK(BM_MheSolve)->ArgName("active")->Arg(0)->Arg(4)->Arg(8);
BENCHMARK(BM_NmpcFactorize);
BENCHMARK(BM_MheFactorize);
BENCHMARK(BM_MheFactorizeDeferred);
BENCHMARK(BM_MheSolveDeferred);

}  // namespace
}  // namespace ft::ocp

BENCHMARK_MAIN();
