// The GPU optical flow (src/motion/gpu_flow.h, gpu_motion.h), judged by motion it does not
// share: a photo moved by a known affine map, where the exact flow is known, and the CPU's
// own forward-backward test (motion::consistencyMask) for its mask.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "motion/gpu_flow.h"
#include "motion/gpu_motion.h"
#include "gpu_test.h"
#include "motion/motion.h"

using namespace hedcut;

namespace {

cv::Mat photo() {
  cv::Mat g = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(g.empty());
  return g;
}

// The photo moved by `m` (a point p of it goes to m p).
cv::Mat moved(const cv::Mat& g, const cv::Matx23d& m) {
  cv::Mat out;
  cv::warpAffine(g, out, cv::Mat(m), g.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}
cv::Matx23d turnAndShift(cv::Size size, double degrees, double scale, double dx, double dy) {
  cv::Mat r = cv::getRotationMatrix2D(cv::Point2f(0.5f * static_cast<float>(size.width), 0.5f * static_cast<float>(size.height)),
                                      degrees, scale);
  r.at<double>(0, 2) += dx;
  r.at<double>(1, 2) += dy;
  return cv::Matx23d(r);
}

cv::Mat gpuBackward(const cv::Mat& prev, const cv::Mat& cur) {
  motion::GpuFlow f;
  motion::FlowPyramid a, b;
  f.build(prev, a);
  f.build(cur, b);
  return f.computeMat(b, a);
}

}  // namespace

// A turn, a zoom and a shift of a photo, several pixels at its corners, and a shift of
// 28 px: the GPU flow finds the exact motion to a tenth of a pixel on average, no worse
// than the CPU's DIS with the same settings.
TEST(GpuFlow, RecoversAKnownMotionOfAPhoto) {
  (void)test::context();
  const cv::Mat g = photo();
  for (const cv::Matx23d& m : {turnAndShift(g.size(), 1.5, 1.02, 5.3, -2.7), turnAndShift(g.size(), -3.0, 0.98, -9.6, 4.2),
                               turnAndShift(g.size(), 0.5, 1.0, 24.6, -13.2)}) {
    const cv::Mat cur = moved(g, m), exact = motion::affineBackwardFlow(m, g.size());
    const double gpu = motion::meanEndPointError(gpuBackward(g, cur), exact, 16);
    cv::Mat cpu;
    motion::MotionEstimator(1.0, motion::FlowMethod::DisMediumFull).flow(cur, g, cpu);
    const double cpuEpe = motion::meanEndPointError(cpu, exact, 16);
    std::printf("GPU flow EPE %.4f px, CPU DIS medium-full %.4f px\n", gpu, cpuEpe);
    EXPECT_LT(gpu, 0.1);
    EXPECT_LT(gpu, 1.25 * cpuEpe + 0.01);
  }
}

// A fade (gain and offset) on top of the motion: the patches' means are taken out, so the
// motion is still found.
TEST(GpuFlow, HoldsUnderABrightnessChange) {
  (void)test::context();
  const cv::Mat g = photo();
  const cv::Matx23d m = turnAndShift(g.size(), 1.0, 1.0, 3.4, 2.2);
  cv::Mat cur;
  moved(g, m).convertTo(cur, CV_8U, 0.75, 20.0);
  const double epe = motion::meanEndPointError(gpuBackward(g, cur), motion::affineBackwardFlow(m, g.size()), 16);
  std::printf("GPU flow EPE under a fade %.4f px\n", epe);
  EXPECT_LT(epe, 0.2);
}

// The GPU's forward-backward mask is the CPU's test on the same two flows, pixel for
// pixel but for a few where a bilinear lookup lands on the threshold; its count is the
// mask's; and it marks the strip a moving square uncovers.
TEST(GpuFlow, MaskIsTheCpuTestAndMarksTheUncoveredStrip) {
  (void)test::context();
  const cv::Mat g = photo();
  cv::Mat prev = g.clone(), cur = g.clone();
  const cv::Rect square(150, 100, 70, 70);
  g(square).copyTo(prev(square));
  g(square).copyTo(cur(square + cv::Point(12, 0)));  // the square moves right by 12 px
  cv::rectangle(prev, square, cv::Scalar(255), 2);
  cv::rectangle(cur, square + cv::Point(12, 0), cv::Scalar(255), 2);
  motion::GpuMotion motion(motion::GpuFlowParams{}, 0.0f, /*invertForward=*/false);
  EXPECT_FALSE(motion.next(prev));
  ASSERT_TRUE(motion.next(cur));
  const cv::Mat valid = motion.validMat();
  const cv::Mat cpu = motion::consistencyMask(motion.backwardMat(), motion.forwardMat());
  EXPECT_DOUBLE_EQ(motion.validFraction(), cv::mean(valid)[0]);
  const double agree = static_cast<double>(cv::countNonZero(valid == cpu)) / static_cast<double>(valid.total());
  EXPECT_GT(agree, 0.995);
  // The strip the square left (12 px wide, at its left) was hidden in the previous frame.
  const cv::Rect uncovered(square.x + 2, square.y + 6, 8, square.height - 12);
  EXPECT_LT(cv::mean(valid(uncovered))[0], 0.5);
  // Away from the square the photo stood still: valid.
  EXPECT_GT(cv::mean(valid(cv::Rect(20, 20, 100, 60)))[0], 0.98);
  // A cut: forget() starts a new chain, with no pair until the next frame.
  motion.forget();
  EXPECT_FALSE(motion.next(g));
}

// With the forward flow inverted from the backward one (the warm start's default), the
// GPU's inverse is the CPU's (motion::invertFlow) on the same backward flow, and the mask
// is the CPU's test on the two; a photo turned and shifted is valid nearly everywhere.
TEST(GpuFlow, InvertedForwardFlowIsTheCpuInverse) {
  (void)test::context();
  const cv::Mat g = photo();
  cv::Matx23d m(cv::getRotationMatrix2D(cv::Point2f(g.cols * 0.5f, g.rows * 0.5f), 1.5, 1.0));
  m(0, 2) += 1.3;
  cv::Mat cur = moved(g, m);
  motion::GpuMotion motion;
  EXPECT_FALSE(motion.next(g));
  ASSERT_TRUE(motion.next(cur));
  const cv::Mat b = motion.backwardMat();
  const cv::Mat cpu = motion::invertFlow(b, motion::kFlowInversionSteps);
  EXPECT_LT(motion::meanEndPointError(motion.forwardMat(), cpu, 2), 1e-3);
  const cv::Mat valid = motion.validMat();
  const double agree =
      static_cast<double>(cv::countNonZero(valid == motion::consistencyMask(b, cpu))) / static_cast<double>(valid.total());
  EXPECT_GT(agree, 0.995);
  EXPECT_GT(motion.validFraction(), 0.9);
}

// --warm-flow auto tells a software renderer by its GL_RENDERER string.
TEST(GpuFlow, AutoTellsASoftwareRendererFromAGpu) {
  EXPECT_TRUE(gpu::isSoftwareRenderer("llvmpipe (LLVM 15.0.6, 256 bits)"));
  EXPECT_TRUE(gpu::isSoftwareRenderer("softpipe"));
  EXPECT_TRUE(gpu::isSoftwareRenderer("Google SwiftShader"));
  EXPECT_FALSE(gpu::isSoftwareRenderer("NVIDIA H100 80GB HBM3/PCIe/SSE2"));
  EXPECT_FALSE(gpu::isSoftwareRenderer("AMD Radeon RX 7900 XTX (radeonsi, navi31, LLVM 15.0.6, DRM 3.54)"));
  EXPECT_FALSE(gpu::isSoftwareRenderer("Mesa Intel(R) UHD Graphics 620 (KBL GT2)"));
}
