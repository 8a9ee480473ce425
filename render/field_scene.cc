#include "render/field_scene.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace ft {
namespace {

// Shaders: GLSL 3.30 core. Colours are used as displayed (the framebuffer is not sRGB).
// Lighting and fog are evaluated per vertex (Gouraud): on llvmpipe the fragment shader is most of
// a frame's cost, and the meshes are fine enough (0.3 m terrain cells) that per-pixel lighting
// adds nothing visible. Measured at 1280x720: 39 ms a frame with per-pixel terrain shading, 16 ms
// with a trivial fragment shader.
constexpr const char* kLitVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform vec3 u_sun;
uniform int u_unlit;
out vec3 v_colour;
out float v_fog;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  vec3 n = normalize(mat3(u_model) * a_normal);
  float light = u_unlit != 0 ? 1.0 : 0.30 + 0.25 * (0.5 + 0.5 * n.z) + 0.70 * max(dot(n, u_sun), 0.0);
  v_colour = a_colour * light;
  v_fog = fogAmount(w.xyz);
  gl_Position = u_view_proj * w;
}
)";

constexpr const char* kFog = R"(
uniform vec3 u_eye;
uniform vec2 u_fog;
float fogAmount(vec3 world) {
  float f = clamp((length(world - u_eye) - u_fog.x) / (u_fog.y - u_fog.x), 0.0, 1.0);
  return f * f;
}
)";

constexpr const char* kLitFragment = R"(#version 330 core
in vec3 v_colour;
in float v_fog;
uniform vec3 u_fog_colour;
out vec4 frag;
void main() { frag = vec4(mix(v_colour, u_fog_colour, v_fog), 1.0); }
)";

// The ground: per vertex, the sun's diffuse light, a brightening with height (bumps read as light
// and shade even where the sun is flat), a faint sward pattern that shows motion, and the sheen,
// scaled by the soil's wetness. The field's vertices carry the soil texture sampled at them
// (render/terrain_mesh.h), so the field is shaded and fogged wholly per vertex and its fragment
// shader only writes the interpolated colour: on llvmpipe the fragment shader is most of a frame,
// and the per-pixel texture fetch and fog cost about a quarter of it (measured at 1280x720: 31 ms
// against 24 ms a frame). The skirt (FT_SKIRT) has its vertices a kilometre away, so it samples
// the texture and takes its fog per pixel; the field, drawn first, hides most of it.
constexpr const char* kGroundVertex = R"(
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_soil;
uniform mat4 u_view_proj;
uniform vec3 u_sun;
uniform vec4 u_soil_rect;
uniform vec2 u_height_range;
uniform vec3 u_fog_colour;
#ifdef FT_SKIRT
out vec2 v_uv;
out float v_light;
out float v_spec;
out vec3 v_world;
#else
out vec3 v_colour;
#endif
void main() {
  vec3 n = normalize(a_normal);
  float h = clamp((a_pos.z - u_height_range.x) * u_height_range.y, 0.0, 1.0);
  float sward = 0.93 + 0.07 * sin(a_pos.x * 5.1 + 1.3 * sin(a_pos.y * 1.7)) * sin(a_pos.y * 4.3);
  float light = mix(0.78, 1.22, h) * sward * (0.38 + 0.80 * max(dot(n, u_sun), 0.0));
  vec3 hv = normalize(u_sun + normalize(u_eye - a_pos));
  float spec = 0.30 * pow(max(dot(n, hv), 0.0), 48.0);
#ifdef FT_SKIRT
  v_uv = (a_pos.xy - u_soil_rect.xy) * u_soil_rect.zw;
  v_light = light;
  v_spec = spec;
  v_world = a_pos;
#else
  v_colour = mix(a_soil.rgb * light + vec3(a_soil.a * spec), u_fog_colour, fogAmount(a_pos));
#endif
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
}
)";

