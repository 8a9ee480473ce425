#include "render/video.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "engine/angles.h"

namespace ft {
namespace {

constexpr double kCameraBack_m = 10.0;        // chase distance behind the rear axle
constexpr double kCameraHeight_m = 4.5;       // above the rear axle
constexpr double kCameraAhead_m = 3.0;        // the camera looks at this point ahead of the axle
constexpr std::size_t kReferenceAhead = 150;  // samples of reference drawn ahead (30 s)
constexpr std::size_t kFixesShown = 100;      // latest GPS fixes drawn (20 s)

bool environmentSaysSingleThread() {
  const char* v = std::getenv("LP_NUM_THREADS");
  return v != nullptr && std::strcmp(v, "1") == 0;
}

/// One pixel 0xAABBGGRR (RGBA bytes, little-endian) as 0xFFRRGGBB (BGRA bytes), opaque.
inline std::uint32_t rgbaToBgra(std::uint32_t v) {
  return (v & 0x0000FF00u) | ((v & 0x000000FFu) << 16) | ((v & 0x00FF0000u) >> 16) | 0xFF000000u;
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

void flipToBgra(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra) {
  for (int y = 0; y < height; ++y) {
    const auto* src = reinterpret_cast<const std::uint32_t*>(
        rgba + static_cast<std::size_t>(height - 1 - y) * width * 4);
    auto* dst = bgra.ptr<std::uint32_t>(y);
    for (int x = 0; x < width; ++x) dst[x] = rgbaToBgra(src[x]);
  }
}

constexpr int kEdgeSearch = 8;  // pixels walked along an edge each way

/// The luma (Rec. 601 weights, 8 bits) of the bottom-up source, rows from the top.
void lumaTopDown(const std::uint32_t* px, int width, int height, std::uint8_t* luma) {
  for (int y = 0; y < height; ++y) {
    std::uint8_t* l = &luma[static_cast<std::size_t>(y) * width];
    const std::uint32_t* src = &px[static_cast<std::size_t>(height - 1 - y) * width];
    for (int x = 0; x < width; ++x) {
      const std::uint32_t v = src[x];  // 0xAABBGGRR
      l[x] = static_cast<std::uint8_t>(
          (77u * (v & 0xFFu) + 151u * ((v >> 8) & 0xFFu) + 28u * ((v >> 16) & 0xFFu)) >> 8);
    }
  }
}

/// Flags the inner pixels of a row whose contrast with their 4 neighbours calls for the blend
/// (a few in a hundred); ln, lm, ls are the luma rows above, at and below.
void flagContrast(const std::uint8_t* ln, const std::uint8_t* lm, const std::uint8_t* ls, int width,
                  std::uint8_t* flag) {
  for (int x = 1; x + 1 < width; ++x) {
    const std::uint8_t hi =
        std::max(std::max(std::max(lm[x], ln[x]), std::max(ls[x], lm[x - 1])), lm[x + 1]);
    const std::uint8_t lo =
        std::min(std::min(std::min(lm[x], ln[x]), std::min(ls[x], lm[x - 1])), lm[x + 1]);
    const int r = hi - lo;
    flag[x] = static_cast<std::uint8_t>(r >= 24 && 6 * r >= hi);
  }
}

/// The edge at pixel (x, y) of the luma image: the offset of the neighbour across it, and the
/// share [0, 1] of that neighbour the pixel takes.
struct EdgeBlend {
  int dx = 0, dy = 0;
  double share = 0.0;
};

EdgeBlend edgeBlend(const std::uint8_t* luma, int width, int height, int x, int y) {
  auto L = [&](int qx, int qy) -> int { return luma[static_cast<std::size_t>(qy) * width + qx]; };
  const std::uint8_t* ln = &luma[static_cast<std::size_t>(y - 1) * width];
  const std::uint8_t* lm = &luma[static_cast<std::size_t>(y) * width];
  const std::uint8_t* ls = &luma[static_cast<std::size_t>(y + 1) * width];
  const int m = lm[x], n = ln[x], s = ls[x], w = lm[x - 1], e = lm[x + 1];
  const int hi = std::max({m, n, s, w, e}), lo = std::min({m, n, s, w, e});
  const int range = hi - lo;
  const int nw = ln[x - 1], ne = ln[x + 1], sw = ls[x - 1], se = ls[x + 1];
  const int horizontal =
      2 * std::abs(n + s - 2 * m) + std::abs(ne + se - 2 * e) + std::abs(nw + sw - 2 * w);
  const int vertical =
      2 * std::abs(w + e - 2 * m) + std::abs(nw + ne - 2 * n) + std::abs(sw + se - 2 * s);
  const bool horz = horizontal >= vertical;  // the edge runs along the row
  // The neighbour across the edge, and the step along it.
  const int a = horz ? n : w, b = horz ? s : e;
  const bool first = std::abs(a - m) >= std::abs(b - m);
  EdgeBlend out;
  out.dx = horz ? 0 : (first ? -1 : 1);
  out.dy = horz ? (first ? -1 : 1) : 0;
  const int other = first ? a : b;
  const int edge2 = m + other;  // twice the edge's luma
  const int gradient = std::abs(other - m);
  int ends[2] = {kEdgeSearch, kEdgeSearch};
  int end_luma2[2] = {edge2, edge2};
  for (int dir = 0; dir < 2; ++dir) {
    const int step = dir == 0 ? -1 : 1;
    for (int i = 1; i <= kEdgeSearch; ++i) {
      const int qx = horz ? x + step * i : x, qy = horz ? y : y + step * i;
      if (qx < 0 || qx >= width || qy < 0 || qy >= height || qx + out.dx < 0 ||
          qx + out.dx >= width || qy + out.dy < 0 || qy + out.dy >= height) {
        ends[dir] = i;
        break;
      }
      const int pair2 = L(qx, qy) + L(qx + out.dx, qy + out.dy);
      if (2 * std::abs(pair2 - edge2) >= gradient) {  // |mean - edge| >= gradient / 4
        ends[dir] = i;
        end_luma2[dir] = pair2;
        break;
      }
    }
  }
  const int nearer = ends[0] <= ends[1] ? 0 : 1;
  const bool centre_below = 2 * m < edge2;
  const bool right_side = (end_luma2[nearer] - edge2 < 0) != centre_below;
  out.share = right_side ? 0.5 - static_cast<double>(ends[nearer]) / (ends[0] + ends[1]) : 0.0;
  // Sub-pixel aliasing: a pixel unlike the mean of its 3x3.
  const double mean = (2.0 * (n + s + w + e) + (nw + ne + sw + se)) / 12.0;
  const double o1 = std::min(1.0, std::abs(mean - m) / range);
  const double o2 = (-2.0 * o1 + 3.0) * o1 * o1;
  out.share = std::max(out.share, 0.75 * o2 * o2);
  return out;
}

/// c moved towards o by share (8-bit fixed point, per colour channel; alpha from c).
std::uint32_t blendRgba(std::uint32_t c, std::uint32_t o, double share) {
  const int k = static_cast<int>(share * 256.0 + 0.5);
  std::uint32_t out = 0;
  for (int ch = 0; ch < 24; ch += 8) {
    const int cc = static_cast<int>((c >> ch) & 0xFFu), oc = static_cast<int>((o >> ch) & 0xFFu);
    out |= static_cast<std::uint32_t>(cc + (((oc - cc) * k) >> 8)) << ch;
  }
  return out;
}

// The edge blend, after the idea of FXAA (Lottes 2009), on the CPU: for each pixel whose luma
// differs from its 4 neighbours' by more than a threshold, the edge's direction (horizontal or
// vertical, from the second differences of the 3x3 luma), the neighbour across the edge (the
// steeper side), then a walk along the edge, up to kEdgeSearch pixels each way, to where the
// pair's mean luma leaves the edge's; the pixel takes from its neighbour across the edge the
// share that the nearer end's distance says (0.5 at the end of a stair step, 0 in its middle), or
// the sub-pixel share that its contrast with the 3x3 mean says, whichever is larger.
void flipToBgraAntiAliased(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra,
                           std::vector<std::uint8_t>& luma) {
  const auto* px = reinterpret_cast<const std::uint32_t*>(rgba);
  // Pixel (x, y), y counted from the top, of the bottom-up source.
  auto at = [&](int x, int y) { return px[static_cast<std::size_t>(height - 1 - y) * width + x]; };
  luma.resize(static_cast<std::size_t>(width) * (height + 1));
  // The last row of the scratch holds the flags of the row in hand.
  const auto flags = luma.begin() + static_cast<std::ptrdiff_t>(width) * height;
  lumaTopDown(px, width, height, luma.data());
  std::fill(flags, flags + width, std::uint8_t{0});
  for (int y = 0; y < height; ++y) {
    auto* dst = bgra.ptr<std::uint32_t>(y);
    const std::uint32_t* src = &px[static_cast<std::size_t>(height - 1 - y) * width];
    if (y == 0 || y == height - 1) {
      for (int x = 0; x < width; ++x) dst[x] = rgbaToBgra(src[x]);
      continue;
    }
    // Three passes a row, the first two vectorised by the compiler: the plain copy, a flag for
    // the pixels whose contrast calls for the blend, then the blend of those.
    for (int x = 0; x < width; ++x) dst[x] = rgbaToBgra(src[x]);
    std::uint8_t* flag = &*flags;
    flagContrast(&luma[static_cast<std::size_t>(y - 1) * width],
                 &luma[static_cast<std::size_t>(y) * width],
                 &luma[static_cast<std::size_t>(y + 1) * width], width, flag);
    for (int x = 1; x + 1 < width; ++x) {
      if (x + 8 < width) {
        std::uint64_t eight;
        std::memcpy(&eight, flag + x, 8);
        if (eight == 0) {
          x += 7;
          continue;
        }
      }
      if (!flag[x]) continue;
      const EdgeBlend e = edgeBlend(luma.data(), width, height, x, y);
      dst[x] = rgbaToBgra(blendRgba(src[x], at(x + e.dx, y + e.dy), e.share));
    }
  }
}

EncoderOptions encoderOptions(const VideoOptions& o) {
  const bool single = o.single_thread || environmentSaysSingleThread();
  EncoderOptions e;
  e.width_px = o.width_px;
  e.height_px = o.height_px;
  e.fps = o.fps;
  e.preset = o.x264_preset;
  e.x264_threads = single ? 1 : o.x264_threads;
  e.threaded = !single;
  e.queue_frames = o.encoder_queue_frames;
  return e;
}

void validate(const VideoOptions& o) {
  for (int v : {o.width_px, o.height_px}) {
    if (v < 16 || v > 8192 || v % 2 != 0) {
      throw std::invalid_argument(
          "video: width and height must be even and in [16, 8192] px, "
          "found " +
          std::to_string(o.width_px) + "x" + std::to_string(o.height_px));
    }
  }
  if (!(o.fps > 0.0 && o.fps <= 240.0)) {
    throw std::invalid_argument("video: fps must be in (0, 240], found " + std::to_string(o.fps));
  }
  if (o.msaa_samples < 1 || o.msaa_samples > 16) {
    throw std::invalid_argument("video: msaa samples must be in [1, 16], found " +
                                std::to_string(o.msaa_samples));
  }
  if (!(o.camera_lag_s >= 0.0)) throw std::invalid_argument("video: camera lag must be >= 0 s");
  validate(encoderOptions(o));  // the preset, x264's threads, the ring
}

VideoFrameRenderer::VideoFrameRenderer(const Terrain& terrain, const RunTrack& track,
                                       const VideoOptions& options)
    : terrain_(terrain),
      track_(track),
      options_(options),
      overlay_((validate(options), options.width_px), options.height_px) {
  if (options_.single_thread || environmentSaysSingleThread()) {
    setenv("LP_NUM_THREADS", "1", 1);  // read by llvmpipe when the context is made
  }
  context_ = createGlContext({options_.backend, options_.width_px, options_.height_px});
  SceneOptions so;
  so.msaa_samples = options_.msaa_samples;
  so.tractor = options_.tractor;
  scene_ = std::make_unique<FieldScene>(*context_, terrain_, so);
  bgra_.create(options_.height_px, options_.width_px, CV_8UC4);
  luma_.resize(static_cast<std::size_t>(options_.width_px) * (options_.height_px + 1));
  surface_ =
      cairo_image_surface_create_for_data(bgra_.data, CAIRO_FORMAT_ARGB32, options_.width_px,
                                          options_.height_px, static_cast<int>(bgra_.step[0]));
  cr_ = cairo_create(surface_);
  if (cairo_status(cr_) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("video: cannot draw the overlay: ") +
                             cairo_status_to_string(cairo_status(cr_)));
  }
}

VideoFrameRenderer::~VideoFrameRenderer() {
  if (cr_) cairo_destroy(cr_);
  if (surface_) cairo_surface_destroy(surface_);
}

void VideoFrameRenderer::renderScene(double t_s, double dt_s) {
  now_ = track_.at(t_s);
  const TractorGeometry& g = scene_->tractor().geometry();
  frame_.tractor = placeOnTerrain(terrain_, g, now_.p_W_true.x(), now_.p_W_true.y(),
                                  now_.heading_rad, now_.steer_rad, now_.travel_m);
  // Chase camera: its heading follows the tractor's through a first-order lag, so turns and
  // steering corrections do not shake the picture.
  if (!camera_ready_ || dt_s <= 0.0) {
    camera_yaw_rad_ = now_.heading_rad;
    camera_ready_ = true;
  } else {
    const double a = options_.camera_lag_s > 0.0 ? -std::expm1(-dt_s / options_.camera_lag_s) : 1.0;
    camera_yaw_rad_ += a * wrapPi(now_.heading_rad - camera_yaw_rad_);
  }
  camera_focus_W_ = now_.p_W_true;
  const Eigen::Vector2d dir(std::cos(camera_yaw_rad_), std::sin(camera_yaw_rad_));
  const Eigen::Vector2d eye = camera_focus_W_ - kCameraBack_m * dir;
  const Eigen::Vector2d look = camera_focus_W_ + kCameraAhead_m * dir;
  const double axle_z = frame_.tractor.p_W_axle.z();
  frame_.camera.eye_W =
      Eigen::Vector3d(eye.x(), eye.y(),
                      std::max(terrain_.height(eye.x(), eye.y()) + 1.5, axle_z + kCameraHeight_m));
  frame_.camera.target_W = Eigen::Vector3d(look.x(), look.y(), axle_z);

  const std::size_t k = now_.k, n = track_.size();
  frame_.true_trail = {track_.p_W_true.data(), k + 1, true, now_.p_W_true};
  frame_.estimated_trail = {track_.p_W_est.data(), k + 1, true, now_.p_W_est};
  frame_.reference_ahead = {track_.p_W_ref.data() + k + 1, std::min(kReferenceAhead, n - k - 1),
                            false, Eigen::Vector2d::Zero()};
  const std::size_t first_fix = k + 1 > kFixesShown ? k + 1 - kFixesShown : 0;
  frame_.gps_fixes = {track_.p_W_gps.data() + first_fix, track_.gps_valid.data() + first_fix,
                      k + 1 - first_fix};
  scene_->render(frame_);
  scene_pixels_ = nullptr;
}

const std::uint8_t* VideoFrameRenderer::finishScene() {
  scene_pixels_ = scene_->readPixels();
  return scene_pixels_;
}

const cv::Mat& VideoFrameRenderer::composeFrame(double t_s) {
  const std::uint8_t* pixels = scene_pixels_ ? scene_pixels_ : finishScene();
  return composeFrame(pixels, now_, t_s);
}

const cv::Mat& VideoFrameRenderer::composeFrame(const std::uint8_t* pixels, const TrackState& now,
                                                double t_s) {
  if (options_.edge_antialiasing) {
    flipToBgraAntiAliased(pixels, options_.width_px, options_.height_px, bgra_, luma_);
  } else {
    flipToBgra(pixels, options_.width_px, options_.height_px, bgra_);
  }
  cairo_surface_mark_dirty(surface_);
  overlay_.draw(cr_, track_, now, t_s);
  cairo_surface_flush(surface_);
  return bgra_;
}

namespace {

/// The frame loop with every step on the calling thread: scene, readback, compose, submit.
void writeFramesInLoop(VideoFrameRenderer& r, VideoEncoder& encoder, double t0, int frames,
                       double fps, VideoStats& stats) {
  using Clock = std::chrono::steady_clock;
  for (int i = 0; i < frames; ++i) {
    const double t = t0 + i / fps;
    const auto a = Clock::now();
    r.renderScene(t, i == 0 ? 0.0 : 1.0 / fps);
    r.finishScene();
    const auto b = Clock::now();
    const cv::Mat& frame = r.composeFrame(t);
    encoder.submitBgra(frame.data, static_cast<int>(frame.step[0]));
    const auto c = Clock::now();
    stats.scene_s += seconds(a, b);
    stats.overlay_s += seconds(b, c);
  }
}

/// The frame loop as a two-stage pipeline: the calling thread, which holds the GL context, draws
/// frame i+1 while a compose thread flips, blends and overlays frame i and hands it to the
/// encoder. Between them is one copy of the scene's pixels (a memcpy of 3.7 MB at 1280x720, far
/// less than the compose it lets overlap the scene). The frames and the file are those of
/// writeFramesInLoop: each stage runs the same code on the same data, in frame order.
class ComposePipeline {
 public:
  ComposePipeline(VideoFrameRenderer& r, VideoEncoder& encoder, std::size_t frame_bytes)
      : r_(r), encoder_(encoder), pixels_(frame_bytes), worker_([this] { work(); }) {}
  /// Stops the compose thread; an error of its own is dropped here (finish() reports it), since
  /// the destructor runs only early when the drawing thread is already unwinding.
  ~ComposePipeline() { stop(); }
  ComposePipeline(const ComposePipeline&) = delete;
  ComposePipeline& operator=(const ComposePipeline&) = delete;

