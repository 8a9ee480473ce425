#pragma once
// The 3-D scene of the video (docs/design.md, section 12), drawn with OpenGL 3.3 core shaders into
// a framebuffer of its own (multisampled when asked) and resolved by a blit into the context's
// output: the field (render/terrain_mesh.h) lit by a low sun and shaded by height and soil, with a
// sheen on wet ground; the tractor (render/tractor_model.h); the reference path ahead (black,
// dashed), the true (blue) and estimated (vermillion) rear-axle trails, the GPS fixes (grey,
// invalid ones reddish purple) as ribbons and markers lying on the ground; last, a sky gradient
// wherever nothing else was drawn. Colours follow render/styles.h. All GL objects are made once; a
// frame only uploads the ribbons (into buffers that grow, never shrink) and draws.
// Cost on llvmpipe is almost all per pixel, so nothing is shaded twice where it can be helped:
// no colour clear, the sky only where the depth is still the far plane, the field's fragment
// shader a bare colour write (its lighting, soil and fog are per vertex).

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "render/gl_context.h"
#include "render/terrain_mesh.h"
#include "render/tractor_model.h"
#include "terrain/terrain.h"

namespace ft {

/// A perspective camera in W.
struct SceneCamera {
  Eigen::Vector3d eye_W = Eigen::Vector3d(0, -10, 5);
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();
  double fov_y_rad = 0.87;  ///< vertical field of view (50°)
  double near_m = 0.3;
  double far_m = 250.0;
};

/// A polyline in W: `count` points, then optionally one more (the interpolated present).
struct PathView {
  const Eigen::Vector2d* points = nullptr;
  std::size_t count = 0;
  bool has_head = false;
  Eigen::Vector2d head = Eigen::Vector2d::Zero();
};

/// GPS fixes in W with their validity flags.
struct FixView {
  const Eigen::Vector2d* points = nullptr;
  const std::uint8_t* valid = nullptr;
  std::size_t count = 0;
};

/// Everything one frame shows.
struct SceneFrame {
  SceneCamera camera;
  TractorPose tractor;
  PathView reference_ahead, true_trail, estimated_trail;
  FixView gps_fixes;
};

struct SceneOptions {
  /// Samples per pixel, clamped to GL_MAX_SAMPLES; 1 = none. On llvmpipe 2 or 4 samples cost
  /// more than twice a 1-sample frame; the video uses 1 and an edge blend (render/video.h).
  int msaa_samples = 4;
  int terrain_triangles = 100000;  ///< target size of the drawn terrain mesh
  TractorGeometry tractor;         ///< the drawn tractor's dimensions
  /// Terrain tiles farther than this from the camera are drawn at their coarse level [m]
  double lod_distance_m = 30.0;
};

/// The scene's GL state. Needs its context current on the calling thread, for its whole life.
class FieldScene {
 public:
  /// Builds the meshes and uploads them. Throws GlError for a shader that does not compile or a
  /// framebuffer that is incomplete, with the driver's log.
  FieldScene(GlContext& context, const Terrain& terrain, const SceneOptions& options = {});
  ~FieldScene();
  FieldScene(const FieldScene&) = delete;
  FieldScene& operator=(const FieldScene&) = delete;

  /// Draws a frame; with more than one sample it resolves the frame into
  /// context.outputFramebuffer(). Read it with readPixels().
  void render(const SceneFrame& frame);
  /// Waits for the last frame and returns its pixels, as GlContext::readPixels() describes: from
  /// the scene's own framebuffer with one sample, from the context's output with more.
  const std::uint8_t* readPixels();

  const TractorModel& tractor() const { return tractor_; }
  const TerrainMesh& terrainMesh() const { return mesh_; }
  int msaaSamples() const { return samples_; }
  /// Terrain tiles drawn in the last frame, of terrainMesh().tiles.size().
  int tilesDrawn() const { return tiles_drawn_; }

  /// The colour of the sky at the horizon and at the zenith (RGB as displayed).
  static Eigen::Vector3f horizonColour() { return {0.80f, 0.86f, 0.92f}; }
  static Eigen::Vector3f zenithColour() { return {0.25f, 0.47f, 0.80f}; }

 private:
  struct Program {
    GLuint id = 0;
    GLint view_proj = -1, model = -1, eye = -1, sun = -1, fog = -1, fog_colour = -1;
    GLint unlit = -1, soil = -1, soil_rect = -1, height_range = -1, inv_view_proj = -1;
    GLint horizon = -1, zenith = -1;
  };
  struct Mesh {
    GLuint vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
    std::size_t capacity_bytes = 0;
  };
  /// What every program of one frame is drawn with: the camera, the sun and the fog colours.
  struct FrameView {
    Eigen::Matrix4f view_proj;
    Eigen::Vector3f eye, sun, horizon, zenith;
  };
  void createFramebuffer(int msaa_samples);
  void uploadTerrain();
  void uploadSoilTexture();
  Program makeProgram(const char* vertex, const char* fragment);
  void useProgram(const Program& p, const FrameView& v);
  void useGroundProgram(const Program& p, const FrameView& v);
  void drawTerrain(const FrameView& v);
  void drawRibbons(const SceneFrame& f, const FrameView& v);
  void drawTractor(const SceneFrame& f);
  void drawSky(const FrameView& v);
  Mesh uploadLit(const std::vector<LitVertex>& v, bool dynamic);
  void uploadDynamic(Mesh& m, const std::vector<LitVertex>& v);
  void buildRibbons(const SceneFrame& f);
  void appendRibbon(const PathView& p, float half_width_m, float lift_m,
                    const Eigen::Vector3f& colour, bool dashed);
  void appendMarker(const Eigen::Vector2d& p_W, float half_size_m, float lift_m,
                    const Eigen::Vector3f& colour, bool cross);

  GlContext& ctx_;
  const gl::Api& gl_;
  const Terrain& terrain_;
  Eigen::Vector3d origin_W_;
  TerrainMesh mesh_;
  TractorModel tractor_;
  float lod_distance_m_;
  int samples_ = 1;
  GLuint fbo_ = 0, colour_rb_ = 0, depth_rb_ = 0;
  Program lit_, ground_, skirt_, sky_;
  Mesh terrain_gl_, body_gl_, front_wheel_gl_, rear_wheel_gl_, ribbons_gl_;
  GLuint sky_vao_ = 0, soil_tex_ = 0;
  std::vector<LitVertex> ribbon_vertices_;
  int tiles_drawn_ = 0;
};

}  // namespace ft
