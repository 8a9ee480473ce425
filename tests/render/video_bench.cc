// The video path on the paper field at 1280x720 (issue 6 targets: the 3-D scene at >= 60 frames/s,
// the whole path — scene, overlay, encoding — at >= 25 frames/s). One iteration is one frame;
// items_per_second is the frame rate. Arguments: backend (0 osmesa, 1 egl), MSAA samples.

#include <benchmark/benchmark.h>

#include <opencv2/videoio.hpp>

#include <filesystem>
#include <string>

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

VideoOptions optionsFor(const benchmark::State& state) {
  VideoOptions o;
  o.width_px = kWidth;
  o.height_px = kHeight;
  o.fps = kFps;
  o.backend = state.range(0) == 1 ? GlBackend::kEgl : GlBackend::kOsMesa;
  o.msaa_samples = static_cast<int>(state.range(1));
  return o;
}

/// The time of frame i, cycling through the record.
double frameTime(const RunTrack& track, long i) {
  const long frames = static_cast<long>((track.endTime() - track.startTime()) * kFps);
  return track.startTime() + static_cast<double>(i % frames) / kFps;
}

void BM_Scene(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  long i = 0;
  for (auto _ : state) {
    r.renderScene(frameTime(f.track, i++), 1.0 / kFps);
    benchmark::DoNotOptimize(r.finishScene());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["tiles"] = r.scene().tilesDrawn();
}

void BM_OverlayAndConversion(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  r.renderScene(60.0, 0.0);
  r.finishScene();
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
  for (auto _ : state) w.write(frames[static_cast<std::size_t>(i++ % 25)]);
  state.SetItemsProcessed(state.iterations());
  w.release();
  std::filesystem::remove(path);
}

void BM_WholePath(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ft_video_bench_" + std::to_string(::getpid()) + ".mp4"))
                               .string();
  cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), kFps,
                    cv::Size(kWidth, kHeight), true);
  long i = 0;
  for (auto _ : state) {
    const double t = frameTime(f.track, i++);
    r.renderScene(t, 1.0 / kFps);
    r.finishScene();
    r.composeFrame(t);
    w.write(r.bgrFrame());
  }
  state.SetItemsProcessed(state.iterations());
  w.release();
  std::filesystem::remove(path);
}

BENCHMARK(BM_Scene)
    ->Args({0, 4})
    ->Args({0, 1})
    ->Args({1, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_OverlayAndConversion)->Args({0, 4})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Encode)->Args({0, 4})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_WholePath)->Args({0, 4})->Args({1, 4})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace ft

BENCHMARK_MAIN();
