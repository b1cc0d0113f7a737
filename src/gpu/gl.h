#pragma once
// Move-only RAII wrappers for the GL objects hedcut uses, and error checking.
// Every function that can fail throws hedcut::gpu::GlError with the step named; the
// pipeline catches it and reports it to its caller.
#include <epoxy/gl.h>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <stdexcept>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace hedcut::gpu {

struct GlError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A frame the GPU cannot hold (no pixels, or a side past GL_MAX_TEXTURE_SIZE): the
// caller's input is at fault, not the GPU.
struct FrameSizeError : GlError {
  using GlError::GlError;
};

// Drains glGetError; throws naming `where` if anything was pending.
void checkGl(const char* where);

// A GL name with a deleter: the common move-only shape of every wrapper below.
template <void (*Delete)(GLuint)>
class GlName {
 public:
  GlName() = default;
  explicit GlName(GLuint id) : id_(id) {}
  GlName(GlName&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  GlName& operator=(GlName&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GlName(const GlName&) = delete;
  GlName& operator=(const GlName&) = delete;
  ~GlName() { reset(); }
  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset() {
    if (id_) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

namespace detail {
inline void deleteTexture(GLuint id) { glDeleteTextures(1, &id); }
inline void deleteBuffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void deleteProgram(GLuint id) { glDeleteProgram(id); }
inline void deleteQuery(GLuint id) { glDeleteQueries(1, &id); }
inline void deleteFramebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
}  // namespace detail

// A framebuffer object (the preview blits a view texture to its window through one).
class Framebuffer {
 public:
  Framebuffer() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    name_ = GlName<detail::deleteFramebuffer>(id);
  }
  GLuint id() const { return name_.id(); }

 private:
  GlName<detail::deleteFramebuffer> name_;
};

// An immutable-storage 2D texture of one internal format (R32F, RG32F, RGBA32F, RG32I...).
class Texture {
 public:
  Texture() = default;
  Texture(int width, int height, GLenum internalFormat);
  int width() const { return w_; }
  int height() const { return h_; }
  GLenum format() const { return fmt_; }
  GLuint id() const { return name_.id(); }
  explicit operator bool() const { return static_cast<bool>(name_); }

  // Uploads tightly packed float data with `channels` components per texel.
  void upload(const float* data, int channels);
  // Reads back the texture as floats with `channels` components per texel.
  std::vector<float> download(int channels) const;
  // Reads back rows y0 .. y0 + rows - 1 into `dst` (rows x width x channels floats): a
  // large texture read in strips, so that no second copy of it is ever held.
  void downloadRows(int y0, int rows, int channels, float* dst) const;

 private:
  GlName<detail::deleteTexture> name_;
  int w_ = 0, h_ = 0;
  GLenum fmt_ = 0;
};

// Returns at once when `tex` already has this size and format (mpv's ra_tex_resize).
void ensureTexture(Texture& tex, int width, int height, GLenum internalFormat);

// A shader storage buffer.
class Buffer {
 public:
  Buffer() = default;
  explicit Buffer(size_t bytes, const void* data = nullptr);
  GLuint id() const { return name_.id(); }
  size_t size() const { return bytes_; }
  void upload(const void* data, size_t bytes);
  void download(void* data, size_t bytes) const;

 private:
  GlName<detail::deleteBuffer> name_;
  size_t bytes_ = 0;
};

enum class Filter { Nearest, Linear };

// A linked compute program with its uniform locations cached by name.
//
// Textures and buffers are bound by the names the GLSL declares, to the units its
// layout(binding = N) gives: the binding numbers live in the shader alone, read back
// from the linked program at construction, so C++ and GLSL cannot disagree on them, and
// a name the shader does not declare throws (a typo, or a shader that changed).
class ComputeProgram {
 public:
  ComputeProgram() = default;
  // Compiles `source`; throws GlError with the info log on failure, and keeps any
  // warning the driver printed in warnings(). `run`: the pixels each invocation writes
  // along x and y (a pass that reads a window once for a run of pixels: its RUN define),
  // which dispatch2D divides the frame's extent by.
  ComputeProgram(const std::string& name, const std::string& source, glm::ivec2 run = glm::ivec2(1));
  GLuint id() const { return name_.id(); }
  const std::string& label() const { return label_; }
  const std::string& warnings() const { return warnings_; }
  void use() const { glUseProgram(name_.id()); }
  GLint uniform(const char* uname) const;  // -1 if the driver optimised it out
  void set(const char* u, float v) const { glProgramUniform1f(id(), uniform(u), v); }
  void set(const char* u, int v) const { glProgramUniform1i(id(), uniform(u), v); }
  void set(const char* u, unsigned v) const { glProgramUniform1ui(id(), uniform(u), v); }
  void set(const char* u, glm::vec2 v) const { glProgramUniform2f(id(), uniform(u), v.x, v.y); }
  void set(const char* u, glm::ivec2 v) const { glProgramUniform2i(id(), uniform(u), v.x, v.y); }
  void set(const char* u, glm::vec3 v) const { glProgramUniform3f(id(), uniform(u), v.x, v.y, v.z); }
  void set(const char* u, glm::ivec4 v) const { glProgramUniform4i(id(), uniform(u), v.x, v.y, v.z, v.w); }
  void set(const char* u, const std::vector<float>& v) const {
    glProgramUniform1fv(id(), uniform(u), static_cast<GLsizei>(v.size()), v.data());
  }
  // `tex` for sampling through the sampler uniform `name`, with nearest or bilinear
  // filtering (set on the texture; the pipeline's textures keep their addressing).
  void sample(const char* name, const Texture& tex, Filter filter = Filter::Nearest) const;
  // `tex` on the image uniform `name`, with the access given (GL_READ_ONLY, ...).
  void image(const char* name, const Texture& tex, GLenum access) const;
  // `buf` on the shader storage block `block`.
  void storage(const char* block, const Buffer& buf) const;
  // The unit of a sampler, image or storage block by name; -1 if the shader declares it
  // but the driver dropped it as unused; throws if the shader does not declare it.
  GLint unitOf(const char* name) const;

  // Dispatches enough groups to cover width x height pixels (each group its local size
  // times the run in pixels) and inserts the barrier the next pass needs (image and
  // texture fetch).
  void dispatch2D(int width, int height) const;
  // groupsX x groupsY work groups, whatever their size (a pass that maps groups to a list).
  void dispatchGroups(int groupsX, int groupsY = 1) const;
  // Dispatches the group counts that `args` holds at byte `offset` (x, y, z, as a pass
  // on the GPU wrote them), with the same barrier.
  void dispatchIndirect(const Buffer& args, GLintptr offset = 0) const;

 private:
  GlName<detail::deleteProgram> name_;
  std::string label_;
  std::string warnings_;
  GLint groupSize_[3] = {16, 16, 1};  // the shader's local size, for dispatch2D
  glm::ivec2 run_{1, 1};
  mutable std::vector<std::pair<std::string, GLint>> uniforms_;
  std::string source_;  // to tell a dropped binding from one never declared
  std::vector<std::pair<std::string, GLint>> units_;  // samplers, images and storage blocks
};


struct PassTime {
  std::string name;
  double gpuMs = 0.0;   // from GL_TIMESTAMP queries
  double wallMs = 0.0;  // wall clock between glFinish calls; 0 unless synchronous
  double cpuMs = 0.0;   // the CPU clock's advance over the same span (setCpuClock); 0 without
};

// Times named passes: always with a pair of GL_TIMESTAMP queries, and, when synchronous,
// also by the wall clock between glFinish calls (what a CPU-side pass such as the MBA
// costs, and what llvmpipe's timestamps cannot show).
class PassTimer {
 public:
  void setSynchronous(bool sync) { sync_ = sync; }
  // Called with each pass's name as it begins (a progress display); with it set, the
  // passes are synchronous, so that a pass begins when the one before it has finished.
  void setOnBegin(std::function<void(const std::string&)> f) {
    onBegin_ = std::move(f);
    if (onBegin_) sync_ = true;
  }
  // When synchronous, each pass also takes this clock's advance, in milliseconds: the CPU
  // time of the threads that do a software renderer's work (job/thread_cpu.h).
  void setCpuClock(std::function<double()> clock) { cpuClock_ = std::move(clock); }
  void begin(const std::string& name);
  void end();
  // Waits for the results; returns the times in pass order, merged by name.
  std::vector<PassTime> collect();

 private:
  struct Entry {
    std::string name;
    GlName<detail::deleteQuery> start, stop;
    double wallMs = 0.0, cpuMs = 0.0;
  };
  std::vector<Entry> entries_;
  std::function<void(const std::string&)> onBegin_;
  std::function<double()> cpuClock_;
  bool sync_ = false;
  double wallStart_ = 0.0, cpuStart_ = 0.0;
};

// One pass: a name on the timer for as long as the scope lives. The pointer form times
// nothing when it is null (a part that is timed only when its caller asks, as the GPU
// flow is).
class ScopedPass {
 public:
  ScopedPass(PassTimer& t, const char* name) : ScopedPass(&t, name) {}
  ScopedPass(PassTimer* t, const char* name) : t_(t) {
    if (t_) t_->begin(name);
  }
  ~ScopedPass() {
    if (t_) t_->end();
  }
  ScopedPass(const ScopedPass&) = delete;
  ScopedPass& operator=(const ScopedPass&) = delete;

 private:
  PassTimer* t_;
};

}  // namespace hedcut::gpu
