// What the renderer links and loads (docs/design.md, section 12): never libGL or libOpenGL beside
// OSMesa (every frame would be black and glGetString NULL), no libEGL on the OSMesa path (it is
// dlopen'ed by the egl backend only), of OpenCV only core (the encoder is libavcodec's, not
// OpenCV's videoio), libavcodec and libavformat, and llvmpipe (or softpipe) as GL_RENDERER. This
// binary links ft_video as fieldtrack does and creates only OSMesa contexts.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <string>

#include "render/gl_context.h"
#include "render/video.h"
#include "tests/render/video_test_support.h"

namespace ft {
namespace {

/// File names of the shared objects mapped into this process.
std::set<std::string> loadedLibraries() {
  std::set<std::string> out;
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const std::size_t slash = line.rfind('/');
    if (slash != std::string::npos && line.find(".so", slash) != std::string::npos) {
      out.insert(line.substr(slash + 1));
    }
  }
  return out;
}

bool anyStartsWith(const std::set<std::string>& libs, const std::string& prefix) {
  for (const std::string& l : libs) {
    if (l.compare(0, prefix.size(), prefix) == 0) return true;
  }
  return false;
}

TEST(GlLinking, OsMesaFramesAreDrawnWithoutLibGlOrLibOpenGl) {
  // The frame path, as `fieldtrack video` runs it: scene, then flip and overlay.
  const Terrain terrain(testing::paperField());
  const RunTrack track = testing::circleTrack(1.0);
  VideoOptions o;
  o.width_px = 64;
  o.height_px = 64;
  VideoFrameRenderer r(terrain, track, o);
  r.renderScene(0.5, 0.0);
  const cv::Scalar mean = cv::mean(r.composeFrame(0.5));  // B, G, R, A
  EXPECT_GT(mean[0] + mean[1] + mean[2], 150.0) << "the frame is (nearly) black";
  GlContext* ctx = &r.context();

  const std::set<std::string> libs = loadedLibraries();
  EXPECT_TRUE(anyStartsWith(libs, "libOSMesa.so"));
  EXPECT_FALSE(anyStartsWith(libs, "libGL.so")) << "libGL is loaded beside OSMesa";
  EXPECT_FALSE(anyStartsWith(libs, "libOpenGL.so")) << "libOpenGL is loaded beside OSMesa";
  EXPECT_FALSE(anyStartsWith(libs, "libEGL.so")) << "libEGL is loaded on the OSMesa path";
  EXPECT_FALSE(anyStartsWith(libs, "libopencv_highgui")) << "OpenCV's highgui is linked";
  EXPECT_FALSE(anyStartsWith(libs, "libopencv_videoio")) << "OpenCV's videoio is linked";
  for (const char* m : {"libopencv_core", "libavcodec", "libavformat"}) {
    EXPECT_TRUE(anyStartsWith(libs, m)) << m << " is not loaded";
  }
  const std::string renderer = ctx->renderer();
  EXPECT_TRUE(renderer.find("llvmpipe") != std::string::npos ||
              renderer.find("softpipe") != std::string::npos)
      << "GL_RENDERER is '" << renderer << "', not the software rasterizer";
  // Mesa answers a request for 3.3 core with the newest core profile it has.
  const std::string version = gl::glString(ctx->api(), GL_VERSION);
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(version.c_str(), "%d.%d", &major, &minor), 2) << version;
  EXPECT_GE(major * 10 + minor, 33) << "GL_VERSION is '" << version << "'";
  EXPECT_NE(version.find("Core Profile"), std::string::npos) << "GL_VERSION is '" << version << "'";
}

}  // namespace
}  // namespace ft
