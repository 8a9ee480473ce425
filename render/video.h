#pragma once
// The video of a recorded run (docs/design.md, section 12): for every frame, the 3-D scene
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
// Encoding runs on a worker thread (VideoEncoder), double-buffered: frame i encodes while frame
// i+1 renders. x264's threads wait on each other and on its lookahead for part of every frame,
// and llvmpipe's wait for the main thread's vertex work; overlapped, each fills the other's idle
// time (measured at 1280x720 on 2 loaded cores: 49 ms a frame against 68 ms in the loop, for the
// same CPU time).
//
// x264 runs at its default preset (medium): OpenCV 4.6's FFmpeg writer does not hand
// OPENCV_FFMPEG_WRITER_OPTIONS to the codec (x264's log shows the same settings with
// "preset;ultrafast"), so no preset is set here.
//
// Threads: llvmpipe, OpenCV and x264 each start a thread per core. With `single_thread` (batches,
// where every core runs a simulation already) LP_NUM_THREADS=1 is set before the context is made
// and cv::setNumThreads(1) is called; a process whose environment already says LP_NUM_THREADS=1
// (a batch's child) is treated the same, and frames are encoded in the loop, without the worker.

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include <cairo.h>

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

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
  /// Multisampling, samples per pixel (1 = none). On llvmpipe even 2 samples cost more than
  /// twice a 1-sample frame (measured at 1280x720: 70 ms against 27 ms), so the default is 1
  /// sample and the edge blend below.
  int msaa_samples = 1;
  /// The FXAA-style edge blend on the CPU as the frame is flipped (flipToBgraAntiAliased), about
  /// 2 ms a 1280x720 frame.
  bool edge_antialiasing = true;
  bool single_thread = false;  ///< one thread each for llvmpipe and OpenCV (see above)
  double camera_lag_s = 0.8;   ///< time constant of the chase camera's heading [s], >= 0
  TractorGeometry tractor;     ///< the drawn tractor (wheelbase and antenna from the scenario)
};

/// The context's bottom-up RGBA (readPixels) flipped into the top-down BGRA image `bgra` (height x
/// width CV_8UC4, allocated by the caller) with opaque alpha, in one pass.
void flipToBgra(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra);
/// As flipToBgra, and anti-aliased: an edge blend after FXAA's idea (video.cc says how) that
/// smooths the stair steps of a 1-sample frame. `luma` is scratch space, kept between calls.
void flipToBgraAntiAliased(const std::uint8_t* rgba, int width, int height, cv::Mat& bgra,
                           std::vector<std::uint8_t>& luma);

/// Throws std::invalid_argument naming the option when one is out of range.
void validate(const VideoOptions& o);

/// Wall time spent in each part of the frame path [s].
struct VideoStats {
  int frames = 0;
  double scene_s = 0.0;    ///< GL drawing and readback
  double overlay_s = 0.0;  ///< flip and convert, Cairo overlay, BGR conversion (and any wait for
                           ///< a free encoder buffer)
  double encode_s = 0.0;   ///< cv::VideoWriter::write, on the encoder's thread (overlaps the rest)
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
  /// composeFrame's image as BGR for the encoder.
  const cv::Mat& bgrFrame();
  /// composeFrame's image as BGR into `bgr` (allocated once, width x height CV_8UC3).
  void bgrFrame(cv::Mat& bgr) const;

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
  std::vector<std::uint8_t> luma_;
  cairo_surface_t* surface_ = nullptr;
  cairo_t* cr_ = nullptr;
};

/// An H.264 MP4 file written through cv::VideoWriter (FFmpeg backend, fourcc avc1), frame by frame,
/// on a worker thread with two BGR buffers: the caller fills frame(), hands it over with submit()
/// and fills the other buffer while the first one encodes. Without a worker (`threaded` false)
/// submit() encodes at once. Nothing is allocated per frame.
class VideoEncoder {
 public:
  /// Opens `path`. Throws std::runtime_error naming it when the encoder cannot be opened (no
  /// FFmpeg backend or no H.264 encoder).
  VideoEncoder(const std::string& path, int width_px, int height_px, double fps,
               bool threaded = true);
  /// Finishes the file when close() was not called (errors are then lost).
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// The buffer to fill with the next frame (BGR, width x height); waits until the worker has
  /// finished with it. Throws std::runtime_error when an earlier frame could not be written.
  cv::Mat& frame();
  /// Queues frame() for encoding.
  void submit();
  /// Encodes every queued frame and closes the file. Throws std::runtime_error when a frame could
  /// not be written.
  void close();
  /// Time spent in cv::VideoWriter::write so far [s] (complete after close()).
  double encodeSeconds() const;

 private:
  void work();
  double write(cv::Mat& m);  // seconds it took

  std::string path_;
  cv::VideoWriter writer_;
  cv::Mat slots_[2];
  bool filled_[2] = {false, false};
  int next_ = 0;  // the slot frame() returns
  bool stop_ = false, failed_ = false, closed_ = false;
  double encode_s_ = 0.0;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread worker_;
};

/// Writes the video of `track` on `terrain` to `path` (an .mp4), one frame every 1/fps seconds of
/// the record from its first sample to its last. Throws std::runtime_error naming the file when
/// the encoder cannot be opened (no FFmpeg backend or no H.264 encoder) or a frame cannot be
/// written.
VideoStats writeVideo(const Terrain& terrain, const RunTrack& track, const VideoOptions& options,
                      const std::string& path);

}  // namespace ft
