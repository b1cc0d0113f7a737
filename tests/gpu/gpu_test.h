#pragma once
// Shared by the GPU tests: the one EGL context (made in gpu_main.cpp before any test
// runs; the binary exits 77, CTest's SKIP, when none can be made) and small helpers.
#include <opencv2/core.hpp>

#include "core/params.h"
#include "gpu/context.h"

namespace hedcut::test {

const gpu::GpuContext& context();

// A 2-channel float Mat filled with a seeded uniform value in [lo, hi).
cv::Mat randomGrid(int w, int h, float lo, float hi, unsigned seed);
// A constant unit tangent field at angle `radians`.
cv::Mat constantField(int w, int h, float radians);

}  // namespace hedcut::test
