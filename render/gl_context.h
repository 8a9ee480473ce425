#pragma once
// An off-screen OpenGL 3.3 core context (docs/design.md, section 12) behind one small interface,
// with two backends chosen at run time:
//   osmesa  Mesa's OSMesa (llvmpipe), rendering into a buffer in our memory; linked directly.
//   egl     EGL on Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), no window and no
//           pbuffer: the frame lives in a framebuffer object. libEGL is loaded with dlopen.
// OSMesa was removed from Mesa 25.1, hence the second backend.
//
// Why libEGL is loaded with dlopen rather than linked: libEGL is glvnd's, and a binary that links
// glvnd and OSMesa side by side is one link-line slip away from libGL or libOpenGL, which shadow
// OSMesa's gl* symbols with glvnd's dispatch entry points, which draw nothing here (every frame
// black, and glGetString returns NULL — measured on this machine). With dlopen the renderer links
// neither, the OSMesa path never loads glvnd's EGL at all, and a test checks the loaded libraries.
// Every GL call goes through entry points loaded from the context itself (render/gl_api.h), so the
// two backends never share a dispatch table.
//
// Pixels: readPixels() returns the frame bottom-up (OpenGL's first row is the bottom one), RGBA
// 8 bits a channel; the caller flips and converts once (render/video.h).

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "render/gl_api.h"

namespace ft {

enum class GlBackend { kOsMesa, kEgl };

/// "osmesa" or "egl".
const char* glBackendName(GlBackend b);
/// The backend called `name`; nullopt for an unknown name.
std::optional<GlBackend> glBackendFromName(std::string_view name);

/// A context that could not be created or a GL object that could not be made; what() says which
/// backend, what was asked for and what the driver answered.
class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GlContextOptions {
  GlBackend backend = GlBackend::kOsMesa;
  int width_px = 1280;  ///< size of the output image [px], in [16, 8192]
  int height_px = 720;  ///< [px], in [16, 8192]
};

/// A current GL 3.3 core context with an output image of a fixed size. One per thread; it is
/// current on the creating thread for its whole life.
class GlContext {
 public:
  virtual ~GlContext() = default;
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const gl::Api& api() const { return api_; }
  GlBackend backend() const { return backend_; }
  int width() const { return width_; }
  int height() const { return height_; }
  /// GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string renderer() const { return gl::glString(api_, GL_RENDERER); }

  /// The framebuffer that holds the finished frame: the scene resolves a multisampled image into
  /// it with a blit (0, OSMesa's buffer, for osmesa; an FBO for egl).
  virtual GLuint outputFramebuffer() const = 0;
  /// Waits for the frame and returns its pixels: height() rows of width() RGBA pixels, bottom row
  /// first. Valid until the next call of either read; no allocation.
  virtual const std::uint8_t* readPixels() = 0;
  /// As readPixels(), for the colour attachment of `framebuffer`, an FBO of this context of
  /// width() x height() single-sampled RGBA8 pixels, read with glReadPixels (which waits for it).
  /// A scene drawn without multisampling is read so, with no resolve into the output.
  const std::uint8_t* readFramebuffer(GLuint framebuffer);

 protected:
  GlContext(GlBackend backend, int width, int height);
  gl::Api api_;

 private:
  GlBackend backend_;
  int width_, height_;
  std::vector<std::uint8_t> read_;  // readFramebuffer()'s pixels
};

/// Creates and makes current a context of the chosen backend. Throws GlError (for egl: when
/// libEGL.so.1 cannot be loaded, the surfaceless platform is missing, or no 3.3 core context can
/// be made) and std::invalid_argument for a size out of range.
std::unique_ptr<GlContext> createGlContext(const GlContextOptions& options);

namespace detail {
std::unique_ptr<GlContext> createOsMesaContext(const GlContextOptions& options);
std::unique_ptr<GlContext> createEglContext(const GlContextOptions& options);
}  // namespace detail

}  // namespace ft
