// The video path on the paper field at 1280x720 (targets: the 3-D scene at >= 60 frames/s,
// the whole path — scene, overlay, encoding — at >= 25 frames/s). One iteration is one frame;
// items_per_second is the frame rate; proc_cpu_ms the CPU time of every thread of the process per
// frame, which a shared machine's load disturbs much less than the wall time. Arguments: backend
// (0 osmesa, 1 egl), MSAA samples, then as each benchmark says.

#include <benchmark/benchmark.h>

#include <opencv2/videoio.hpp>

#include <filesystem>
#include <string>

#include <time.h>
#include <unistd.h>

#include "render/video.h"
#include "tests/render/video_test_support.h"

namespace ft {
namespace {

constexpr int kWidth = 1280, kHeight = 720;
constexpr double kFps = 25.0;

struct Fixture {
  Terrain terrain{testing::paperField()};
  RunTrack track = testing::circleTrack(120.0);
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

/// Arguments 0 and 1 (backend, MSAA samples), and 2 where there is one (the edge blend, 0 or 1).
VideoOptions optionsFor(const benchmark::State& state, bool has_edge_argument = false) {
  VideoOptions o;
  o.width_px = kWidth;
  o.height_px = kHeight;
  o.fps = kFps;
  o.backend = state.range(0) == 1 ? GlBackend::kEgl : GlBackend::kOsMesa;
  o.msaa_samples = static_cast<int>(state.range(1));
  o.edge_antialiasing = has_edge_argument && state.range(2) == 1;
  return o;
}

/// CPU time of the whole process (every thread: llvmpipe's, x264's) [s]. On a shared machine the
/// wall time of a frame depends on the load; this much less so.
double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Reports the process CPU time per frame (every thread) as the counter proc_cpu_ms, from the
/// time taken at construction to the destruction.
class ProcessCpuCounter {
 public:
  explicit ProcessCpuCounter(benchmark::State& state)
      : state_(state), start_(processCpuSeconds()) {}
  ~ProcessCpuCounter() {
    const double n = std::max<double>(1.0, static_cast<double>(state_.iterations()));
    state_.counters["proc_cpu_ms"] = 1e3 * (processCpuSeconds() - start_) / n;
  }

 private:
  benchmark::State& state_;
  double start_;
};

/// The time of frame i, cycling through the record.
double frameTime(const RunTrack& track, long i) {
  const long frames = static_cast<long>((track.endTime() - track.startTime()) * kFps);
  return track.startTime() + static_cast<double>(i % frames) / kFps;
}

void BM_Scene(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  long i = 0;
  {
    ProcessCpuCounter cpu(state);
    for (auto _ : state) {
      r.renderScene(frameTime(f.track, i++), 1.0 / kFps);
      benchmark::DoNotOptimize(r.finishScene());
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["tiles"] = r.scene().tilesDrawn();
}

void BM_OverlayAndConversion(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state, true));
  r.renderScene(60.0, 0.0);
  r.finishScene();
  ProcessCpuCounter cpu(state);
  for (auto _ : state) {
    r.composeFrame(60.0);
    benchmark::DoNotOptimize(r.bgrFrame().data);
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_Encode(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ft_video_bench_" + std::to_string(::getpid()) + ".mp4"))
                               .string();
  cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), kFps,
                    cv::Size(kWidth, kHeight), true);
  // Real frames, so that the encoder sees real motion: rendered before timing starts.
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 25; ++k) {
    r.renderScene(frameTime(f.track, k), 1.0 / kFps);
    r.composeFrame(frameTime(f.track, k));
    frames.push_back(r.bgrFrame().clone());
  }
  long i = 0;
  {
    ProcessCpuCounter cpu(state);
    for (auto _ : state) w.write(frames[static_cast<std::size_t>(i++ % 25)]);
  }
  state.SetItemsProcessed(state.iterations());
  w.release();
  std::filesystem::remove(path);
}

/// Scene, overlay and encoding as writeVideo does them; the fourth argument 1 encodes on the
/// VideoEncoder's worker thread (overlapping the next frame's rendering), 0 in the loop.
void BM_WholePath(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state, true));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ft_video_bench_" + std::to_string(::getpid()) + ".mp4"))
                               .string();
  VideoEncoder encoder(path, kWidth, kHeight, kFps, state.range(3) == 1);
  long i = 0;
  {
    ProcessCpuCounter cpu(state);
    for (auto _ : state) {
      const double t = frameTime(f.track, i++);
      r.renderScene(t, 1.0 / kFps);
      r.finishScene();
      r.composeFrame(t);
      r.bgrFrame(encoder.frame());
      encoder.submit();
    }
  }
  state.SetItemsProcessed(state.iterations());
  encoder.close();
  std::filesystem::remove(path);
}

// The defaults (1 sample, the edge blend, encoding on its thread) first, then the alternatives
// (4 samples, no blend, encoding in the loop) for the ratio in one run.
BENCHMARK(BM_Scene)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({0, 4})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_OverlayAndConversion)
    ->Args({0, 1, 1})
    ->Args({0, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Encode)->Args({0, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholePath)
    ->Args({0, 1, 1, 1})
    ->Args({0, 1, 1, 0})
    ->Args({0, 4, 0, 0})
    ->Args({0, 4, 0, 1})
    ->Args({1, 1, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace ft

BENCHMARK_MAIN();
