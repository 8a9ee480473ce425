#include "render/video_encoder.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/opt.h>
}

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "render/yuv420.h"

namespace ft {
namespace {

std::string avError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

std::string presetList() {
  std::string s;
  for (std::string_view p : kX264Presets) {
    if (!s.empty()) s += ", ";
    s += p;
  }
  return s;
}

}  // namespace

void validate(const EncoderOptions& o) {
  if (o.width_px < 16 || o.height_px < 16 || o.width_px % 2 != 0 || o.height_px % 2 != 0) {
    throw std::invalid_argument("video: width and height must be even and >= 16 px, found " +
                                std::to_string(o.width_px) + "x" + std::to_string(o.height_px));
  }
  if (!(o.fps > 0.0 && o.fps <= 240.0)) {
    throw std::invalid_argument("video: fps must be in (0, 240], found " + std::to_string(o.fps));
  }
  if (!isX264Preset(o.preset)) {
    throw std::invalid_argument("video: --x264-preset must be one of " + presetList() +
                                "; found '" + o.preset + "'");
  }
  if (o.x264_threads < 0 || o.x264_threads > 64) {
    throw std::invalid_argument("video: --x264-threads must be in [0, 64], found " +
                                std::to_string(o.x264_threads));
  }
  if (o.queue_frames < 1 || o.queue_frames > 8) {
    throw std::invalid_argument("video: encoder queue must hold 1 to 8 frames, found " +
                                std::to_string(o.queue_frames));
  }
}

bool isX264Preset(std::string_view name) {
  return std::find(std::begin(kX264Presets), std::end(kX264Presets), name) !=
         std::end(kX264Presets);
}

VideoEncoder::VideoEncoder(const std::string& path, const EncoderOptions& options)
    : path_(path), options_(options) {
  validate(options_);
  // x264 and the muxer report at info level on stderr; only their errors are of use here, and
  // every failure is also reported through the exception below.
  av_log_set_level(AV_LOG_ERROR);
  auto fail = [&](const std::string& what, int code) {
    release();
    throw std::runtime_error("video: " + what + " " + path_ + ": " + avError(code));
  };
  int rc = avformat_alloc_output_context2(&format_, nullptr, "mp4", path_.c_str());
  if (rc < 0 || format_ == nullptr) fail("no MP4 muxer in libavformat for", rc);
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) {
    release();
    throw std::runtime_error("video: this libavcodec has no libx264 encoder; cannot write " +
                             path_);
  }
  stream_ = avformat_new_stream(format_, nullptr);
  codec_ = avcodec_alloc_context3(codec);
  packet_ = av_packet_alloc();
  if (stream_ == nullptr || codec_ == nullptr || packet_ == nullptr) {
    fail("cannot allocate the encoder for", AVERROR(ENOMEM));
  }
  const AVRational rate = av_d2q(options_.fps, 100000);
  codec_->width = options_.width_px;
  codec_->height = options_.height_px;
  codec_->pix_fmt = AV_PIX_FMT_YUV420P;
  codec_->time_base = av_inv_q(rate);
  codec_->framerate = rate;
  codec_->color_range = AVCOL_RANGE_MPEG;
  codec_->colorspace = AVCOL_SPC_SMPTE170M;  // BT.601, as render/yuv420.h converts
  codec_->color_primaries = AVCOL_PRI_SMPTE170M;
  codec_->color_trc = AVCOL_TRC_SMPTE170M;
  codec_->thread_count = options_.x264_threads;
  if (format_->oformat->flags & AVFMT_GLOBALHEADER) codec_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  rc = av_opt_set(codec_->priv_data, "preset", options_.preset.c_str(), 0);
  if (rc < 0) fail("x264 refuses preset '" + options_.preset + "' for", rc);
  rc = avcodec_open2(codec_, codec, nullptr);
  if (rc < 0) fail("cannot open x264 (libavcodec) for", rc);
  rc = avcodec_parameters_from_context(stream_->codecpar, codec_);
  if (rc < 0) fail("cannot set the stream parameters of", rc);
  stream_->time_base = codec_->time_base;
  stream_->avg_frame_rate = rate;
  rc = avio_open(&format_->pb, path_.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) fail("cannot open", rc);
  AVDictionary* mux = nullptr;
  av_dict_set(&mux, "movflags", "+faststart", 0);
  rc = avformat_write_header(format_, &mux);
  av_dict_free(&mux);
  if (rc < 0) fail("cannot write the MP4 header of", rc);
  header_written_ = true;

