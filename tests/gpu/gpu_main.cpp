#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "gpu_test.h"

namespace hedcut::test {
namespace {
std::optional<gpu::GpuContext> gContext;
}

const gpu::GpuContext& context() { return *gContext; }

cv::Mat randomGrid(int w, int h, float lo, float hi, unsigned seed) {
  cv::Mat m(h, w, CV_32FC2);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.at<cv::Vec2f>(y, x) = {u(rng), u(rng)};
  return m;
}

cv::Mat constantField(int w, int h, float radians) {
  return cv::Mat(h, w, CV_32FC2, cv::Scalar(std::cos(radians), std::sin(radians)));
}

}  // namespace hedcut::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // Listing needs no GPU (tests/gpu/check_suites.sh reads the suites so).
  if (GTEST_FLAG_GET(list_tests)) return RUN_ALL_TESTS();
  std::string why;
  hedcut::test::gContext = hedcut::gpu::GpuContext::create(why);
  if (!hedcut::test::gContext) {
    std::printf("SKIP: no EGL/OpenGL 4.5 context: %s\n", why.c_str());
    return 77;
  }
  std::printf("GPU: %s (%s)\n", hedcut::test::gContext->info().renderer.c_str(),
              hedcut::test::gContext->info().platform.c_str());
  const int rc = RUN_ALL_TESTS();
  hedcut::test::gContext.reset();
  // A filter that selects nothing (a suite's name mistyped in tests/CMakeLists.txt) fails
  // rather than passing with no test run.
  if (::testing::UnitTest::GetInstance()->test_to_run_count() == 0) {
    std::printf("FAIL: the filter %s selects no test\n", GTEST_FLAG_GET(filter).c_str());
    return 1;
  }
  return rc;
}