  /// Copies the finished scene and its state once the compose thread is done with the last
  /// frame; rethrows what the compose thread threw.
  void push(const std::uint8_t* pixels, const TrackState& now, double t_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !full_ || error_; });
    if (error_) std::rethrow_exception(error_);
    std::memcpy(pixels_.data(), pixels, pixels_.size());
    now_ = now;
    t_s_ = t_s;
    full_ = true;
    changed_.notify_all();
  }

  /// Waits for the last frame, stops the compose thread and rethrows what it threw.
  void finish() {
    stop();
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

  double composeSeconds() const { return compose_s_; }

 private:
  void stop() {
    if (!worker_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
      changed_.notify_all();
    }
    worker_.join();
  }

  void work() {
    using Clock = std::chrono::steady_clock;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [this] { return full_ || done_; });
        if (!full_) return;  // done, nothing left
      }
      // The slot is this thread's until full_ is cleared: push() waits for that.
      try {
        const auto a = Clock::now();
        const cv::Mat& frame = r_.composeFrame(pixels_.data(), now_, t_s_);
        encoder_.submitBgra(frame.data, static_cast<int>(frame.step[0]));
        compose_s_ += seconds(a, Clock::now());
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        full_ = false;
        changed_.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      full_ = false;
      changed_.notify_all();
    }
  }

