#include "render/video.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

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

/// Bottom-up RGBA to top-down BGRA with opaque alpha, in one pass over the pixels.
void flipToBgra(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra) {
  for (int y = 0; y < height; ++y) {
    const auto* src = reinterpret_cast<const std::uint32_t*>(
        rgba + static_cast<std::size_t>(height - 1 - y) * width * 4);
    auto* dst = bgra.ptr<std::uint32_t>(y);
    for (int x = 0; x < width; ++x) {
      const std::uint32_t v = src[x];  // little-endian: 0xAABBGGRR
      dst[x] =
          (v & 0x0000FF00u) | ((v & 0x000000FFu) << 16) | ((v & 0x00FF0000u) >> 16) | 0xFF000000u;
    }
  }
}

double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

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
}

VideoFrameRenderer::VideoFrameRenderer(const Terrain& terrain, const RunTrack& track,
                                       const VideoOptions& options)
    : terrain_(terrain),
      track_(track),
      options_(options),
      overlay_((validate(options), options.width_px), options.height_px) {
  if (options_.single_thread || environmentSaysSingleThread()) {
    setenv("LP_NUM_THREADS", "1", 1);  // read by llvmpipe when the context is made
    cv::setNumThreads(1);
  }
  context_ = createGlContext({options_.backend, options_.width_px, options_.height_px});
  SceneOptions so;
  so.msaa_samples = options_.msaa_samples;
  so.tractor = options_.tractor;
  scene_ = std::make_unique<FieldScene>(*context_, terrain_, so);
  bgra_.create(options_.height_px, options_.width_px, CV_8UC4);
  bgr_.create(options_.height_px, options_.width_px, CV_8UC3);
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
    camera_yaw_rad_ += a * std::remainder(now_.heading_rad - camera_yaw_rad_, 2.0 * M_PI);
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
  scene_pixels_ = context_->readPixels();
  return scene_pixels_;
}

const cv::Mat& VideoFrameRenderer::composeFrame(double t_s) {
  flipToBgra(scene_pixels_ ? scene_pixels_ : finishScene(), options_.width_px, options_.height_px,
             bgra_);
  cairo_surface_mark_dirty(surface_);
  overlay_.draw(cr_, track_, now_, t_s);
  cairo_surface_flush(surface_);
  return bgra_;
}

const cv::Mat& VideoFrameRenderer::bgrFrame() {
  cv::cvtColor(bgra_, bgr_, cv::COLOR_BGRA2BGR);
  return bgr_;
}

VideoStats writeVideo(const Terrain& terrain, const RunTrack& track, const VideoOptions& options,
                      const std::string& path) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  VideoFrameRenderer r(terrain, track, options);
  cv::VideoWriter writer;
  writer.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), options.fps,
              cv::Size(options.width_px, options.height_px), true);
  if (!writer.isOpened()) {
    throw std::runtime_error("video: cannot open " + path +
                             " for H.264 (fourcc avc1) through OpenCV's FFmpeg backend");
  }
  VideoStats stats;
  stats.renderer = r.context().renderer();
  const double t0 = track.startTime();
  const int frames = static_cast<int>(std::floor((track.endTime() - t0) * options.fps + 1e-9)) + 1;
  for (int i = 0; i < frames; ++i) {
    const double t = t0 + i / options.fps;
    const auto a = Clock::now();
    r.renderScene(t, i == 0 ? 0.0 : 1.0 / options.fps);
    r.finishScene();
    const auto b = Clock::now();
    r.composeFrame(t);
    const cv::Mat& bgr = r.bgrFrame();
    const auto c = Clock::now();
    writer.write(bgr);
    const auto d = Clock::now();
    stats.scene_s += seconds(a, b);
    stats.overlay_s += seconds(b, c);
    stats.encode_s += seconds(c, d);
  }
  writer.release();
  stats.frames = frames;
  stats.total_s = seconds(start, Clock::now());
  return stats;
}

}  // namespace ft
