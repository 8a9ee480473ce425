#include "render/gl_context.h"

#include <stdexcept>

namespace ft {

const char* glBackendName(GlBackend b) { return b == GlBackend::kEgl ? "egl" : "osmesa"; }

std::optional<GlBackend> glBackendFromName(std::string_view name) {
  if (name == "osmesa") return GlBackend::kOsMesa;
  if (name == "egl") return GlBackend::kEgl;
  return std::nullopt;
}

GlContext::GlContext(GlBackend backend, int width, int height)
    : backend_(backend),
      width_(width),
      height_(height),
      read_(static_cast<std::size_t>(width) * height * 4) {}

const std::uint8_t* GlContext::readFramebuffer(GLuint framebuffer) {
  api_.BindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer);
  api_.PixelStorei(GL_PACK_ALIGNMENT, 4);
  api_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, read_.data());
  return read_.data();
}

std::unique_ptr<GlContext> createGlContext(const GlContextOptions& options) {
  for (int v : {options.width_px, options.height_px}) {
    if (v < 16 || v > 8192) {
      throw std::invalid_argument("GL context: width and height must be in [16, 8192] px, found " +
                                  std::to_string(options.width_px) + "x" +
                                  std::to_string(options.height_px));
    }
  }
  return options.backend == GlBackend::kEgl ? detail::createEglContext(options)
                                            : detail::createOsMesaContext(options);
}

}  // namespace ft
