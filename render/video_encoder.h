#pragma once
// An H.264 MP4 file written through libavcodec's libx264 encoder and libavformat's MP4 muxer
// (docs/design.md, section 12), frame by frame from top-down BGRA images, the layout the overlay
// is drawn in.
//
// Per frame, on the caller's thread: the BGRA image is converted (render/yuv420.h) into the next
// free slot of a small ring of yuv420p frames (BT.601, limited range, flagged so in the stream);
// the slot is queued. On the encoder's worker thread: each queued slot is handed to x264 and the
// packets that come out are written to the file. Rendering thus overlaps encoding; with the ring
// full the caller waits for the oldest slot. The slots are allocated once; libav allocates the
// packets it returns.
//
// The file: ISO MP4 with the moov atom moved to the front once the file is written (faststart),
// so players and browsers can start it before it is fully read; H.264 at x264's preset
// (`EncoderOptions::preset`), yuv420p, one frame every 1/fps s.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

struct AVCodecContext;
struct AVFormatContext;
struct AVFrame;
struct AVPacket;
struct AVStream;

namespace ft {

/// x264's presets, fastest first (x264 --help).
inline constexpr std::string_view kX264Presets[] = {"ultrafast", "superfast", "veryfast", "faster",
                                                    "fast",      "medium",    "slow",     "slower",
                                                    "veryslow",  "placebo"};

/// Whether `name` is one of kX264Presets.
bool isX264Preset(std::string_view name);

struct EncoderOptions {
  int width_px = 1280;  ///< [px], even
  int height_px = 720;  ///< [px], even
  double fps = 25.0;    ///< frames per second, in (0, 240]
  /// x264's speed/size trade-off, one of kX264Presets; the default is the fastest, the one with
  /// which the whole path reaches 60 frames/s at 1280x720 on 2 cores (docs/results.md).
  std::string preset = "ultrafast";
  /// x264's threads; 0 lets x264 choose (1.5 per core).
  int x264_threads = 0;
  /// Encode on a worker thread (true) or inside submitBgra (false, for a process whose every core
  /// runs something else already).
  bool threaded = true;
  /// Slots in the ring between the caller and the worker, in [1, 8].
  int queue_frames = 2;
};

/// Throws std::invalid_argument naming the option (the command line's name where it has one) when
/// one is out of range.
void validate(const EncoderOptions& o);

class VideoEncoder {
 public:
  /// Opens `path` and writes the MP4 header. Throws std::invalid_argument naming the option for
  /// an option out of range, std::runtime_error naming the file and libav's reason when the
  /// encoder or the file cannot be opened.
  VideoEncoder(const std::string& path, const EncoderOptions& options);
  /// Finishes the file when close() was not called (errors are then lost).
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  /// Converts the top-down BGRA image (width x height pixels, `stride_bytes` a row) into a free
  /// slot, waiting for one, and queues it. Throws std::runtime_error when an earlier frame could
  /// not be encoded or written.
  void submitBgra(const std::uint8_t* bgra, int stride_bytes);
  /// Encodes every queued frame, drains the encoder and finishes the file (its trailer, then the
  /// faststart move). Throws std::runtime_error naming the file and libav's reason on failure;
  /// the file is then incomplete and the caller removes it.
  void close();
  /// Time spent in the encoder and the muxer so far [s] (complete after close()).
  double encodeSeconds() const;
  /// Frames handed to the encoder so far.
  int framesSubmitted() const { return submitted_; }

 private:
  void work();
  void encode(AVFrame* frame);  // nullptr drains; throws std::runtime_error
  void release();

  std::string path_;
  EncoderOptions options_;
  AVFormatContext* format_ = nullptr;
  AVCodecContext* codec_ = nullptr;
  AVStream* stream_ = nullptr;
  AVPacket* packet_ = nullptr;
  std::vector<AVFrame*> slots_;
  std::int64_t next_pts_ = 0;
  int submitted_ = 0;
  // The ring: slots [head_, head_ + queued_) are queued, oldest first.
  int head_ = 0, queued_ = 0;
  bool stop_ = false, closed_ = false, header_written_ = false;
  std::string error_;  // the first encoding error, set by the worker
  double encode_s_ = 0.0;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::thread worker_;
};

}  // namespace ft
