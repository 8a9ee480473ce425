// The 3-D scene with a known camera and tractor pose, on both GL backends: where the tractor's
// bonnet, the sky and the ground must be, the frame has their colours (docs/design.md, section 12).

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <ostream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

#include "render/field_scene.h"
#include "render/gl_context.h"
#include "render/video.h"

namespace ft {
namespace {

constexpr int kWidth = 320, kHeight = 180;

struct Rgb {
  int r, g, b;
};

std::ostream& operator<<(std::ostream& os, const Rgb& c) {
  return os << "(" << c.r << ", " << c.g << ", " << c.b << ")";
}

/// The pixel at column x, row y counted from the top, of a bottom-up RGBA image.
Rgb pixel(const std::uint8_t* rgba, int x, int y_from_top) {
  const std::uint8_t* p =
      rgba + (static_cast<std::size_t>(kHeight - 1 - y_from_top) * kWidth + x) * 4;
  return {p[0], p[1], p[2]};
}

bool mapped(const std::string& library_prefix) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const std::size_t slash = line.rfind('/');
    if (slash != std::string::npos &&
        line.compare(slash + 1, library_prefix.size(), library_prefix) == 0) {
      return true;
    }
  }
  return false;
}

/// A flat field of one soil, no bumps, centred on the origin.
Terrain flatField(SoilType soil) {
  TerrainOptions o;
  o.size_x_m = 40.0;
  o.size_y_m = 40.0;
  o.centre_x_m = 0.0;
  o.centre_y_m = 0.0;
  o.bump_rms_m = 0.0;
  o.base_soil = soil;
  return Terrain(o);
}

/// The camera 8 m to the right of the tractor (which heads east), looking at its bonnet.
SceneFrame sideView(const Terrain& terrain, const TractorModel& model, double tractor_x_m) {
  SceneFrame f;
  f.tractor = placeOnTerrain(terrain, model.geometry(), tractor_x_m, 0.0, 0.0, 0.0, 0.0);
  f.camera.eye_W = Eigen::Vector3d(0.9, -8.0, 1.5);
  f.camera.target_W = Eigen::Vector3d(0.9, 0.0, 0.75);
  return f;
}

class SceneTest : public ::testing::TestWithParam<GlBackend> {
 protected:
  void SetUp() override {
    try {
      context_ = createGlContext({GetParam(), kWidth, kHeight});
    } catch (const GlError& e) {
      // Only a machine without the backend's libraries gets here; the reason is printed.
      if (GetParam() == GlBackend::kEgl)
        GTEST_SKIP() << "EGL surfaceless unavailable: " << e.what();
      FAIL() << e.what();
    }
  }
  std::unique_ptr<GlContext> context_;
};

TEST_P(SceneTest, RendererIsTheSoftwareRasterizer) {
  const std::string r = context_->renderer();
  EXPECT_TRUE(r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos)
      << "GL_RENDERER is '" << r << "'";
  EXPECT_FALSE(mapped("libGL.so")) << "libGL is loaded beside the renderer";
  EXPECT_FALSE(mapped("libOpenGL.so")) << "libOpenGL is loaded beside the renderer";
}

TEST_P(SceneTest, TractorSkyAndGroundHaveTheirColours) {
  const Terrain terrain = flatField(SoilType::kWetGrass);
  FieldScene scene(*context_, terrain);
  scene.render(sideView(terrain, scene.tractor(), 0.0));
  const std::uint8_t* img = scene.readPixels();
  // The image centre looks at the bonnet's right side: red, lit by the sun from the south-east.
  const Rgb bonnet = pixel(img, kWidth / 2, kHeight / 2);
  EXPECT_GT(bonnet.r, 90) << bonnet;
  EXPECT_GT(bonnet.r, 3 * bonnet.g) << bonnet;
  EXPECT_GT(bonnet.r, 3 * bonnet.b) << bonnet;
  // The top rows look 15-20° above the horizon: sky blue, brighter in blue than in red.
  const Rgb sky = pixel(img, kWidth / 2, 2);
  EXPECT_GT(sky.b, 180) << sky;
  EXPECT_GT(sky.b, sky.r + 30) << sky;
  // The bottom rows see the wet grass 3 m in front of the camera: green.
  const Rgb ground = pixel(img, kWidth / 2, kHeight - 3);
  EXPECT_GT(ground.g, 60) << ground;
  EXPECT_GT(ground.g, ground.r + 30) << ground;
  EXPECT_GT(ground.g, ground.b + 30) << ground;
}

TEST_P(SceneTest, TheTractorIsDrawnWhereItsPoseIs) {
  const Terrain terrain = flatField(SoilType::kWetGrass);
  FieldScene scene(*context_, terrain);
  // Moved 6 m east, the bonnet leaves the image centre, which then sees the ground behind it.
  scene.render(sideView(terrain, scene.tractor(), 6.0));
  const Rgb centre = pixel(scene.readPixels(), kWidth / 2, kHeight / 2);
  EXPECT_GT(centre.g, centre.r) << centre;
}

