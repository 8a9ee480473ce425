#include "render/gl_api.h"

#include <stdexcept>

namespace ft::gl {

Api loadApi(ProcLoader loader, void* user) {
  Api api;
#define FT_GL_LOAD(type, name)                                          \
  api.name = reinterpret_cast<type>(loader("gl" #name, user));          \
  if (api.name == nullptr) {                                            \
    throw std::runtime_error("OpenGL: the context provides no gl" #name \
                             " (OpenGL 3.3 "                            \
                             "core expected)");                         \
  }
  FT_GL_FUNCTIONS(FT_GL_LOAD)
#undef FT_GL_LOAD
  return api;
}

std::string glString(const Api& api, GLenum name) {
  const GLubyte* s = api.GetString(name);
  return s ? std::string(reinterpret_cast<const char*>(s)) : std::string();
}

}  // namespace ft::gl