constexpr const char* kGroundFragment = R"(
#ifdef FT_SKIRT
in vec2 v_uv;
in float v_light;
in float v_spec;
in vec3 v_world;
uniform sampler2D u_soil;
uniform vec3 u_fog_colour;
out vec4 frag;
void main() {
  vec4 s = texture(u_soil, v_uv);
  frag = vec4(mix(s.rgb * v_light + vec3(s.a * v_spec), u_fog_colour, fogAmount(v_world)), 1.0);
}
#else
in vec3 v_colour;
out vec4 frag;
void main() { frag = vec4(v_colour, 1.0); }
#endif
)";

// The sky: the view ray of each corner of a full-screen triangle, interpolated (it is linear in
// screen space), its elevation mapped from the horizon's colour to the zenith's. It is drawn last,
// at the far plane with GL_LEQUAL and no depth writes, so it shades only the pixels that nothing
// else covered (drawn first, under everything, it shaded every pixel of the frame, most of them
// to be overwritten by the ground).
constexpr const char* kSkyVertex = R"(#version 330 core
uniform mat4 u_inv_view_proj;
out vec3 v_dir;
void main() {
  vec2 ndc = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  vec4 a = u_inv_view_proj * vec4(ndc, -1.0, 1.0);
  vec4 b = u_inv_view_proj * vec4(ndc, 1.0, 1.0);
  v_dir = b.xyz / b.w - a.xyz / a.w;
  gl_Position = vec4(ndc, 1.0, 1.0);
}
)";

constexpr const char* kSkyFragment = R"(#version 330 core
in vec3 v_dir;
uniform vec3 u_horizon;
uniform vec3 u_zenith;
out vec4 frag;
void main() {
  frag = vec4(mix(u_horizon, u_zenith, sqrt(clamp(normalize(v_dir).z, 0.0, 1.0))), 1.0);
}
)";

constexpr float kFogStart_m = 70.0f, kFogEnd_m = 220.0f;

std::string withHeader(const char* body, const char* defines = "") {
  return std::string("#version 330 core\n") + defines + kFog + body;
}

Eigen::Matrix4f perspective(double fov_y, double aspect, double n, double f) {
  const double t = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
  m(0, 0) = static_cast<float>(t / aspect);
  m(1, 1) = static_cast<float>(t);
  m(2, 2) = static_cast<float>((f + n) / (n - f));
  m(2, 3) = static_cast<float>(2 * f * n / (n - f));
  m(3, 2) = -1.0f;
  return m;
}

Eigen::Matrix4f lookAt(const Eigen::Vector3f& eye, const Eigen::Vector3f& target) {
  const Eigen::Vector3f f = (target - eye).normalized();
  Eigen::Vector3f up = Eigen::Vector3f::UnitZ();
  if (std::abs(f.dot(up)) > 0.999f) up = Eigen::Vector3f::UnitY();
  const Eigen::Vector3f s = f.cross(up).normalized();
  const Eigen::Vector3f u = s.cross(f);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

/// True when the box lies wholly outside one of the frustum's planes (Gribb and Hartmann's
/// planes from the rows of the view-projection matrix).
bool outsideFrustum(const Eigen::Matrix4f& vp, const Eigen::AlignedBox3f& box) {
  for (int k = 0; k < 3; ++k) {
    for (float sign : {1.0f, -1.0f}) {
      const Eigen::Vector4f plane = vp.row(3).transpose() + sign * vp.row(k).transpose();
      Eigen::Vector3f p;
      for (int a = 0; a < 3; ++a) p[a] = plane[a] >= 0.0f ? box.max()[a] : box.min()[a];
      if (plane.head<3>().dot(p) + plane[3] < 0.0f) return true;
    }
  }
  return false;
}

GLint uniform(const gl::Api& gl, GLuint program, const char* name) {
  return gl.GetUniformLocation(program, name);
}

}  // namespace

