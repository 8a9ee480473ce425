// The physical tractor alone (physics, tires, actuators, sensors) at 1 kHz on the paper's field:
// one benchmark iteration is one 1 ms tick with its share of actuation (every 5 ms) and sampling
// (every 0.2 s). Target: at least 400 x real time, i.e. at most 2.5 us per tick.

#include <benchmark/benchmark.h>

#include <cmath>

#include "vehicle/bullet_tractor.h"

namespace ft {
namespace {

void runTicks(benchmark::State& state, const TractorOptions& options, SoilType soil) {
  TerrainOptions to;
  to.base_soil = soil;
  const Terrain terrain(to);
  BulletTractor plant(options, terrain, StateVec(0.0, 0.0, M_PI / 2, 0.0), 1);
  long k = 0;
  double sink = 0.0;
  for (auto _ : state) {
    if (k % 200 == 0) sink += plant.sample().gps_W_m.x();
    if (k % 5 == 0) {
      Command c;
      c.u1_mps = 1.5;
      c.u2_radps = 0.3 * std::sin(0.001 * static_cast<double>(k));
      plant.actuate(c);
    }
    plant.step(0.001);
    ++k;
  }
  benchmark::DoNotOptimize(sink);
  state.counters["realtime_x"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1e-3,
                                                    benchmark::Counter::kIsRate);
}

void BM_TractorTickRwdWet(benchmark::State& state) {
  runTicks(state, TractorOptions{}, SoilType::kWetGrass);
}
BENCHMARK(BM_TractorTickRwdWet)->MinTime(2.0);

void BM_TractorTick4wdMud(benchmark::State& state) {
  TractorOptions o;
  o.driveline.four_wheel_drive = true;
  runTicks(state, o, SoilType::kMud);
}
BENCHMARK(BM_TractorTick4wdMud)->MinTime(2.0);

void BM_TerrainQuery(benchmark::State& state) {
  const Terrain terrain{TerrainOptions{}};
  double x = 3.0, sink = 0.0;
  for (auto _ : state) {
    double h, gx, gy;
    terrain.heightAndGradient(x, 17.0, h, gx, gy);
    sink += h + gx;
    x += 0.013;
    if (x > 30.0) x = 0.0;
  }
  benchmark::DoNotOptimize(sink);
}
BENCHMARK(BM_TerrainQuery);

void BM_TerrainGeneration(benchmark::State& state) {
  for (auto _ : state) {
    const Terrain terrain{TerrainOptions{}};
    benchmark::DoNotOptimize(terrain.heights().data());
  }
}
BENCHMARK(BM_TerrainGeneration)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ft

BENCHMARK_MAIN();
