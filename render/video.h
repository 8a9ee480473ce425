#pragma once
// The video of a recorded run (DESIGN.md section 9): for every frame, the 3-D scene
// (render/field_scene.h) at the interpolated record (render/run_track.h), seen by a chase camera
// that follows smoothly, then the Cairo overlay (render/video_overlay.h), encoded to H.264 MP4
// with cv::VideoWriter (FFmpeg backend, fourcc avc1). Rendering reads the record only: it never
// runs inside the simulation loop.
//
// Pixels, once per frame: the context's bottom-up RGBA is flipped and converted in one pass into
// a top-down BGRA image (Cairo's ARGB32 layout on little-endian machines), the overlay is drawn
// on it in place, and it is converted to the BGR the encoder takes. Every buffer is allocated
// once.
//
// Threads: llvmpipe, OpenCV and x264 each start a thread per core. With `single_thread` (batches,
// where every core runs a simulation already) LP_NUM_THREADS=1 is set before the context is made
// and cv::setNumThreads(1) is called; a process whose environment already says LP_NUM_THREADS=1
// (a batch's child) is treated the same.

#include <opencv2/core.hpp>

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <string>

#include "render/field_scene.h"
#include "render/gl_context.h"
#include "render/run_track.h"
#include "render/video_overlay.h"
#include "terrain/terrain.h"

namespace ft {

struct VideoOptions {
  int width_px = 1280;  ///< [px], even, in [16, 8192]
  int height_px = 720;  ///< [px], even, in [16, 8192]
  double fps = 25.0;    ///< frames per second of video = of simulated time, in (0, 240]
  GlBackend backend = GlBackend::kOsMesa;
  int msaa_samples = 4;        ///< anti-aliasing samples per pixel; 1 = none
  bool single_thread = false;  ///< one thread each for llvmpipe and OpenCV (see above)
  double camera_lag_s = 0.8;   ///< time constant of the chase camera's heading [s], >= 0
  TractorGeometry tractor;     ///< the drawn tractor (wheelbase and antenna from the scenario)
};

/// Throws std::invalid_argument naming the option when one is out of range.
void validate(const VideoOptions& o);

/// Wall time spent in each part of the frame path [s].
struct VideoStats {
  int frames = 0;
  double scene_s = 0.0;    ///< GL drawing and readback
  double overlay_s = 0.0;  ///< flip and convert, Cairo overlay, BGR conversion
  double encode_s = 0.0;   ///< cv::VideoWriter::write
  double total_s = 0.0;
  std::string renderer;  ///< GL_RENDERER
};

/// Renders the frames of a recorded run one at a time.
class VideoFrameRenderer {
 public:
  /// Makes the GL context and the scene. Throws GlError or std::invalid_argument.
  VideoFrameRenderer(const Terrain& terrain, const RunTrack& track, const VideoOptions& options);
  ~VideoFrameRenderer();
  VideoFrameRenderer(const VideoFrameRenderer&) = delete;
  VideoFrameRenderer& operator=(const VideoFrameRenderer&) = delete;

  /// Draws the 3-D scene at time t into the context's output. The chase camera moves from its
  /// previous position by `dt_s` of smoothing (0 snaps it behind the tractor).
  void renderScene(double t_s, double dt_s);
  /// Waits for the scene and reads it back (bottom-up RGBA, the context's buffer).
  const std::uint8_t* finishScene();
  /// Flips and converts the scene read by finishScene() (read now if it was not) and draws the
  /// overlay for time t: the frame as top-down BGRA (valid until the next call).
  const cv::Mat& composeFrame(double t_s);
  /// composeFrame's image as BGR for the encoder.
  const cv::Mat& bgrFrame();

  GlContext& context() { return *context_; }
  FieldScene& scene() { return *scene_; }
  const SceneFrame& lastSceneFrame() const { return frame_; }

 private:
  const Terrain& terrain_;
  const RunTrack& track_;
  VideoOptions options_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<FieldScene> scene_;
  VideoOverlay overlay_;
  SceneFrame frame_;
  TrackState now_;
  const std::uint8_t* scene_pixels_ = nullptr;
  bool camera_ready_ = false;
  double camera_yaw_rad_ = 0.0;
  Eigen::Vector2d camera_focus_W_ = Eigen::Vector2d::Zero();
  cv::Mat bgra_, bgr_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// Writes the video of `track` on `terrain` to `path` (an .mp4), one frame every 1/fps seconds of
/// the record from its first sample to its last. Throws std::runtime_error naming the file when
/// the encoder cannot be opened (no FFmpeg backend or no H.264 encoder) or a frame cannot be
/// written.
VideoStats writeVideo(const Terrain& terrain, const RunTrack& track, const VideoOptions& options,
                      const std::string& path);

}  // namespace ft