FieldScene::FieldScene(GlContext& context, const Terrain& terrain, const SceneOptions& options)
    : ctx_(context),
      gl_(context.api()),
      terrain_(terrain),
      origin_W_(terrain.origin()),
      mesh_(buildTerrainMesh(terrain, options.terrain_triangles)),
      tractor_(options.tractor),
      lod_distance_m_(static_cast<float>(options.lod_distance_m)) {
  createFramebuffer(options.msaa_samples);

  lit_ = makeProgram(withHeader(kLitVertex).c_str(), kLitFragment);
  ground_ = makeProgram(withHeader(kGroundVertex).c_str(), withHeader(kGroundFragment).c_str());
  constexpr const char* kSkirt = "#define FT_SKIRT 1\n";
  skirt_ = makeProgram(withHeader(kGroundVertex, kSkirt).c_str(),
                       withHeader(kGroundFragment, kSkirt).c_str());
  sky_ = makeProgram(kSkyVertex, kSkyFragment);

  uploadTerrain();
  uploadSoilTexture();

  body_gl_ = uploadLit(tractor_.body(), false);
  front_wheel_gl_ = uploadLit(tractor_.frontWheel(), false);
  rear_wheel_gl_ = uploadLit(tractor_.rearWheel(), false);
  ribbons_gl_ = uploadLit({}, true);
  gl_.GenVertexArrays(1, &sky_vao_);
  ribbon_vertices_.reserve(1 << 14);

  const GLenum err = gl_.GetError();
  if (err != GL_NO_ERROR) {
    throw GlError(std::string(glBackendName(ctx_.backend())) +
                  ": OpenGL error while building the scene: " + std::to_string(err));
  }
}

/// The multisampled colour and depth buffers the scene is drawn into.
void FieldScene::createFramebuffer(int msaa_samples) {
  GLint max_samples = 1;
  gl_.GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  samples_ = std::clamp(msaa_samples, 1, std::max(1, static_cast<int>(max_samples)));
  const int w = ctx_.width(), h = ctx_.height();
  gl_.GenRenderbuffers(1, &colour_rb_);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, colour_rb_);
  gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_ > 1 ? samples_ : 0, GL_RGBA8, w, h);
  gl_.GenRenderbuffers(1, &depth_rb_);
  gl_.BindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  gl_.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples_ > 1 ? samples_ : 0,
                                     GL_DEPTH_COMPONENT24, w, h);
  gl_.GenFramebuffers(1, &fbo_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb_);
  gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw GlError(std::string(glBackendName(ctx_.backend())) + ": the " + std::to_string(samples_) +
                  "-sample scene framebuffer is incomplete (status " + std::to_string(status) +
                  ")");
  }
}

/// Terrain: one vertex buffer, one index buffer holding the tiles one after the other.
void FieldScene::uploadTerrain() {
  gl_.GenVertexArrays(1, &terrain_gl_.vao);
  gl_.BindVertexArray(terrain_gl_.vao);
  gl_.GenBuffers(1, &terrain_gl_.vbo);
  gl_.BindBuffer(GL_ARRAY_BUFFER, terrain_gl_.vbo);
  gl_.BufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh_.vertices.size() * sizeof(TerrainVertex)),
                 mesh_.vertices.data(), GL_STATIC_DRAW);
  gl_.GenBuffers(1, &terrain_gl_.ebo);
  gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, terrain_gl_.ebo);
  gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh_.indices.size() * sizeof(std::uint32_t)),
                 mesh_.indices.data(), GL_STATIC_DRAW);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(TerrainVertex),
                          reinterpret_cast<const void*>(offsetof(TerrainVertex, p)));
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(TerrainVertex),
                          reinterpret_cast<const void*>(offsetof(TerrainVertex, n)));
  gl_.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(TerrainVertex),
                          reinterpret_cast<const void*>(offsetof(TerrainVertex, soil)));
  gl_.EnableVertexAttribArray(0);
  gl_.EnableVertexAttribArray(1);
  gl_.EnableVertexAttribArray(2);
  gl_.BindVertexArray(0);
}

