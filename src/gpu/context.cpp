#include "gpu/context.h"
#include "gpu/gl.h"
#include "gpu/program_pool.h"

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstring>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

namespace hedcut::gpu {
namespace {

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE: return "EGL_BAD_SURFACE";
    default: return "EGL error " + std::to_string(e);
  }
}

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// A process may hold several contexts on one display (a program's and a library caller's,
// or two Stylizers): eglInitialize of an initialised display does nothing, but one
// eglTerminate ends it for every context on it. So each context holds its display, and
// the last to go terminates it.
std::mutex displayMutex;
std::map<EGLDisplay, int> displayHolders;

void holdDisplay(EGLDisplay dpy) {
  std::lock_guard<std::mutex> lock(displayMutex);
  ++displayHolders[dpy];
}

void dropDisplay(EGLDisplay dpy) {
  std::lock_guard<std::mutex> lock(displayMutex);
  const auto it = displayHolders.find(dpy);
  if (it != displayHolders.end() && --it->second > 0) return;
  if (it != displayHolders.end()) displayHolders.erase(it);
  eglTerminate(dpy);
}

// Initialises `dpy`, binds desktop GL and makes a 4.5 core context current without a
// surface. Returns the context or EGL_NO_CONTEXT with `why` set.
EGLContext makeCoreContext(EGLDisplay dpy, std::string& why) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(dpy, &major, &minor)) {
    why = "eglInitialize: " + eglErrorName(eglGetError());
    return EGL_NO_CONTEXT;
  }
  holdDisplay(dpy);
  const char* exts = eglQueryString(dpy, EGL_EXTENSIONS);
  if (!hasExtension(exts, "EGL_KHR_surfaceless_context")) {
    why = "no EGL_KHR_surfaceless_context";
    dropDisplay(dpy);
    return EGL_NO_CONTEXT;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "eglBindAPI(OpenGL): " + eglErrorName(eglGetError());
    dropDisplay(dpy);
    return EGL_NO_CONTEXT;
  }
  EGLConfig config = nullptr;
  if (!hasExtension(exts, "EGL_KHR_no_config_context") &&
      !hasExtension(exts, "EGL_MESA_configless_context")) {
    const EGLint cfgAttr[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLint n = 0;
    if (!eglChooseConfig(dpy, cfgAttr, &config, 1, &n) || n < 1) {
      why = "no OpenGL-renderable EGL config";
      dropDisplay(dpy);
      return EGL_NO_CONTEXT;
    }
  }
  const EGLint ctxAttr[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK,
                            EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, config, EGL_NO_CONTEXT, ctxAttr);
  if (ctx == EGL_NO_CONTEXT) {
    why = "no OpenGL 4.5 core context (" + eglErrorName(eglGetError()) + ")";
    dropDisplay(dpy);
    return EGL_NO_CONTEXT;
  }
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) {
    why = "eglMakeCurrent: " + eglErrorName(eglGetError());
    eglDestroyContext(dpy, ctx);
    dropDisplay(dpy);
    return EGL_NO_CONTEXT;
  }
  return ctx;
}

std::string glString(GLenum name) {
  const auto* s = reinterpret_cast<const char*>(glGetString(name));
  return s ? s : "?";
}

}  // namespace

std::optional<GpuContext> GpuContext::create(std::string& error) {
  std::vector<std::string> tried;
  const char* clientExts = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);

  auto finish = [](EGLDisplay dpy, EGLContext ctx, const char* platform) {
    GpuContext c;
    c.display_ = dpy;
    c.context_ = ctx;
    c.info_ = {platform, glString(GL_VENDOR), glString(GL_RENDERER), glString(GL_VERSION), 0};
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &c.info_.maxTextureSize);
    return c;
  };

  // 1. EGL device platform: one display per GPU, no window system needed.
  if (hasExtension(clientExts, "EGL_EXT_platform_device") &&
      hasExtension(clientExts, "EGL_EXT_device_enumeration")) {
    EGLint count = 0;
    eglQueryDevicesEXT(0, nullptr, &count);
    std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count > 0 ? count : 0));
    if (count > 0) eglQueryDevicesEXT(count, devices.data(), &count);
    if (count <= 0) tried.push_back("EGL device: no devices");
    for (EGLint i = 0; i < count; ++i) {
      // Mesa lists its software rasteriser as a device too; prefer hardware, and let the
      // surfaceless path below pick up llvmpipe under its usual name.
      const char* devExts = eglQueryDeviceStringEXT(devices[static_cast<size_t>(i)], EGL_EXTENSIONS);
      if (hasExtension(devExts, "EGL_MESA_device_software")) continue;
      EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT,
                                                devices[static_cast<size_t>(i)], nullptr);
      if (dpy == EGL_NO_DISPLAY) {
        tried.push_back("EGL device " + std::to_string(i) + ": no display");
        continue;
      }
      std::string why;
      EGLContext ctx = makeCoreContext(dpy, why);
      if (ctx != EGL_NO_CONTEXT) return finish(dpy, ctx, "EGL device");
      tried.push_back("EGL device " + std::to_string(i) + ": " + why);
    }
    if (count > 0 && tried.empty()) tried.push_back("EGL device: software devices only");
  } else {
    tried.push_back("EGL device: platform not supported by the EGL library");
  }

  // 2. Mesa surfaceless platform: llvmpipe on CPU-only machines.
  if (hasExtension(clientExts, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay dpy = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (dpy == EGL_NO_DISPLAY) {
      tried.push_back("EGL surfaceless: no display");
    } else {
      std::string why;
      EGLContext ctx = makeCoreContext(dpy, why);
      if (ctx != EGL_NO_CONTEXT) return finish(dpy, ctx, "EGL surfaceless (Mesa)");
      tried.push_back("EGL surfaceless: " + why);
    }
  } else {
    tried.push_back("EGL surfaceless: platform not supported by the EGL library");
  }

  error = "no OpenGL 4.5 context: ";
  for (size_t i = 0; i < tried.size(); ++i) error += (i ? "; " : "") + tried[i];
  return std::nullopt;
}

GpuContext::GpuContext(GpuContext&& o) noexcept
    : display_(std::exchange(o.display_, EGL_NO_DISPLAY)),
      context_(std::exchange(o.context_, EGL_NO_CONTEXT)),
      info_(std::move(o.info_)) {}

GpuContext& GpuContext::operator=(GpuContext&& o) noexcept {
  if (this != &o) {
    release();
    display_ = std::exchange(o.display_, EGL_NO_DISPLAY);
    context_ = std::exchange(o.context_, EGL_NO_CONTEXT);
    info_ = std::move(o.info_);
  }
  return *this;
}

GpuContext::~GpuContext() { release(); }

void GpuContext::makeCurrent() const {
  if (eglGetCurrentContext() == context_) return;
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
    throw GlError("eglMakeCurrent: " + eglErrorName(eglGetError()));
}

void GpuContext::release() noexcept {
  if (display_ == EGL_NO_DISPLAY) return;
  // The pooled programs go with their context (a later context may get the same handle),
  // deleted while it is current.
  if (context_ != EGL_NO_CONTEXT &&
      (eglGetCurrentContext() == context_ || eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)))
    ProgramPool::clearCurrent();
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
  dropDisplay(display_);
  display_ = EGL_NO_DISPLAY;
  context_ = EGL_NO_CONTEXT;
}

bool isSoftwareRenderer(const std::string& renderer) {
  for (const char* name : {"llvmpipe", "softpipe", "swrast", "SwiftShader", "Software Rasterizer"})
    if (renderer.find(name) != std::string::npos) return true;
  return false;
}

}  // namespace hedcut::gpu