  VideoFrameRenderer& r_;
  VideoEncoder& encoder_;
  std::vector<std::uint8_t> pixels_;
  TrackState now_;
  double t_s_ = 0.0;
  double compose_s_ = 0.0;  // written by the compose thread, read after the join
  std::mutex mutex_;
  std::condition_variable changed_;
  bool full_ = false;  // pixels_ hold a frame the compose thread has not finished
  bool done_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: starts once the members above exist
};

/// The pipelined frame loop (ComposePipeline).
void writeFramesPipelined(VideoFrameRenderer& r, VideoEncoder& encoder, double t0, int frames,
                          double fps, const VideoOptions& o, VideoStats& stats) {
  using Clock = std::chrono::steady_clock;
  ComposePipeline pipeline(r, encoder, static_cast<std::size_t>(o.width_px) * o.height_px * 4);
  for (int i = 0; i < frames; ++i) {
    const double t = t0 + i / fps;
    const auto a = Clock::now();
    r.renderScene(t, i == 0 ? 0.0 : 1.0 / fps);
    const std::uint8_t* pixels = r.finishScene();
    stats.scene_s += seconds(a, Clock::now());
    pipeline.push(pixels, r.sceneState(), t);
  }
  pipeline.finish();
  stats.overlay_s = pipeline.composeSeconds();
}

}  // namespace

VideoStats writeVideo(const Terrain& terrain, const RunTrack& track, const VideoOptions& options,
                      const std::string& path) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  VideoFrameRenderer r(terrain, track, options);
  const EncoderOptions eo = encoderOptions(options);
  VideoEncoder encoder(path, eo);
  VideoStats stats;
  stats.renderer = r.context().renderer();
  const double t0 = track.startTime();
  const int frames = static_cast<int>(std::floor((track.endTime() - t0) * options.fps + 1e-9)) + 1;
  if (eo.threaded && options.compose_thread) {
    writeFramesPipelined(r, encoder, t0, frames, options.fps, options, stats);
  } else {
    writeFramesInLoop(r, encoder, t0, frames, options.fps, stats);
  }
  encoder.close();
  stats.encode_s = encoder.encodeSeconds();
  stats.frames = frames;
  stats.total_s = seconds(start, Clock::now());
  return stats;
}

}  // namespace ft