void FieldScene::uploadSoilTexture() {
  gl_.GenTextures(1, &soil_tex_);
  gl_.BindTexture(GL_TEXTURE_2D, soil_tex_);
  gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, mesh_.soil_cols, mesh_.soil_rows, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, mesh_.soil_rgba.data());
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

FieldScene::~FieldScene() {
  for (Mesh* m : {&terrain_gl_, &body_gl_, &front_wheel_gl_, &rear_wheel_gl_, &ribbons_gl_}) {
    if (m->vbo) gl_.DeleteBuffers(1, &m->vbo);
    if (m->ebo) gl_.DeleteBuffers(1, &m->ebo);
    if (m->vao) gl_.DeleteVertexArrays(1, &m->vao);
  }
  if (sky_vao_) gl_.DeleteVertexArrays(1, &sky_vao_);
  if (soil_tex_) gl_.DeleteTextures(1, &soil_tex_);
  for (Program* p : {&lit_, &ground_, &skirt_, &sky_}) {
    if (p->id) gl_.DeleteProgram(p->id);
  }
  if (fbo_) gl_.DeleteFramebuffers(1, &fbo_);
  if (colour_rb_) gl_.DeleteRenderbuffers(1, &colour_rb_);
  if (depth_rb_) gl_.DeleteRenderbuffers(1, &depth_rb_);
}

FieldScene::Program FieldScene::makeProgram(const char* vertex, const char* fragment) {
  auto compile = [&](GLenum type, const char* source) {
    const GLuint s = gl_.CreateShader(type);
    gl_.ShaderSource(s, 1, &source, nullptr);
    gl_.CompileShader(s);
    GLint ok = 0;
    gl_.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[2048] = {};
      gl_.GetShaderInfoLog(s, sizeof log, nullptr, log);
      gl_.DeleteShader(s);
      throw GlError(std::string("scene: the ") +
                    (type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                    " shader does not compile: " + log);
    }
    return s;
  };
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
  Program p;
  p.id = gl_.CreateProgram();
  gl_.AttachShader(p.id, vs);
  gl_.AttachShader(p.id, fs);
  gl_.LinkProgram(p.id);
  gl_.DeleteShader(vs);
  gl_.DeleteShader(fs);
  GLint ok = 0;
  gl_.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl_.GetProgramInfoLog(p.id, sizeof log, nullptr, log);
    throw GlError(std::string("scene: a shader program does not link: ") + log);
  }
  p.view_proj = uniform(gl_, p.id, "u_view_proj");
  p.model = uniform(gl_, p.id, "u_model");
  p.eye = uniform(gl_, p.id, "u_eye");
  p.sun = uniform(gl_, p.id, "u_sun");
  p.fog = uniform(gl_, p.id, "u_fog");
  p.fog_colour = uniform(gl_, p.id, "u_fog_colour");
  p.unlit = uniform(gl_, p.id, "u_unlit");
  p.soil = uniform(gl_, p.id, "u_soil");
  p.soil_rect = uniform(gl_, p.id, "u_soil_rect");
  p.height_range = uniform(gl_, p.id, "u_height_range");
  p.inv_view_proj = uniform(gl_, p.id, "u_inv_view_proj");
  p.horizon = uniform(gl_, p.id, "u_horizon");
  p.zenith = uniform(gl_, p.id, "u_zenith");
  return p;
}

