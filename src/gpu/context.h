#pragma once
// Headless OpenGL 4.5 core context through EGL.
//
// Contract: GpuContext::create() tries the EGL device platform first (real GPUs, NVIDIA
// headless included), then Mesa's surfaceless platform (llvmpipe on CPU-only machines).
// On failure it returns an empty optional and fills `error` with one line naming every
// platform tried and why each failed. The context is made current on the calling thread.
#include <optional>
#include <string>

#include <epoxy/egl.h>

namespace hedcut::gpu {

struct GpuInfo {
  std::string platform;  // "EGL device" or "EGL surfaceless (Mesa)"
  std::string vendor;
  std::string renderer;
  std::string version;
  int maxTextureSize = 0;  // GL_MAX_TEXTURE_SIZE: the largest frame side the pipeline takes
};

// Why a width x height frame does not fit this GPU's textures of at most maxSide pixels
// a side, as "WxH is larger than ..."; empty when it fits or maxSide is 0 (unknown). One
// wording for the still, the video header and the pipeline's own check.
inline std::string textureLimitReason(int width, int height, int maxSide) {
  if (maxSide <= 0 || (width <= maxSide && height <= maxSide)) return {};
  return std::to_string(width) + "x" + std::to_string(height) + " is larger than this GPU's largest texture (" +
         std::to_string(maxSide) + " px a side)";
}

// A renderer that runs on the CPU (Mesa's llvmpipe, softpipe or swrast, SwiftShader), by
// its GL_RENDERER string: there the CPU's optical flow is the cheaper one, on a real GPU
// the GPU's (`--warm-flow auto`).
bool isSoftwareRenderer(const std::string& renderer);

class GpuContext {
 public:
  static std::optional<GpuContext> create(std::string& error);

  GpuContext(GpuContext&& other) noexcept;
  GpuContext& operator=(GpuContext&& other) noexcept;
  GpuContext(const GpuContext&) = delete;
  GpuContext& operator=(const GpuContext&) = delete;
  ~GpuContext();

  const GpuInfo& info() const { return info_; }
  // Makes the context current on this thread again, where another context has been made
  // or ended since (which leaves its own current, or none). Throws GlError.
  void makeCurrent() const;

 private:
  GpuContext() = default;
  void release() noexcept;

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  GpuInfo info_;
};

}  // namespace hedcut::gpu
