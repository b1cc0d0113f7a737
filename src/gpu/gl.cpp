#include "gpu/gl.h"

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cstring>
#include <string_view>

namespace hedcut::gpu {

namespace {
const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    default: return "GL error";
  }
}

struct PixelLayout {
  GLenum format, type;
};
PixelLayout layoutFor(GLenum internalFormat, int channels) {
  const bool integer = internalFormat == GL_RG32I || internalFormat == GL_R32I ||
                       internalFormat == GL_RGBA32I;
  GLenum f = GL_RGBA;
  switch (channels) {
    case 1: f = integer ? GL_RED_INTEGER : GL_RED; break;
    case 2: f = integer ? GL_RG_INTEGER : GL_RG; break;
    case 3: f = integer ? GL_RGB_INTEGER : GL_RGB; break;
    default: f = integer ? GL_RGBA_INTEGER : GL_RGBA; break;
  }
  return {f, integer ? GLenum(GL_INT) : GLenum(GL_FLOAT)};
}
}  // namespace

void checkGl(const char* where) {
  std::string errs;
  for (int i = 0; i < 16; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    errs += std::string(errs.empty() ? "" : ", ") + glErrorName(e);
  }
  if (!errs.empty()) throw GlError(std::string(where) + ": " + errs);
}

Texture::Texture(int width, int height, GLenum internalFormat) : w_(width), h_(height), fmt_(internalFormat) {
  GLuint id = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &id);
  name_ = GlName<detail::deleteTexture>(id);
  glTextureStorage2D(id, 1, internalFormat, width, height);
  glTextureParameteri(id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  checkGl("texture allocation");
}

void Texture::upload(const float* data, int channels) {
  const PixelLayout l = layoutFor(fmt_, channels);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(id(), 0, 0, 0, w_, h_, l.format, l.type, data);
  checkGl("texture upload");
}

std::vector<float> Texture::download(int channels) const {
  std::vector<float> out(static_cast<size_t>(w_) * h_ * channels);
  const PixelLayout l = layoutFor(fmt_, channels);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(id(), 0, l.format, l.type, static_cast<GLsizei>(out.size() * sizeof(float)), out.data());
  checkGl("texture download");
  return out;
}

void Texture::downloadRows(int y0, int rows, int channels, float* dst) const {
  const PixelLayout l = layoutFor(fmt_, channels);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const size_t bytes = static_cast<size_t>(w_) * static_cast<size_t>(rows) * static_cast<size_t>(channels) * sizeof(float);
  glGetTextureSubImage(id(), 0, 0, y0, 0, w_, rows, 1, l.format, l.type, static_cast<GLsizei>(bytes), dst);
  checkGl("texture download");
}

void ensureTexture(Texture& tex, int width, int height, GLenum internalFormat) {
  if (tex && tex.width() == width && tex.height() == height && tex.format() == internalFormat) return;
  tex = Texture(width, height, internalFormat);
}

Buffer::Buffer(size_t bytes, const void* data) : bytes_(bytes) {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  name_ = GlName<detail::deleteBuffer>(id);
  glNamedBufferData(id, static_cast<GLsizeiptr>(bytes), data, GL_DYNAMIC_DRAW);
  checkGl("buffer allocation");
}

void Buffer::upload(const void* data, size_t bytes) {
  if (bytes > bytes_) throw GlError("buffer upload: larger than the buffer");
  glNamedBufferSubData(id(), 0, static_cast<GLsizeiptr>(bytes), data);
  checkGl("buffer upload");
}

void Buffer::download(void* data, size_t bytes) const {
  glGetNamedBufferSubData(id(), 0, static_cast<GLsizeiptr>(bytes), data);
  checkGl("buffer download");
}