FieldScene::Mesh FieldScene::uploadLit(const std::vector<LitVertex>& v, bool dynamic) {
  Mesh m;
  gl_.GenVertexArrays(1, &m.vao);
  gl_.BindVertexArray(m.vao);
  gl_.GenBuffers(1, &m.vbo);
  gl_.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
  m.capacity_bytes = std::max<std::size_t>(v.size() * sizeof(LitVertex), sizeof(LitVertex));
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.capacity_bytes),
                 v.empty() ? nullptr : v.data(), dynamic ? GL_DYNAMIC_DRAW : GL_STATIC_DRAW);
  gl_.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LitVertex),
                          reinterpret_cast<const void*>(offsetof(LitVertex, p)));
  gl_.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(LitVertex),
                          reinterpret_cast<const void*>(offsetof(LitVertex, n)));
  gl_.VertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sizeof(LitVertex),
                          reinterpret_cast<const void*>(offsetof(LitVertex, c)));
  for (GLuint a = 0; a < 3; ++a) gl_.EnableVertexAttribArray(a);
  gl_.BindVertexArray(0);
  m.count = static_cast<GLsizei>(v.size());
  return m;
}

void FieldScene::uploadDynamic(Mesh& m, const std::vector<LitVertex>& v) {
  gl_.BindBuffer(GL_ARRAY_BUFFER, m.vbo);
  const std::size_t bytes = v.size() * sizeof(LitVertex);
  if (bytes > m.capacity_bytes) {
    m.capacity_bytes = std::max(bytes, 2 * m.capacity_bytes);
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.capacity_bytes), nullptr,
                   GL_DYNAMIC_DRAW);
  }
  if (bytes > 0) gl_.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), v.data());
  m.count = static_cast<GLsizei>(v.size());
}

void FieldScene::appendRibbon(const PathView& path, float half_width_m, float lift_m,
                              const Eigen::Vector3f& colour, bool dashed) {
  const std::size_t n = path.count + (path.has_head ? 1 : 0);
  auto point = [&](std::size_t i) { return i < path.count ? path.points[i] : path.head; };
  auto vertex = [&](const Eigen::Vector2d& p) {
    const float z = static_cast<float>(terrain_.height(p.x(), p.y()) - origin_W_.z()) + lift_m;
    ribbon_vertices_.push_back(
        {{static_cast<float>(p.x() - origin_W_.x()), static_cast<float>(p.y() - origin_W_.y()), z},
         {0, 0, 1},
         {colour.x(), colour.y(), colour.z()}});
  };
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (dashed && i % 2 == 1) continue;
    const Eigen::Vector2d a = point(i), b = point(i + 1);
    const Eigen::Vector2d d = b - a;
    const double len = d.norm();
    if (!(len > 1e-6)) continue;
    const Eigen::Vector2d side = Eigen::Vector2d(-d.y(), d.x()) * (half_width_m / len);
    const Eigen::Vector2d q[4] = {a - side, a + side, b + side, b - side};
    for (int k : {0, 1, 2, 0, 2, 3}) vertex(q[k]);
  }
}

void FieldScene::appendMarker(const Eigen::Vector2d& p, float s, float lift_m,
                              const Eigen::Vector3f& colour, bool cross) {
  PathView segment;
  Eigen::Vector2d ends[2];
  if (cross) {
    for (double sign : {1.0, -1.0}) {
      ends[0] = p + Eigen::Vector2d(-s, -sign * s);
      ends[1] = p + Eigen::Vector2d(s, sign * s);
      segment.points = ends;
      segment.count = 2;
      appendRibbon(segment, 0.3f * s, lift_m, colour, false);
    }
    return;
  }
  ends[0] = p - Eigen::Vector2d(s, 0);
  ends[1] = p + Eigen::Vector2d(s, 0);
  segment.points = ends;
  segment.count = 2;
  appendRibbon(segment, s, lift_m, colour, false);
}

void FieldScene::buildRibbons(const SceneFrame& f) {
  ribbon_vertices_.clear();
  const Eigen::Vector3f grey(0.55f, 0.55f, 0.55f), purple(0.80f, 0.475f, 0.655f);
  for (std::size_t i = 0; i < f.gps_fixes.count; ++i) {
    const bool valid = f.gps_fixes.valid == nullptr || f.gps_fixes.valid[i] != 0;
    appendMarker(f.gps_fixes.points[i], valid ? 0.07f : 0.14f, 0.035f, valid ? grey : purple,
                 !valid);
  }
  appendRibbon(f.reference_ahead, 0.06f, 0.04f, {0.03f, 0.03f, 0.03f}, true);
  appendRibbon(f.true_trail, 0.11f, 0.05f, {0.0f, 0.447f, 0.698f}, false);
  appendRibbon(f.estimated_trail, 0.05f, 0.06f, {0.835f, 0.369f, 0.0f}, false);
  uploadDynamic(ribbons_gl_, ribbon_vertices_);
}

