// Google Benchmark of the MHE's two phases on realistic windows: the kinematic plant with the
// paper's noise along field-like turns (recorded once), replayed sample by sample. Each benchmark
// iteration is one sample; only the phase named is timed (manual timing), and the p50 / p99 of
// the per-sample times are reported as counters [us].

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "estimator/mhe_estimator.h"
#include "tests/estimator/estimator_test_util.h"

namespace ft {
namespace {

struct Recorded {
  std::vector<Measurement> y;
  std::vector<Command> cmd;
};

const Recorded& recording() {
  static const Recorded rec = [] {
    Recorded r;
    KinematicPlantOptions plant;
    plant.kappa = 0.9;
    plant.mu = 0.8;
    KinematicPlant p(plant, StateVec(0, 0, 0.3, 0), 42);
    for (int k = 0; k < 1500; ++k) {
      r.y.push_back(p.sample());
      r.cmd.push_back(test::patternCommand(test::turns, k * test::kTs, 1.5));
      p.actuate(r.cmd.back());
      for (int i = 0; i < 200; ++i) p.step(1e-3);
    }
    return r;
  }();
  return rec;
}

enum class Phase { kEstimation, kPreparation };

void run(benchmark::State& state, Phase phase) {
  using Clock = std::chrono::steady_clock;
  const Recorded& rec = recording();
  const KinematicModel model;
  constexpr int kWarmup = 20;  // the window is full after the start-up
  std::unique_ptr<MheEstimator> est;
  std::size_t k = rec.y.size();
  std::vector<double> times;
  times.reserve(1 << 20);
  for (auto _ : state) {
    if (k == rec.y.size()) {
      state.PauseTiming();
      est = std::make_unique<MheEstimator>(model, MheOptions{}, false);
      for (k = 0; k < kWarmup; ++k) {
        est->estimate(rec.y[k]);
        est->prepare(rec.cmd[k]);
      }
      state.ResumeTiming();
    }
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(est->estimate(rec.y[k]));
    const auto t1 = Clock::now();
    est->prepare(rec.cmd[k]);
    const auto t2 = Clock::now();
    const double s =
        std::chrono::duration<double>(phase == Phase::kEstimation ? t1 - t0 : t2 - t1).count();
    state.SetIterationTime(s);
    if (times.size() < times.capacity()) times.push_back(s * 1e6);
    ++k;
  }
  std::sort(times.begin(), times.end());
  if (!times.empty()) {
    state.counters["p50_us"] = times[times.size() / 2];
    state.counters["p99_us"] = times[std::min(times.size() - 1, times.size() * 99 / 100)];
  }
}

void BM_MheEstimation(benchmark::State& state) { run(state, Phase::kEstimation); }
void BM_MhePreparation(benchmark::State& state) { run(state, Phase::kPreparation); }

BENCHMARK(BM_MheEstimation)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MhePreparation)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace ft

BENCHMARK_MAIN();