ComputeProgram::ComputeProgram(const std::string& name, const std::string& source, glm::ivec2 run)
    : label_(name), run_(std::max(run.x, 1), std::max(run.y, 1)) {
  GLuint sh = glCreateShader(GL_COMPUTE_SHADER);
  const char* src = source.c_str();
  glShaderSource(sh, 1, &src, nullptr);
  glCompileShader(sh);
  GLint ok = 0, len = 0;
  glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
  glGetShaderiv(sh, GL_INFO_LOG_LENGTH, &len);
  std::string log(static_cast<size_t>(len > 1 ? len : 1), '\0');
  if (len > 1) glGetShaderInfoLog(sh, len, nullptr, log.data());
  log.resize(std::strlen(log.c_str()));
  if (!ok) {
    glDeleteShader(sh);
    throw GlError("shader " + name + " failed to compile: " + log);
  }
  warnings_ = log;
  GLuint prog = glCreateProgram();
  glAttachShader(prog, sh);
  glLinkProgram(prog);
  glDeleteShader(sh);
  name_ = GlName<detail::deleteProgram>(prog);
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    glGetProgramiv(prog, GL_INFO_LOG_LENGTH, &len);
    std::string plog(static_cast<size_t>(len > 1 ? len : 1), '\0');
    if (len > 1) glGetProgramInfoLog(prog, len, nullptr, plog.data());
    throw GlError("shader " + name + " failed to link: " + plog);
  }
  glGetProgramiv(prog, GL_COMPUTE_WORK_GROUP_SIZE, groupSize_);
  source_ = source;
  // The units of the samplers and images (their uniform's value, which layout(binding)
  // sets) and of the storage blocks.
  auto resourceName = [prog](GLenum iface, GLuint i) {
    GLint nameLen = 0;
    const GLenum prop = GL_NAME_LENGTH;
    glGetProgramResourceiv(prog, iface, i, 1, &prop, 1, nullptr, &nameLen);
    std::string n(static_cast<size_t>(std::max(nameLen, 1)), '\0');
    glGetProgramResourceName(prog, iface, i, nameLen, nullptr, n.data());
    n.resize(std::strlen(n.c_str()));
    return n;
  };
  GLint count = 0;
  glGetProgramInterfaceiv(prog, GL_UNIFORM, GL_ACTIVE_RESOURCES, &count);
  for (GLuint i = 0; i < static_cast<GLuint>(count); ++i) {
    const GLenum props[2] = {GL_TYPE, GL_LOCATION};
    GLint v[2] = {0, -1};
    glGetProgramResourceiv(prog, GL_UNIFORM, i, 2, props, 2, nullptr, v);
    switch (v[0]) {
      case GL_SAMPLER_2D: case GL_INT_SAMPLER_2D: case GL_UNSIGNED_INT_SAMPLER_2D:
      case GL_IMAGE_2D: case GL_INT_IMAGE_2D: case GL_UNSIGNED_INT_IMAGE_2D: {
        GLint unit = 0;
        glGetUniformiv(prog, v[1], &unit);
        units_.emplace_back(resourceName(GL_UNIFORM, i), unit);
        break;
      }
      default: break;
    }
  }
  glGetProgramInterfaceiv(prog, GL_SHADER_STORAGE_BLOCK, GL_ACTIVE_RESOURCES, &count);
  for (GLuint i = 0; i < static_cast<GLuint>(count); ++i) {
    const GLenum prop = GL_BUFFER_BINDING;
    GLint unit = 0;
    glGetProgramResourceiv(prog, GL_SHADER_STORAGE_BLOCK, i, 1, &prop, 1, nullptr, &unit);
    units_.emplace_back(resourceName(GL_SHADER_STORAGE_BLOCK, i), unit);
  }
  checkGl(("program " + name).c_str());
}

GLint ComputeProgram::unitOf(const char* name) const {
  for (const auto& [n, unit] : units_)
    if (n == name) return unit;
  // Not active: declared but unused in this variant (nothing to bind), or not declared.
  const std::string_view src(source_), want(name);
  for (size_t at = src.find(want); at != std::string_view::npos; at = src.find(want, at + 1)) {
    auto ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    const bool startOk = at == 0 || !ident(src[at - 1]);
    const bool endOk = at + want.size() >= src.size() || !ident(src[at + want.size()]);
    if (startOk && endOk) return -1;
  }
  throw GlError("program " + label_ + " declares no sampler, image or buffer named " + name);
}

