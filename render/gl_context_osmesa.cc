// The OSMesa backend: a 3.3 core context (OSMesaCreateContextAttribs) rendering into a buffer we
// own. OSMesa's buffer is bottom-up RGBA, exactly what GlContext::readPixels promises, so the
// finished frame is read in place after glFinish, without a copy. The context's own framebuffer
// has no depth: the scene draws into an FBO of its own, resolves a multisampled frame into this
// buffer and reads a single-sampled one from the FBO directly (FieldScene::readPixels).

// gl_context.h (the Khronos core header) comes before osmesa.h: osmesa.h pulls in the legacy
// GL/gl.h, which would otherwise hide glcorearb.h's GL 1.x function-pointer types.
#include "render/gl_context.h"

#include <GL/osmesa.h>

#include <vector>

namespace ft::detail {
namespace {

void* osmesaProc(const char* name, void*) {
  return reinterpret_cast<void*>(OSMesaGetProcAddress(name));
}

class OsMesaContext final : public GlContext {
 public:
  explicit OsMesaContext(const GlContextOptions& o)
      : GlContext(GlBackend::kOsMesa, o.width_px, o.height_px),
        pixels_(static_cast<std::size_t>(o.width_px) * o.height_px * 4) {
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_STENCIL_BITS,
                           0,
                           OSMESA_ACCUM_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           3,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr) {
      throw GlError("osmesa: OSMesaCreateContextAttribs gave no OpenGL 3.3 core context");
    }
    if (!OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, o.width_px, o.height_px)) {
      OSMesaDestroyContext(context_);
      throw GlError("osmesa: OSMesaMakeCurrent failed for a " + std::to_string(o.width_px) + "x" +
                    std::to_string(o.height_px) + " RGBA buffer");
    }
    try {
      api_ = gl::loadApi(&osmesaProc, nullptr);
    } catch (const std::exception& e) {
      OSMesaDestroyContext(context_);
      throw GlError(std::string("osmesa: ") + e.what());
    }
    if (api_.GetString(GL_VERSION) == nullptr) {
      OSMesaDestroyContext(context_);
      throw GlError(
          "osmesa: glGetString(GL_VERSION) returned NULL: the gl* entry points do not reach "
          "OSMesa (is libGL or libOpenGL loaded beside it?)");
    }
  }
  ~OsMesaContext() override { OSMesaDestroyContext(context_); }

  GLuint outputFramebuffer() const override { return 0; }
  const std::uint8_t* readPixels() override {
    api_.Finish();
    return pixels_.data();
  }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace

std::unique_ptr<GlContext> createOsMesaContext(const GlContextOptions& options) {
  return std::make_unique<OsMesaContext>(options);
}

}  // namespace ft::detail