void FieldScene::render(const SceneFrame& f) {
  const int w = ctx_.width(), h = ctx_.height();
  FrameView v;
  v.eye = (f.camera.eye_W - origin_W_).cast<float>();
  const Eigen::Vector3f target = (f.camera.target_W - origin_W_).cast<float>();
  v.view_proj =
      perspective(f.camera.fov_y_rad, static_cast<double>(w) / h, f.camera.near_m, f.camera.far_m) *
      lookAt(v.eye, target);
  v.sun = Eigen::Vector3f(0.45f, -0.35f, 0.82f).normalized();
  v.horizon = horizonColour();
  v.zenith = zenithColour();

  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.Viewport(0, 0, w, h);
  gl_.Disable(GL_CULL_FACE);
  gl_.Enable(GL_DEPTH_TEST);
  gl_.DepthFunc(GL_LESS);
  gl_.DepthMask(GL_TRUE);
  // No colour clear: the sky, drawn last, fills every pixel that nothing else covered.
  gl_.Clear(GL_DEPTH_BUFFER_BIT);

  drawTerrain(v);
  drawRibbons(f, v);
  drawTractor(f);
  drawSky(v);

  // With one sample the image stays in fbo_ and readPixels() reads it there. A blit into
  // OSMesa's own buffer and OSMesa's copy of it at glFinish cost 4.4 ms of CPU a 1280x720 frame
  // (docs/results.md, "Speed"); glReadPixels from fbo_ is one copy.
  if (samples_ == 1) {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    return;
  }
  // Resolve the samples into the context's output.
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, ctx_.outputFramebuffer());
  gl_.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

const std::uint8_t* FieldScene::readPixels() {
  return samples_ == 1 ? ctx_.readFramebuffer(fbo_) : ctx_.readPixels();
}

void FieldScene::useProgram(const Program& p, const FrameView& v) {
  gl_.UseProgram(p.id);
  gl_.UniformMatrix4fv(p.view_proj, 1, GL_FALSE, v.view_proj.data());
  gl_.Uniform3f(p.eye, v.eye.x(), v.eye.y(), v.eye.z());
  gl_.Uniform3f(p.sun, v.sun.x(), v.sun.y(), v.sun.z());
  gl_.Uniform2f(p.fog, kFogStart_m, kFogEnd_m);
  gl_.Uniform3f(p.fog_colour, v.horizon.x(), v.horizon.y(), v.horizon.z());
}

void FieldScene::useGroundProgram(const Program& p, const FrameView& v) {
  const float range = std::max(1e-3f, mesh_.max_height_m - mesh_.min_height_m);
  useProgram(p, v);
  gl_.Uniform1i(p.soil, 0);
  gl_.Uniform4f(p.soil_rect, mesh_.soil_origin.x(), mesh_.soil_origin.y(),
                1.0f / (mesh_.soil_cols * mesh_.soil_cell_m),
                1.0f / (mesh_.soil_rows * mesh_.soil_cell_m));
  gl_.Uniform2f(p.height_range, mesh_.min_height_m, 1.0f / range);
}

