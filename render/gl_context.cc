#include "render/gl_context.h"

#include <stdexcept>

namespace ft {

const char* glBackendName(GlBackend b) { return b == GlBackend::kEgl ? "egl" : "osmesa"; }

std::optional<GlBackend> glBackendFromName(std::string_view name) {
  if (name == "osmesa") return GlBackend::kOsMesa;
  if (name == "egl") return GlBackend::kEgl;
  return std::nullopt;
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
