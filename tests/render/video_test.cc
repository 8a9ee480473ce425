// A written video decodes (cv::VideoCapture) to the expected frame count and size, as H.264, and
// shows the scene (docs/design.md, section 12; render/video.h).

#include "render/video.h"

#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "tests/render/video_test_support.h"

namespace ft {
namespace {

namespace fs = std::filesystem;

TEST(Video, DecodesToTheExpectedFramesAndSize) {
  const Terrain terrain(testing::paperField());
  const RunTrack track = testing::circleTrack(1.6);  // 1.6 s at 20 fps: 33 frames
  VideoOptions o;
  o.width_px = 320;
  o.height_px = 240;
  o.fps = 20.0;
  const fs::path path =
      fs::temp_directory_path() / ("ft_video_test_" + std::to_string(::getpid()) + ".mp4");
  const VideoStats stats = writeVideo(terrain, track, o, path.string());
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
}

}  // namespace
}  // namespace ft
