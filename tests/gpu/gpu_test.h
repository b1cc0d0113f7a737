#pragma once
// Shared by the GPU tests: the one EGL context (made in gpu_main.cpp before any test
// runs; the binary exits 77, CTest's SKIP, when none can be made) and small helpers.
#include <glm/glm.hpp>
#include <opencv2/core.hpp>

#include "core/params.h"
#include "gpu/context.h"

namespace hedcut::test {

const gpu::GpuContext& context();

// A 2-channel float Mat filled with a seeded uniform value in [lo, hi).
cv::Mat randomGrid(int w, int h, float lo, float hi, unsigned seed);
// A constant unit tangent field at angle `radians`.
cv::Mat constantField(int w, int h, float radians);

// The CPU references use GLM's GLSL-shaped vectors, as the shaders they mirror do: a
// two-channel float Mat's texel as a vec2.
inline glm::vec2 vec2At(const cv::Mat& m, int y, int x) {
  const cv::Vec2f v = m.at<cv::Vec2f>(y, x);
  return {v[0], v[1]};
}
// The unit tangent at `radians` and its normal, (-t.y, t.x), as the shaders take it.
inline glm::vec2 tangentAt(float radians) { return {std::cos(radians), std::sin(radians)}; }
inline glm::vec2 normalOf(glm::vec2 t) { return {-t.y, t.x}; }

}  // namespace hedcut::test
