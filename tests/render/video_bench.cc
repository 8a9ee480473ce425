// The video path on the paper field at 1280x720 (targets: the 3-D scene and the whole path —
// scene, overlay, encoding — at >= 60 frames/s). One iteration is one frame;
// items_per_second is the frame rate; proc_cpu_ms the CPU time of every thread of the process per
// frame, which a shared machine's load disturbs much less than the wall time. Arguments: backend
// (0 osmesa, 1 egl), MSAA samples, then as each benchmark says; a preset is an index into
// kX264Presets (0 ultrafast, 1 superfast, 2 veryfast, 3 faster, 5 medium).

#include <benchmark/benchmark.h>

extern "C" {
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include <filesystem>
#include <string>
#include <vector>

#include <time.h>
#include <unistd.h>

#include "render/video.h"
#include "render/yuv420.h"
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

void BM_Overlay(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state, true));
  r.renderScene(60.0, 0.0);
  r.finishScene();
  ProcessCpuCounter cpu(state);
  for (auto _ : state) benchmark::DoNotOptimize(r.composeFrame(60.0).data);
  state.SetItemsProcessed(state.iterations());
}

/// BGRA to yuv420p of one composed frame: argument 0 render/yuv420.h, 1 libswscale (bilinear,
/// the conversion render/yuv420.h replaces).
void BM_Yuv420(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  r.renderScene(60.0, 0.0);
  const cv::Mat& m = r.composeFrame(60.0);
  AVFrame* out = av_frame_alloc();
  out->format = AV_PIX_FMT_YUV420P;
  out->width = kWidth;
  out->height = kHeight;
  if (av_frame_get_buffer(out, 0) < 0) state.SkipWithError("cannot allocate a frame");
  SwsContext* sws = sws_getContext(kWidth, kHeight, AV_PIX_FMT_BGRA, kWidth, kHeight,
                                   AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  const std::uint8_t* src[1] = {m.data};
  const int src_stride[1] = {static_cast<int>(m.step[0])};
  for (auto _ : state) {
    if (state.range(2) == 0) {
      bgraToYuv420(m.data, src_stride[0], kWidth, kHeight,
                   {out->data[0], out->data[1], out->data[2], out->linesize[0], out->linesize[1],
                    out->linesize[2]});
    } else {
      sws_scale(sws, src, src_stride, 0, kHeight, out->data, out->linesize);
    }
    benchmark::DoNotOptimize(out->data[0][0]);
  }
  state.SetItemsProcessed(state.iterations());
  sws_freeContext(sws);
  av_frame_free(&out);
}

std::string benchPath() {
  return (std::filesystem::temp_directory_path() /
          ("ft_video_bench_" + std::to_string(::getpid()) + ".mp4"))
      .string();
}

/// The yuv420p conversion and x264 in the loop (no worker), on 25 real frames rendered before
/// timing starts (so that the encoder sees real motion), the frames x264 still holds at the end
/// included. Arguments: backend, MSAA, preset, x264 threads (0 = x264 chooses).
void BM_Encode(benchmark::State& state) {
  Fixture& f = fixture();
  VideoFrameRenderer r(f.terrain, f.track, optionsFor(state));
  std::vector<cv::Mat> frames;
  for (int k = 0; k < 25; ++k) {
    r.renderScene(frameTime(f.track, k), 1.0 / kFps);
    frames.push_back(r.composeFrame(frameTime(f.track, k)).clone());
  }
  EncoderOptions e;
  e.width_px = kWidth;
  e.height_px = kHeight;
  e.fps = kFps;
  e.preset = std::string(kX264Presets[state.range(2)]);
  e.x264_threads = static_cast<int>(state.range(3));
  e.threaded = false;
  const std::string path = benchPath();
  VideoEncoder encoder(path, e);
  long i = 0;
  {
    ProcessCpuCounter cpu(state);
    for (auto _ : state) {
      const cv::Mat& m = frames[static_cast<std::size_t>(i++ % 25)];
      encoder.submitBgra(m.data, static_cast<int>(m.step[0]));
    }
    encoder.close();  // the frames x264 still holds count too
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(e.preset);
  std::filesystem::remove(path);
}

/// Scene, overlay and encoding as writeVideo does them. Arguments: backend, MSAA, the edge blend,
/// the encoder's worker (1: overlapping the next frame's rendering, 0: in the loop), preset, x264
/// threads, frames in the encoder's ring.
void BM_WholePath(benchmark::State& state) {
  Fixture& f = fixture();
  VideoOptions o = optionsFor(state, true);
  o.x264_preset = std::string(kX264Presets[state.range(4)]);
  o.x264_threads = static_cast<int>(state.range(5));
  o.encoder_queue_frames = static_cast<int>(state.range(6));
  VideoFrameRenderer r(f.terrain, f.track, o);
  EncoderOptions e = encoderOptions(o);
  e.threaded = state.range(3) == 1;
  const std::string path = benchPath();
  VideoEncoder encoder(path, e);
  long i = 0;
  {
    ProcessCpuCounter cpu(state);
    for (auto _ : state) {
      const double t = frameTime(f.track, i++);
      r.renderScene(t, 1.0 / kFps);
      r.finishScene();
      const cv::Mat& m = r.composeFrame(t);
      encoder.submitBgra(m.data, static_cast<int>(m.step[0]));
    }
    encoder.close();
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(o.x264_preset);
  std::filesystem::remove(path);
}

// The defaults (1 sample, the edge blend, encoding on its thread at ultrafast) first, then the
// alternatives (other presets, x264 threads, the ring's size, no worker, 4 samples, EGL) for the
// ratio in one run.
BENCHMARK(BM_Scene)
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({0, 4})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Overlay)
    ->Args({0, 1, 1})
    ->Args({0, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Yuv420)
    ->Args({0, 1, 0})
    ->Args({0, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Encode)
    ->Args({0, 1, 0, 0})
    ->Args({0, 1, 1, 0})
    ->Args({0, 1, 2, 0})
    ->Args({0, 1, 3, 0})
    ->Args({0, 1, 5, 0})
    ->Args({0, 1, 1, 1})
    ->Args({0, 1, 1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_WholePath)
    ->Args({0, 1, 1, 1, 0, 0, 2})
    ->Args({0, 1, 1, 1, 1, 0, 2})
    ->Args({0, 1, 1, 1, 2, 0, 2})
    ->Args({0, 1, 1, 1, 5, 0, 2})
    ->Args({0, 1, 1, 1, 0, 1, 2})
    ->Args({0, 1, 1, 1, 0, 0, 1})
    ->Args({0, 1, 1, 1, 0, 0, 4})
    ->Args({0, 1, 1, 0, 0, 0, 2})
    ->Args({1, 1, 1, 1, 0, 0, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace ft

BENCHMARK_MAIN();
