#include "gpu/program_pool.h"

#include <epoxy/egl.h>

#include <mutex>
#include <utility>
#include <vector>

namespace hedcut::gpu {
namespace {

struct Pooled {
  EGLContext context;
  std::string key;  // the label, a NUL, the source
  ComputeProgram* program;
};

std::mutex gMutex;
std::vector<Pooled> gPool;

}  // namespace

void resetUniforms(GLuint program) {
  GLint count = 0, longest = 0;
  glGetProgramiv(program, GL_ACTIVE_UNIFORMS, &count);
  glGetProgramiv(program, GL_ACTIVE_UNIFORM_MAX_LENGTH, &longest);
  std::string name(static_cast<size_t>(longest > 0 ? longest : 1), '\0');
  for (GLint i = 0; i < count; ++i) {
    GLsizei len = 0;
    GLint size = 0;
    GLenum type = 0;
    glGetActiveUniform(program, static_cast<GLuint>(i), static_cast<GLsizei>(name.size()), &len, &size, &type, name.data());
    const GLint loc = glGetUniformLocation(program, name.c_str());
    if (loc < 0 || size <= 0) continue;  // in a block, or a built-in
    // Zeros for the whole array, up to a 4 x 4 matrix an element.
    const std::vector<GLfloat> fz(static_cast<size_t>(size) * 16, 0.0f);
    const std::vector<GLint> iz(static_cast<size_t>(size) * 4, 0);
    const std::vector<GLuint> uz(static_cast<size_t>(size) * 4, 0u);
    switch (type) {
      case GL_FLOAT: glProgramUniform1fv(program, loc, size, fz.data()); break;
      case GL_FLOAT_VEC2: glProgramUniform2fv(program, loc, size, fz.data()); break;
      case GL_FLOAT_VEC3: glProgramUniform3fv(program, loc, size, fz.data()); break;
      case GL_FLOAT_VEC4: glProgramUniform4fv(program, loc, size, fz.data()); break;
      case GL_FLOAT_MAT2: glProgramUniformMatrix2fv(program, loc, size, GL_FALSE, fz.data()); break;
      case GL_FLOAT_MAT3: glProgramUniformMatrix3fv(program, loc, size, GL_FALSE, fz.data()); break;
      case GL_FLOAT_MAT4: glProgramUniformMatrix4fv(program, loc, size, GL_FALSE, fz.data()); break;
      case GL_INT:
      case GL_BOOL: glProgramUniform1iv(program, loc, size, iz.data()); break;
      case GL_INT_VEC2:
      case GL_BOOL_VEC2: glProgramUniform2iv(program, loc, size, iz.data()); break;
      case GL_INT_VEC3:
      case GL_BOOL_VEC3: glProgramUniform3iv(program, loc, size, iz.data()); break;
      case GL_INT_VEC4:
      case GL_BOOL_VEC4: glProgramUniform4iv(program, loc, size, iz.data()); break;
      case GL_UNSIGNED_INT: glProgramUniform1uiv(program, loc, size, uz.data()); break;
      case GL_UNSIGNED_INT_VEC2: glProgramUniform2uiv(program, loc, size, uz.data()); break;
      case GL_UNSIGNED_INT_VEC3: glProgramUniform3uiv(program, loc, size, uz.data()); break;
      case GL_UNSIGNED_INT_VEC4: glProgramUniform4uiv(program, loc, size, uz.data()); break;
      default: break;  // samplers and images: their layout bindings stay
    }
  }
}

ProgramPool::Handle ProgramPool::take(const std::string& label, const std::string& source, glm::ivec2 run) {
  const EGLContext context = eglGetCurrentContext();
  std::string key = label;
  key.push_back('\0');
  key += source;
  ComputeProgram* found = nullptr;
  {
    std::lock_guard<std::mutex> lock(gMutex);
    for (auto it = gPool.begin(); it != gPool.end(); ++it)
      if (it->context == context && it->key == key) {
        found = it->program;
        gPool.erase(it);
        break;
      }
  }
  if (found) resetUniforms(found->id());
  else found = new ComputeProgram(label, source, run);
  return Handle(found, GiveBack{context, std::move(key)});
}

void ProgramPool::GiveBack::operator()(ComputeProgram* p) const noexcept {
  if (!p) return;
  // Pooled only while its context is current (and so still alive): a holder outliving
  // its context, or going on another thread, deletes the program as before.
  if (context != EGL_NO_CONTEXT && context == eglGetCurrentContext()) {
    try {
      std::lock_guard<std::mutex> lock(gMutex);
      gPool.push_back({context, key, p});
      return;
    } catch (...) {
    }
  }
  delete p;
}

void ProgramPool::clearCurrent() noexcept {
  const EGLContext context = eglGetCurrentContext();
  std::vector<ComputeProgram*> drop;
  {
    std::lock_guard<std::mutex> lock(gMutex);
    for (auto it = gPool.begin(); it != gPool.end();) {
      if (it->context == context) {
        drop.push_back(it->program);
        it = gPool.erase(it);
      } else {
        ++it;
      }
    }
  }
  for (ComputeProgram* p : drop) delete p;
}

int ProgramPool::pooledForCurrent() {
  const EGLContext context = eglGetCurrentContext();
  std::lock_guard<std::mutex> lock(gMutex);
  int n = 0;
  for (const Pooled& p : gPool) n += p.context == context ? 1 : 0;
  return n;
}

}  // namespace hedcut::gpu