void ComputeProgram::sample(const char* name, const Texture& tex, Filter filter) const {
  const GLint unit = unitOf(name);
  if (unit < 0) return;
  glBindTextureUnit(static_cast<GLuint>(unit), tex.id());
  // A texture not allocated (a still's video-only state) leaves the unit empty: the
  // shader reads it only on the video path.
  if (tex.id() == 0) return;
  const GLint f = filter == Filter::Linear ? GL_LINEAR : GL_NEAREST;
  glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, f);
  glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, f);
}

void ComputeProgram::image(const char* name, const Texture& tex, GLenum access) const {
  const GLint unit = unitOf(name);
  if (unit < 0) return;
  glBindImageTexture(static_cast<GLuint>(unit), tex.id(), 0, GL_FALSE, 0, access, tex.format());
}

void ComputeProgram::storage(const char* block, const Buffer& buf) const {
  const GLint unit = unitOf(block);
  if (unit < 0) return;
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, static_cast<GLuint>(unit), buf.id());
}

GLint ComputeProgram::uniform(const char* uname) const {
  for (const auto& [n, loc] : uniforms_)
    if (n == uname) return loc;
  const GLint loc = glGetUniformLocation(id(), uname);
  uniforms_.emplace_back(uname, loc);
  return loc;
}

void ComputeProgram::dispatch2D(int width, int height) const {
  use();
  const int gx = std::max(groupSize_[0], 1) * run_.x, gy = std::max(groupSize_[1], 1) * run_.y;
  glDispatchCompute(static_cast<GLuint>((width + gx - 1) / gx), static_cast<GLuint>((height + gy - 1) / gy), 1);
  // Command: a pass may write the group counts of a later dispatchIndirect.
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                  GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT);
  checkGl(label_.c_str());
}

void ComputeProgram::dispatchGroups(int groupsX, int groupsY) const {
  use();
  glDispatchCompute(static_cast<GLuint>(groupsX), static_cast<GLuint>(groupsY), 1);
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                  GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT);
  checkGl(label_.c_str());
}

void ComputeProgram::dispatchIndirect(const Buffer& args, GLintptr offset) const {
  use();
  glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, args.id());
  glDispatchComputeIndirect(offset);
  glBindBuffer(GL_DISPATCH_INDIRECT_BUFFER, 0);
  glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                  GL_SHADER_STORAGE_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT);
  checkGl(label_.c_str());
}

namespace {
double nowMs() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

void PassTimer::begin(const std::string& name) {
  if (onBegin_) onBegin_(name);
  Entry e;
  GLuint q[2];
  glGenQueries(2, q);
  e.name = name;
  e.start = GlName<detail::deleteQuery>(q[0]);
  e.stop = GlName<detail::deleteQuery>(q[1]);
  if (sync_) {
    glFinish();
    wallStart_ = nowMs();
    if (cpuClock_) cpuStart_ = cpuClock_();
  }
  glQueryCounter(q[0], GL_TIMESTAMP);
  entries_.push_back(std::move(e));
}

void PassTimer::end() {
  if (entries_.empty()) return;
  glQueryCounter(entries_.back().stop.id(), GL_TIMESTAMP);
  if (sync_) {
    glFinish();
    entries_.back().wallMs = nowMs() - wallStart_;
    if (cpuClock_) entries_.back().cpuMs = cpuClock_() - cpuStart_;
  }
}

std::vector<PassTime> PassTimer::collect() {
  std::vector<PassTime> out;
  for (auto& e : entries_) {
    GLuint64 a = 0, b = 0;
    glGetQueryObjectui64v(e.start.id(), GL_QUERY_RESULT, &a);
    glGetQueryObjectui64v(e.stop.id(), GL_QUERY_RESULT, &b);
    const double ms = b > a ? static_cast<double>(b - a) * 1e-6 : 0.0;
    auto it = std::find_if(out.begin(), out.end(), [&](const PassTime& t) { return t.name == e.name; });
    if (it == out.end()) out.push_back({e.name, ms, e.wallMs, e.cpuMs});
    else {
      it->gpuMs += ms;
      it->wallMs += e.wallMs;
      it->cpuMs += e.cpuMs;
    }
  }
  entries_.clear();
  return out;
}

}  // namespace hedcut::gpu
