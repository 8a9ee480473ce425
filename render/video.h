#pragma once
// The video of a recorded run (docs/design.md, section 12): for every frame, the 3-D scene
// (render/field_scene.h) at the interpolated record (render/run_track.h), seen by a chase camera
// that follows smoothly, then the Cairo overlay (render/video_overlay.h), encoded to H.264 MP4
// through libavcodec's libx264 (render/video_encoder.h). Rendering reads the record only: it never
// runs inside the simulation loop.
//
// Pixels, once per frame: the context's bottom-up RGBA is flipped and converted in one pass into
// a top-down BGRA image (Cairo's ARGB32 layout on little-endian machines), the overlay is drawn
// on it in place, and the encoder converts it to yuv420p. Every buffer is allocated once.
//
// Three stages overlap: the calling thread, which holds the GL context, draws frame i+2 while a
// compose thread flips, blends and overlays frame i+1 (from a copy of its pixels) and the
// encoder's worker thread (VideoEncoder, a ring of `encoder_queue_frames` frames) encodes frame
// i. x264's threads wait on each other and on its lookahead for part of every frame, llvmpipe's
// wait for the calling thread's vertex work, and the compose is single-threaded; overlapped,
// each fills the others' idle time (docs/results.md has the figures). The frames and the file are
// the same as with every stage in one loop.
//
// Threads: llvmpipe and x264 each start threads per core. With `single_thread` (batches, where
// every core runs a simulation already) LP_NUM_THREADS=1 is set before the context is made and
// x264 runs one thread; a process whose environment already says LP_NUM_THREADS=1 (a batch's
// child) is treated the same, and every stage runs in one loop on the calling thread.

#include <opencv2/core.hpp>

#include <cairo.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/field_scene.h"
#include "render/gl_context.h"
#include "render/run_track.h"
#include "render/video_encoder.h"
#include "render/video_overlay.h"
#include "terrain/terrain.h"

namespace ft {

struct VideoOptions {
  int width_px = 1280;  ///< [px], even, in [16, 8192]
  int height_px = 720;  ///< [px], even, in [16, 8192]
  double fps = 25.0;    ///< frames per second of video = of simulated time, in (0, 240]
  GlBackend backend = GlBackend::kOsMesa;
  /// Multisampling, samples per pixel (1 = none). On llvmpipe even 2 samples cost more than
  /// twice a 1-sample frame (measured at 1280x720: 70 ms against 27 ms), so the default is 1
  /// sample and the edge blend below.
  int msaa_samples = 1;
  /// The FXAA-style edge blend on the CPU as the frame is flipped (flipToBgraAntiAliased), about
  /// 2 ms a 1280x720 frame.
  bool edge_antialiasing = true;
  bool single_thread = false;  ///< one thread each for llvmpipe and x264 (see above)
  /// Compose on a thread of its own while the next scene draws (see above); ignored, and every
  /// stage in one loop, with `single_thread`.
  bool compose_thread = true;
  double camera_lag_s = 0.8;  ///< time constant of the chase camera's heading [s], >= 0
  /// x264's preset (one of kX264Presets): the encoder's speed against the file's size.
  std::string x264_preset = EncoderOptions().preset;
  int x264_threads = 0;          ///< x264's threads, 0 = x264 chooses (1.5 per core)
  int encoder_queue_frames = 2;  ///< frames between the renderer and the encoder, in [1, 8]
  TractorGeometry tractor;       ///< the drawn tractor (wheelbase and antenna from the scenario)
};

/// The context's bottom-up RGBA (readPixels) flipped into the top-down BGRA image `bgra` (height x
/// width CV_8UC4, allocated by the caller) with opaque alpha, in one pass.
void flipToBgra(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra);
/// As flipToBgra, and anti-aliased: an edge blend after FXAA's idea (video.cc says how) that
/// smooths the stair steps of a 1-sample frame. `luma` is scratch space, kept between calls.
void flipToBgraAntiAliased(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra,
                           std::vector<std::uint8_t>& luma);

/// Throws std::invalid_argument naming the option when one is out of range (the preset: naming
/// `--x264-preset` and the presets).
void validate(const VideoOptions& o);

/// The encoder's options for `o`: one x264 thread and no worker with `single_thread` or
/// LP_NUM_THREADS=1 in the environment (see above).
EncoderOptions encoderOptions(const VideoOptions& o);

/// Wall time spent in each part of the frame path [s].
struct VideoStats {
  int frames = 0;
  double scene_s = 0.0;    ///< GL drawing and readback, on the calling thread
  double overlay_s = 0.0;  ///< flip and convert, Cairo overlay, yuv420p conversion (and any wait
                           ///< for a free encoder slot), on the compose thread when there is one
  double encode_s = 0.0;   ///< x264 and the muxer, on the encoder's thread (overlaps the rest)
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
  /// Flips and converts the scene read by finishScene() (read now if it was not), with the edge
  /// blend when the options ask for it, and draws the overlay for time t: the frame as top-down
  /// BGRA (valid until the next call).
  const cv::Mat& composeFrame(double t_s);
  /// As composeFrame(t_s), for a copy of an earlier scene's pixels and sceneState(). It touches
  /// no GL state, so one other thread may call it while this thread draws the next scene; never
  /// two calls of either composeFrame at once.
  const cv::Mat& composeFrame(const std::uint8_t* pixels, const TrackState& now, double t_s);
  /// The record's state at the time of the last renderScene().
  const TrackState& sceneState() const { return now_; }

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
  cv::Mat bgra_;
  std::vector<std::uint8_t> luma_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// Writes the video of `track` on `terrain` to `path` (an .mp4), one frame every 1/fps seconds of
/// the record from its first sample to its last. Throws std::invalid_argument for an option out of
/// range, std::runtime_error naming the file and libav's reason when the encoder cannot be opened
/// or a frame cannot be encoded or written (the file is then incomplete: the caller removes it).
VideoStats writeVideo(const Terrain& terrain, const RunTrack& track, const VideoOptions& options,
                      const std::string& path);

}  // namespace ft