/// Terrain: the tiles inside the frustum, neighbours in the index buffer merged into one draw;
/// then the skirt (the last tile) beneath them, textured and fogged per pixel.
void FieldScene::drawTerrain(const FrameView& v) {
  useGroundProgram(ground_, v);
  gl_.ActiveTexture(GL_TEXTURE0);
  gl_.BindTexture(GL_TEXTURE_2D, soil_tex_);
  gl_.BindVertexArray(terrain_gl_.vao);
  tiles_drawn_ = 0;
  std::uint32_t run_first = 0, run_count = 0;
  auto flush = [&]() {
    if (run_count == 0) return;
    gl_.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(run_count), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<std::size_t>(run_first) * 4));
    run_count = 0;
  };
  const std::size_t field_tiles = mesh_.tiles.size() - 1;
  for (std::size_t i = 0; i <= field_tiles; ++i) {
    const TerrainTile& t = mesh_.tiles[i];
    if (outsideFrustum(v.view_proj, t.box)) {
      flush();
      continue;
    }
    ++tiles_drawn_;
    if (i == field_tiles) {  // the skirt
      flush();
      useGroundProgram(skirt_, v);
    }
    const bool coarse = t.box.exteriorDistance(v.eye) > lod_distance_m_;
    const std::uint32_t first = coarse ? t.coarse_first_index : t.first_index;
    const std::uint32_t count = coarse ? t.coarse_index_count : t.index_count;
    if (run_count > 0 && run_first + run_count != first) flush();
    if (run_count == 0) run_first = first;
    run_count += count;
  }
  flush();
}

/// Ribbons and markers on the ground, unlit, pulled towards the camera against z-fighting.
void FieldScene::drawRibbons(const SceneFrame& f, const FrameView& v) {
  buildRibbons(f);
  useProgram(lit_, v);
  const Eigen::Matrix4f identity = Eigen::Matrix4f::Identity();
  gl_.UniformMatrix4fv(lit_.model, 1, GL_FALSE, identity.data());
  gl_.Uniform1i(lit_.unlit, 1);
  gl_.Enable(GL_POLYGON_OFFSET_FILL);
  gl_.PolygonOffset(-1.0f, -2.0f);
  gl_.BindVertexArray(ribbons_gl_.vao);
  if (ribbons_gl_.count > 0) gl_.DrawArrays(GL_TRIANGLES, 0, ribbons_gl_.count);
  gl_.Disable(GL_POLYGON_OFFSET_FILL);
}

/// The tractor, lit, with the lit program of drawRibbons still in use.
void FieldScene::drawTractor(const SceneFrame& f) {
  gl_.Uniform1i(lit_.unlit, 0);
  const std::array<Eigen::Matrix4f, kTractorParts> parts =
      tractor_.partTransforms(f.tractor, origin_W_);
  const Mesh* meshes[kTractorParts] = {&body_gl_, &front_wheel_gl_, &front_wheel_gl_,
                                       &rear_wheel_gl_, &rear_wheel_gl_};
  for (int i = 0; i < kTractorParts; ++i) {
    gl_.UniformMatrix4fv(lit_.model, 1, GL_FALSE, parts[i].data());
    gl_.BindVertexArray(meshes[i]->vao);
    gl_.DrawArrays(GL_TRIANGLES, 0, meshes[i]->count);
  }
  gl_.BindVertexArray(0);
}

/// The sky, last: where the depth is still the cleared far plane.
void FieldScene::drawSky(const FrameView& v) {
  gl_.DepthFunc(GL_LEQUAL);
  gl_.DepthMask(GL_FALSE);
  gl_.UseProgram(sky_.id);
  const Eigen::Matrix4f inv = v.view_proj.inverse();
  gl_.UniformMatrix4fv(sky_.inv_view_proj, 1, GL_FALSE, inv.data());
  gl_.Uniform3f(sky_.horizon, v.horizon.x(), v.horizon.y(), v.horizon.z());
  gl_.Uniform3f(sky_.zenith, v.zenith.x(), v.zenith.y(), v.zenith.z());
  gl_.BindVertexArray(sky_vao_);
  gl_.DrawArrays(GL_TRIANGLES, 0, 3);
  gl_.BindVertexArray(0);
  gl_.DepthMask(GL_TRUE);
  gl_.DepthFunc(GL_LESS);
}

}  // namespace ft
