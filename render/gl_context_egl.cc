// The EGL backend on Mesa's surfaceless platform: no window system, no pbuffer; the context is
// made current with EGL_NO_SURFACE (EGL_KHR_surfaceless_context); a multisampled frame is resolved
// into a framebuffer object of our own, and every frame is read back with glReadPixels
// (GlContext::readFramebuffer).
// libEGL.so.1 is loaded with dlopen (see gl_context.h for why) and never unloaded: Mesa's drivers
// keep thread-local state and atexit handlers, and unloading them under a live process is not safe.

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <cstdio>
#include <type_traits>
#include <vector>

#include "render/gl_context.h"

namespace ft::detail {
namespace {

/// The EGL functions we need, from the dlopen'ed libEGL.
struct EglApi {
  PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
  PFNEGLQUERYSTRINGPROC QueryString = nullptr;
  PFNEGLGETPLATFORMDISPLAYPROC GetPlatformDisplay = nullptr;
  PFNEGLINITIALIZEPROC Initialize = nullptr;
  PFNEGLBINDAPIPROC BindAPI = nullptr;
  PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
  PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
  PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
  PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
  PFNEGLGETERRORPROC GetError = nullptr;
};

const EglApi& eglApi() {
  static const EglApi api = [] {
    void* lib = dlopen("libEGL.so.1", RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr) {
      const char* why = dlerror();
      throw GlError(std::string("egl: cannot load libEGL.so.1 (Debian package libegl1): ") +
                    (why ? why : "unknown reason"));
    }
    EglApi a;
    auto get = [lib](auto& fn, const char* name) {
      fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
      if (fn == nullptr) throw GlError(std::string("egl: libEGL.so.1 has no ") + name);
    };
    get(a.GetProcAddress, "eglGetProcAddress");
    get(a.QueryString, "eglQueryString");
    get(a.GetPlatformDisplay, "eglGetPlatformDisplay");
    get(a.Initialize, "eglInitialize");
    get(a.BindAPI, "eglBindAPI");
    get(a.ChooseConfig, "eglChooseConfig");
    get(a.CreateContext, "eglCreateContext");
    get(a.DestroyContext, "eglDestroyContext");
    get(a.MakeCurrent, "eglMakeCurrent");
    get(a.GetError, "eglGetError");
    return a;
  }();
  return api;
}

bool hasExtension(const char* list, const std::string& name) {
  if (list == nullptr) return false;
  const std::string s = std::string(" ") + list + " ";
  return s.find(" " + name + " ") != std::string::npos;
}

std::string hex(EGLint v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04x", static_cast<unsigned>(v));
  return b;
}

void* eglProc(const char* name, void* user) {
  return reinterpret_cast<void*>(static_cast<const EglApi*>(user)->GetProcAddress(name));
}

class EglContext final : public GlContext {
 public:
  explicit EglContext(const GlContextOptions& o)
      : GlContext(GlBackend::kEgl, o.width_px, o.height_px), egl_(eglApi()) {
    const char* client = egl_.QueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(client, "EGL_MESA_platform_surfaceless")) {
      throw GlError(
          "egl: the EGL client lacks EGL_MESA_platform_surfaceless (Mesa's libegl-mesa0); client "
          "extensions: " +
          std::string(client ? client : "none"));
    }
    display_ = egl_.GetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !egl_.Initialize(display_, &major, &minor)) {
      throw GlError("egl: cannot initialize the surfaceless display (EGL error " +
                    hex(egl_.GetError()) + ")");
    }
    try {
      create();
    } catch (...) {
      release();
      throw;
    }
  }
  ~EglContext() override { release(); }

  GLuint outputFramebuffer() const override { return fbo_; }
  const std::uint8_t* readPixels() override { return readFramebuffer(fbo_); }

 private:
  void create() {
    const char* exts = egl_.QueryString(display_, EGL_EXTENSIONS);
    if (!hasExtension(exts, "EGL_KHR_surfaceless_context")) {
      throw GlError("egl: the display lacks EGL_KHR_surfaceless_context");
    }
    if (!egl_.BindAPI(EGL_OPENGL_API)) throw GlError("egl: eglBindAPI(EGL_OPENGL_API) failed");
    const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!egl_.ChooseConfig(display_, config_attribs, &config, 1, &configs) || configs < 1) {
      if (!hasExtension(exts, "EGL_KHR_no_config_context")) {
        throw GlError("egl: no OpenGL config without surfaces, and no EGL_KHR_no_config_context");
      }
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                      3,
                                      EGL_CONTEXT_MINOR_VERSION,
                                      3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    context_ = egl_.CreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT) {
      throw GlError("egl: no OpenGL 3.3 core context (EGL error " + hex(egl_.GetError()) + ")");
    }
    if (!egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) {
      throw GlError("egl: eglMakeCurrent without surface failed (EGL error " +
                    hex(egl_.GetError()) + ")");
    }
    current_ = true;
    try {
      api_ = gl::loadApi(&eglProc, const_cast<EglApi*>(&egl_));
    } catch (const std::exception& e) {
      throw GlError(std::string("egl: ") + e.what());
    }
    api_.GenRenderbuffers(1, &colour_);
    api_.BindRenderbuffer(GL_RENDERBUFFER, colour_);
    api_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width(), height());
    api_.GenFramebuffers(1, &fbo_);
    api_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    api_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    const GLenum status = api_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw GlError("egl: the output framebuffer is incomplete (status " +
                    hex(static_cast<EGLint>(status)) + ")");
    }
  }

  void release() {
    if (current_) {
      if (fbo_) api_.DeleteFramebuffers(1, &fbo_);
      if (colour_) api_.DeleteRenderbuffers(1, &colour_);
      egl_.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      current_ = false;
    }
    if (context_ != EGL_NO_CONTEXT) egl_.DestroyContext(display_, context_);
    context_ = EGL_NO_CONTEXT;
    // No eglTerminate: the surfaceless display is one per process, shared by every EglContext,
    // and EGL 1.5 counts no references to it.
  }

  const EglApi& egl_;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  bool current_ = false;
  GLuint fbo_ = 0, colour_ = 0;
};

}  // namespace

std::unique_ptr<GlContext> createEglContext(const GlContextOptions& options) {
  return std::make_unique<EglContext>(options);
}

}  // namespace ft::detail
