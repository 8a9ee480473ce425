// A written video is an H.264 MP4 (yuv420p, the moov atom first) with the expected frame count and
// size as libavformat probes it, decodes (cv::VideoCapture, a second reader) to those frames and
// shows the scene; a preset x264 does not have is refused naming the option (docs/design.md,
// section 12; render/video.h, render/video_encoder.h).

#include "render/video.h"

#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

#include "tests/render/video_test_support.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

fs::path tempVideo(const std::string& name) {
  return fs::temp_directory_path() /
         ("ft_video_test_" + name + "_" + std::to_string(::getpid()) + ".mp4");
}

/// What libavformat finds in a file: its container, its one video stream, and the packets read.
struct Probe {
  std::string format;  ///< the demuxer's names, e.g. "mov,mp4,m4a,3gp,3g2,mj2"
  int streams = 0;
  AVCodecID codec = AV_CODEC_ID_NONE;
  int width = 0, height = 0;
  int pix_fmt = -1;
  double fps = 0.0;
  std::int64_t packets = 0;
};

Probe probe(const fs::path& path) {
  Probe p;
  AVFormatContext* f = nullptr;
  if (avformat_open_input(&f, path.c_str(), nullptr, nullptr) < 0) return p;
  if (avformat_find_stream_info(f, nullptr) >= 0) {
    p.format = f->iformat->name;
    p.streams = static_cast<int>(f->nb_streams);
    const AVStream* s = f->streams[0];
    p.codec = s->codecpar->codec_id;
    p.width = s->codecpar->width;
    p.height = s->codecpar->height;
    p.pix_fmt = s->codecpar->format;
    p.fps = av_q2d(s->avg_frame_rate);
    AVPacket* pkt = av_packet_alloc();
    while (av_read_frame(f, pkt) >= 0) {
      if (pkt->stream_index == 0) ++p.packets;
      av_packet_unref(pkt);
    }
    av_packet_free(&pkt);
  }
  avformat_close_input(&f);
  return p;
}

/// Offset of the first top-level MP4 box of `type` in the file, or -1.
std::int64_t boxOffset(const fs::path& path, const std::string& type) {
  std::ifstream in(path, std::ios::binary);
  std::int64_t at = 0;
  unsigned char head[8];
  while (in.read(reinterpret_cast<char*>(head), 8)) {
    const std::int64_t size =
        (std::int64_t{head[0]} << 24) | (head[1] << 16) | (head[2] << 8) | head[3];
    if (std::string(reinterpret_cast<char*>(head) + 4, 4) == type) return at;
    if (size < 8) return -1;  // 64-bit or to-the-end sizes: not written for boxes before mdat
    at += size;
    in.seekg(at);
  }
  return -1;
}

/// Writes the video of 1.6 s of a circle drive at 320x240 and 20 fps (33 frames) to `path`.
VideoStats writeCircleVideo(const fs::path& path) {
  const Terrain terrain(testing::paperField());
  const RunTrack track = testing::circleTrack(1.6);
  VideoOptions o;
  o.width_px = 320;
  o.height_px = 240;
  o.fps = 20.0;
  return writeVideo(terrain, track, o, path.string());
}

TEST(Video, IsAnH264Mp4WithTheExpectedFramesAndSizeAsLibavformatProbesIt) {
  const fs::path path = tempVideo("probe");
  EXPECT_EQ(writeCircleVideo(path).frames, 33);
  const Probe p = probe(path);
  EXPECT_NE(p.format.find("mp4"), std::string::npos) << p.format;
  EXPECT_EQ(p.streams, 1);
  EXPECT_EQ(p.codec, AV_CODEC_ID_H264) << avcodec_get_name(p.codec);
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 240);
  EXPECT_EQ(p.pix_fmt, AV_PIX_FMT_YUV420P);
  EXPECT_NEAR(p.fps, 20.0, 1e-6);
  EXPECT_EQ(p.packets, 33);
  // Faststart: the index (moov) precedes the frames (mdat), so a player starts before the end.
  const std::int64_t moov = boxOffset(path, "moov"), mdat = boxOffset(path, "mdat");
  EXPECT_GE(moov, 0);
  EXPECT_GT(mdat, moov);
  fs::remove(path);
}

TEST(Video, RefusesAPresetX264DoesNotHaveNamingTheOption) {
  VideoOptions o;
  o.x264_preset = "turbo";
  try {
    validate(o);
    ADD_FAILURE() << "preset 'turbo' accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--x264-preset"), std::string::npos) << m;
    EXPECT_NE(m.find("'turbo'"), std::string::npos) << m;
    EXPECT_NE(m.find("veryfast"), std::string::npos) << m;
  }
  // The encoder refuses it too, before it creates the file.
  EncoderOptions e;
  e.width_px = 64;
  e.height_px = 48;
  e.preset = "turbo";
  const fs::path path = tempVideo("preset");
  EXPECT_THROW(VideoEncoder(path.string(), e), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
  for (std::string_view name : kX264Presets) {
    o.x264_preset = std::string(name);
    EXPECT_NO_THROW(validate(o)) << name;
  }
}

