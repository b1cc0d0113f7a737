#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdio>

#include "gpu_test.h"
#include "metrics/quality.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

// The dots of a photo's pure-stippling rendering without lines, otherwise with `params`.
metrics::DotStats stippleDots(const cv::Mat& bgr, PipelineParams params) {
  params.sMax = 100.0f;
  params.drawLines = false;
  return metrics::measureDots(Pipeline(params).run(bgr), 6.0);
}
// The tone PSNR of a photo's rendering with `params` (lines on by default).
double tonePsnr(const cv::Mat& bgr, const PipelineParams& params) {
  return metrics::blurredPsnr(Pipeline(params).run(bgr), metrics::luminance(bgr), 4.0);
}

}  // namespace

// The quality the paper claims, on the bundled photos at the default settings:
//  - alignment: median deviation of the four-neighbour gaps from 90 deg <= 8 deg
//    (blue-noise or Lloyd stippling gives about 30 deg), on a --no-lines --smax 100
//    rendering;
//  - spacing: coefficient of variation of nearest-neighbour spacing <= 0.12;
//  - tone: PSNR of the output blurred at sigma 4 against the blurred input >= 22 dB,
//    with lines on.
TEST(GpuQuality, BundledPhotosMeetTheTargets) {
  for (const char* name : {"chelsea.png", "coffee.png"}) {
    const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/" + name, cv::IMREAD_COLOR);
    ASSERT_FALSE(bgr.empty()) << name;
    const double psnr = tonePsnr(bgr, PipelineParams{});
    const auto st = stippleDots(bgr, PipelineParams{});
    std::printf("[ quality  ] %-12s alignment %.2f deg (%zu of %zu dots), spacing CV %.3f, tone PSNR %.2f dB\n", name,
                st.medianDeviationDeg, st.measured, st.dots, st.spacingCv, psnr);
    EXPECT_GT(st.measured, 500u) << name;
    EXPECT_LE(st.medianDeviationDeg, 8.0) << name;
    EXPECT_LE(st.spacingCv, 0.12) << name;
    EXPECT_GE(psnr, 22.0) << name;
  }
}

// The coarse-to-fine start (PipelineParams::coarseIterations, the stills' default): on the
// bundled photos its grid is better aligned than the full-resolution start's (which video
// frames take), with the spacing and tone targets still held (docs/quality.md has the
// figures).
TEST(GpuQuality, CoarseStartAlignsPhotosBetter) {
  for (const char* name : {"chelsea.png", "coffee.png"}) {
    const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/" + name, cv::IMREAD_COLOR);
    ASSERT_FALSE(bgr.empty()) << name;
    const PipelineParams coarse{.coarseIterations = 5}, full{.coarseIterations = 0};
    ASSERT_TRUE(coarse.coarseStart());
    ASSERT_FALSE(full.coarseStart());
    const auto st = stippleDots(bgr, coarse);
    const auto base = stippleDots(bgr, full);
    const double psnr = tonePsnr(bgr, coarse);
    std::printf("[ quality  ] %-12s coarse start: alignment %.2f deg (full-resolution start %.2f), spacing CV %.3f, tone PSNR %.2f dB\n",
                name, st.medianDeviationDeg, base.medianDeviationDeg, st.spacingCv, psnr);
    EXPECT_GT(st.measured, 500u) << name;
    EXPECT_LT(st.medianDeviationDeg, base.medianDeviationDeg - 0.5) << name;
    EXPECT_LE(st.spacingCv, 0.12) << name;
    EXPECT_GE(psnr, 22.0) << name;
  }
}