TEST_P(SceneTest, MudIsBrown) {
  const Terrain terrain = flatField(SoilType::kMud);
  FieldScene scene(*context_, terrain);
  scene.render(sideView(terrain, scene.tractor(), 0.0));
  const Rgb ground = pixel(scene.readPixels(), kWidth / 2, kHeight - 3);
  EXPECT_GT(ground.r, ground.g + 15) << ground;
  EXPECT_GT(ground.g, ground.b + 10) << ground;
}

/// Neighbouring pixels along the rows near the image centre whose red differs by an amount
/// between a hard edge and noise: the blended steps an anti-aliased edge leaves. `red(x, y)`, y
/// counted from the top.
template <typename Red>
int blendedSteps(Red red) {
  int n = 0;
  for (int y = kHeight / 2 - 30; y < kHeight / 2 + 30; ++y) {
    for (int x = 0; x + 1 < kWidth; ++x) {
      const int d = std::abs(red(x, y) - red(x + 1, y));
      if (d > 8 && d < 50) ++n;
    }
  }
  return n;
}

int blendedSteps(const std::uint8_t* img) {
  return blendedSteps([img](int x, int y) { return pixel(img, x, y).r; });
}

TEST_P(SceneTest, MultisamplingSoftensTheTractorsEdges) {
  const Terrain terrain = flatField(SoilType::kWetGrass);
  int steps[2] = {0, 0};
  for (int i = 0; i < 2; ++i) {
    SceneOptions o;
    o.msaa_samples = i == 0 ? 1 : 4;
    FieldScene scene(*context_, terrain, o);
    ASSERT_EQ(scene.msaaSamples(), o.msaa_samples);
    SceneFrame f = sideView(terrain, scene.tractor(), 0.0);
    f.tractor.yaw_rad = 0.3;  // slanted edges
    scene.render(f);
    steps[i] = blendedSteps(scene.readPixels());
    RecordProperty(i == 0 ? "blended_steps_1_sample" : "blended_steps_4_samples", steps[i]);
  }
  EXPECT_GT(steps[1], steps[0] * 3 / 2) << "1 sample: " << steps[0] << ", 4: " << steps[1];
}

// The video's default anti-aliasing (render/video.h): one sample and the edge blend on the CPU as
// the frame is flipped. It must soften the tractor's edges as multisampling does, and leave the
// flat parts of the image as they are.
TEST_P(SceneTest, TheEdgeBlendSoftensTheTractorsEdges) {
  const Terrain terrain = flatField(SoilType::kWetGrass);
  SceneOptions o;
  o.msaa_samples = 1;
  FieldScene scene(*context_, terrain, o);
  SceneFrame f = sideView(terrain, scene.tractor(), 0.0);
  f.tractor.yaw_rad = 0.3;  // slanted edges
  scene.render(f);
  const std::uint8_t* img = scene.readPixels();
  cv::Mat plain(kHeight, kWidth, CV_8UC4), blended(kHeight, kWidth, CV_8UC4);
  std::vector<std::uint8_t> scratch;
  flipToBgra(img, kWidth, kHeight, plain);
  flipToBgraAntiAliased(img, kWidth, kHeight, blended, scratch);
  const int before = blendedSteps([&](int x, int y) { return plain.at<cv::Vec4b>(y, x)[2]; });
  const int after = blendedSteps([&](int x, int y) { return blended.at<cv::Vec4b>(y, x)[2]; });
  RecordProperty("blended_steps_1_sample", before);
  RecordProperty("blended_steps_edge_blend", after);
  EXPECT_GT(after, before * 3 / 2) << "1 sample: " << before << ", edge blend: " << after;
  // The flip is exact, and the blend changes only a few pixels in a hundred, none of them opaque.
  EXPECT_EQ(plain.at<cv::Vec4b>(0, 0)[2], pixel(img, 0, 0).r);
  EXPECT_EQ(plain.at<cv::Vec4b>(kHeight - 1, kWidth - 1)[0], pixel(img, kWidth - 1, kHeight - 1).b);
  cv::Mat diff;
  cv::absdiff(plain, blended, diff);
  cv::Mat changed;
  cv::cvtColor(diff, changed, cv::COLOR_BGRA2GRAY);
  EXPECT_LT(cv::countNonZero(changed), static_cast<int>(changed.total() / 10));
  EXPECT_EQ(cv::countNonZero(blended.reshape(1, 0).col(3) != 255), 0);
}

}  // namespace

/// GoogleTest prints a parameter with this (found by argument-dependent lookup in ft).
void PrintTo(GlBackend backend, std::ostream* os) { *os << glBackendName(backend); }

namespace {

INSTANTIATE_TEST_SUITE_P(Backends, SceneTest,
                         ::testing::Values(GlBackend::kOsMesa, GlBackend::kEgl),
                         [](const ::testing::TestParamInfo<GlBackend>& i) {
                           return std::string(glBackendName(i.param));
                         });

}  // namespace
}  // namespace ft