TEST(Video, AFileThatCannotBeOpenedIsAnErrorNamingIt) {
  EncoderOptions e;
  e.width_px = 64;
  e.height_px = 48;
  const std::string path = "/nonexistent_ft_dir/video.mp4";
  try {
    VideoEncoder encoder(path, e);
    ADD_FAILURE() << "opened " << path;
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find(path), std::string::npos) << err.what();
  }
}

TEST(Video, EncodesTheSameFramesWithAndWithoutTheWorker) {
  // Every submitted frame reaches the file whether the worker or the caller encodes it, whatever
  // the ring's size.
  std::vector<std::uint8_t> bgra(64 * 48 * 4);
  for (const auto& [threaded, queue] :
       {std::pair{false, 1}, std::pair{true, 1}, std::pair{true, 3}}) {
    EncoderOptions e;
    e.width_px = 64;
    e.height_px = 48;
    e.threaded = threaded;
    e.queue_frames = queue;
    const fs::path path = tempVideo("ring");
    {
      VideoEncoder encoder(path.string(), e);
      for (int i = 0; i < 40; ++i) {
        std::fill(bgra.begin(), bgra.end(), static_cast<std::uint8_t>(6 * i));
        encoder.submitBgra(bgra.data(), 64 * 4);
      }
      encoder.close();
      EXPECT_EQ(encoder.framesSubmitted(), 40);
    }
    EXPECT_EQ(probe(path).packets, 40) << "threaded " << threaded << ", queue " << queue;
    fs::remove(path);
  }
}

TEST(Video, TheComposeThreadWritesTheFileOfTheSingleLoop) {
  // The pipeline composes frame i on its own thread while frame i+1 draws; the frames, and with
  // them x264's output, must be those of the loop that does one thing after the other.
  const Terrain terrain(testing::paperField());
  const RunTrack track = testing::circleTrack(1.6);
  std::string bytes[2];
  for (int pipelined = 0; pipelined < 2; ++pipelined) {
    VideoOptions o;
    o.width_px = 320;
    o.height_px = 240;
    o.fps = 20.0;
    o.compose_thread = pipelined == 1;
    const fs::path path = tempVideo("pipeline" + std::to_string(pipelined));
    EXPECT_EQ(writeVideo(terrain, track, o, path.string()).frames, 33);
    std::ifstream in(path, std::ios::binary);
    bytes[pipelined].assign(std::istreambuf_iterator<char>(in), {});
    fs::remove(path);
  }
  ASSERT_GT(bytes[0].size(), 1000u);
  EXPECT_TRUE(bytes[0] == bytes[1]) << "the files differ: " << bytes[0].size() << " and "
                                    << bytes[1].size() << " bytes";
}

TEST(Video, DecodesToTheExpectedFramesAndSize) {
  const fs::path path = tempVideo("decode");
  const VideoStats stats = writeCircleVideo(path);
  EXPECT_EQ(stats.frames, 33);
  EXPECT_NE(stats.renderer.find("llvmpipe"), std::string::npos) << stats.renderer;

  cv::VideoCapture cap(path.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(cap.isOpened()) << "cannot decode " << path;
  const int fourcc = static_cast<int>(cap.get(cv::CAP_PROP_FOURCC));
  const std::string codec{static_cast<char>(fourcc & 0xff), static_cast<char>((fourcc >> 8) & 0xff),
                          static_cast<char>((fourcc >> 16) & 0xff),
                          static_cast<char>((fourcc >> 24) & 0xff)};
  EXPECT_TRUE(codec == "avc1" || codec == "h264" || codec == "H264") << "codec " << codec;
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 20.0, 1e-6);
  int frames = 0;
  cv::Mat frame, middle;
  while (cap.read(frame)) {
    ASSERT_EQ(frame.cols, 320);
    ASSERT_EQ(frame.rows, 240);
    if (frames == 16) middle = frame.clone();
    ++frames;
  }
  EXPECT_EQ(frames, 33);
  ASSERT_FALSE(middle.empty());
  // Through the codec the frame still shows sky at the top (blue over red, BGR order) and green
  // ground at the bottom left, away from the overlay.
  const cv::Vec3b sky = middle.at<cv::Vec3b>(4, 160), ground = middle.at<cv::Vec3b>(232, 8);
  EXPECT_GT(sky[0], sky[2] + 30) << "sky " << sky;
  EXPECT_GT(ground[1], ground[2] + 15) << "ground " << ground;
  fs::remove(path);
}

TEST(Video, RefusesAnOddSize) {
  VideoOptions o;
  o.width_px = 321;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o.width_px = 320;
  o.fps = 0.0;
  EXPECT_THROW(validate(o), std::invalid_argument);
  o.fps = 25.0;
  o.encoder_queue_frames = 0;
  EXPECT_THROW(validate(o), std::invalid_argument);
}

}  // namespace
}  // namespace ft