  const int slots = options_.threaded ? options_.queue_frames : 1;
  for (int i = 0; i < slots; ++i) {
    AVFrame* f = av_frame_alloc();
    if (f == nullptr) fail("cannot allocate a frame for", AVERROR(ENOMEM));
    slots_.push_back(f);
    f->format = AV_PIX_FMT_YUV420P;
    f->width = options_.width_px;
    f->height = options_.height_px;
    rc = av_frame_get_buffer(f, 0);
    if (rc < 0) fail("cannot allocate a frame for", rc);
  }
  if (options_.threaded) worker_ = std::thread([this] { work(); });
}

VideoEncoder::~VideoEncoder() {
  try {
    close();
  } catch (const std::exception&) {  // reported by close() to a caller that asks
  }
}

void VideoEncoder::release() {
  for (AVFrame*& f : slots_) av_frame_free(&f);
  slots_.clear();
  av_packet_free(&packet_);
  avcodec_free_context(&codec_);
  if (format_ != nullptr) {
    if (format_->pb != nullptr) avio_closep(&format_->pb);
    avformat_free_context(format_);
    format_ = nullptr;
  }
  stream_ = nullptr;
}

void VideoEncoder::encode(AVFrame* frame) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  int rc = avcodec_send_frame(codec_, frame);
  if (rc < 0)
    throw std::runtime_error("video: x264 cannot encode a frame of " + path_ + ": " + avError(rc));
  for (;;) {
    rc = avcodec_receive_packet(codec_, packet_);
    if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) break;
    if (rc < 0)
      throw std::runtime_error("video: x264 cannot encode a frame of " + path_ + ": " +
                               avError(rc));
    av_packet_rescale_ts(packet_, codec_->time_base, stream_->time_base);
    packet_->stream_index = stream_->index;
    rc = av_interleaved_write_frame(format_, packet_);  // takes the packet's data
    if (rc < 0)
      throw std::runtime_error("video: cannot write a frame to " + path_ + ": " + avError(rc));
  }
  const double s = std::chrono::duration<double>(Clock::now() - start).count();
  std::lock_guard<std::mutex> lock(mutex_);
  encode_s_ += s;
}

void VideoEncoder::work() {
  const int n = static_cast<int>(slots_.size());
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return queued_ > 0 || stop_; });
    if (queued_ == 0) return;  // stopped, and every queued frame encoded
    AVFrame* f = slots_[static_cast<std::size_t>(head_)];
    const bool skip = !error_.empty();  // after an error the rest is dropped
    lock.unlock();
    std::string error;
    if (!skip) {
      try {
        encode(f);
      } catch (const std::runtime_error& e) {
        error = e.what();
      }
    }
    lock.lock();
    if (error_.empty()) error_ = error;
    head_ = (head_ + 1) % n;
    --queued_;
    changed_.notify_all();
  }
}

void VideoEncoder::submitBgra(const std::uint8_t* bgra, int stride_bytes) {
  if (closed_) throw std::logic_error("video: submitBgra after close");
  const int n = static_cast<int>(slots_.size());
  int slot = 0;
  if (worker_.joinable()) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return queued_ < n || !error_.empty(); });
    if (!error_.empty()) throw std::runtime_error(error_);
    slot = (head_ + queued_) % n;
  }
  AVFrame* f = slots_[static_cast<std::size_t>(slot)];
  // A no-op unless the encoder still holds a reference to the slot's buffer.
  int rc = av_frame_make_writable(f);
  if (rc < 0)
    throw std::runtime_error("video: cannot reuse a frame of " + path_ + ": " + avError(rc));
  bgraToYuv420(
      bgra, stride_bytes, options_.width_px, options_.height_px,
      {f->data[0], f->data[1], f->data[2], f->linesize[0], f->linesize[1], f->linesize[2]});
  f->pts = next_pts_++;
  ++submitted_;
  if (!worker_.joinable()) {
    encode(f);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++queued_;
  }
  changed_.notify_all();
}

void VideoEncoder::close() {
  if (closed_) return;
  closed_ = true;
  if (worker_.joinable()) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    worker_.join();
  }
  std::string error = error_;
  if (error.empty() && codec_ != nullptr) {
    try {
      encode(nullptr);
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  if (error.empty() && header_written_) {
    const int rc = av_write_trailer(format_);  // and, with faststart, moves the moov atom
    if (rc < 0) error = "video: cannot finish " + path_ + ": " + avError(rc);
  }
  if (format_ != nullptr && format_->pb != nullptr) {
    const int rc = avio_closep(&format_->pb);
    if (rc < 0 && error.empty()) error = "video: cannot close " + path_ + ": " + avError(rc);
  }
  release();
  if (!error.empty()) throw std::runtime_error(error);
}

double VideoEncoder::encodeSeconds() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return encode_s_;
}

}  // namespace ft
