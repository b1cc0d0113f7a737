// The carry of the line passes on video warm frames (PipelineParams::carryTolerance,
// pipeline/carry_stage.cpp): blocks far from a change keep their results, and what is
// computed again is what a full computation gives.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>

#include "gpu_test.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

cv::Mat chelseaCrop() {
  const cv::Mat src = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  return src(cv::Rect(60, 40, 256, 192)).clone();
}

// Parameters under which a warm frame's line passes are a function of that frame alone,
// as a cold frame's are: as many ETF iterations warm as cold, and a motion that is valid
// nowhere (no previous ETF blended in, no line hysteresis). A carried block then holds
// exactly what computing it again would give, if its inputs did not change.
PipelineParams frameOnly(float tolerance) {
  PipelineParams p;
  p.carryTolerance = tolerance;
  p.etf.warmIterations = p.etf.iterations = 2;
  return p;
}

Pipeline::Motion stillInvalid(const cv::Mat& frame) {
  return {cv::Mat::zeros(frame.size(), CV_32FC2), cv::Mat::zeros(frame.size(), CV_32F)};
}

double maxDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

}  // namespace

// A change in one corner: the carrying pipeline computes the blocks round it only, and
// its ETF, line map and feature map match, to the bit, those of a pipeline that computes
// every block: the margins cover every pass's footprint.
TEST(GpuCarry, CarriedLinePassesMatchAFullComputation) {
  const cv::Mat a = chelseaCrop();
  cv::Mat b = a.clone();
  // A low-contrast patch, so the frame's largest gradient stays where it was.
  cv::Mat patch = b(cv::Rect(20, 24, 30, 26));
  patch += cv::Scalar(12, 12, 12);
  // And bright specks whose change of T (within the blur's 5 px) reaches the far edges of
  // their blocks, so that the margins have no slack past them.
  cv::Mat c = a.clone();
  for (cv::Point q : {cv::Point(16 * 4 + 10, 16 * 3 + 10), cv::Point(16 * 10 + 10, 16 * 7 + 10), cv::Point(16 * 12 + 10, 16 * 2 + 10)})
    c.at<cv::Vec3b>(q) = cv::Vec3b(255, 255, 255);
  Pipeline carry(frameOnly(1.0f)), full(frameOnly(0.0f));
  const Pipeline::Motion m = stillInvalid(a);
  for (Pipeline* p : {&carry, &full}) p->runFrame(a, nullptr);
  const cv::Mat* frames[] = {&b, &a, &c, &a};
  for (const cv::Mat* f : frames) {
    for (Pipeline* p : {&carry, &full}) p->runFrame(*f, &m);
    const detail::CarryShares s = carry.carryShares();
    std::printf("[ carry ] changed %.3f of the blocks, computed %.3f\n", s.changed, s.computed);
    EXPECT_GT(s.changed, 0.0);
    EXPECT_LT(s.computed, 0.8) << "the changes are small";
    EXPECT_FALSE(s.refused);
    for (Stage st : {Stage::Etf, Stage::Lines, Stage::Features})
      EXPECT_EQ(maxDiff(carry.download(st), full.download(st)), 0.0) << "stage " << static_cast<int>(st);
  }
}

// The same frame again: no block changed, nothing of the line passes runs, the MBA keeps
// its lattice, and the field is the one a full computation gives.
TEST(GpuCarry, SameFrameKeepsEverything) {
  const cv::Mat a = chelseaCrop();
  Pipeline carry(frameOnly(1.0f)), full(frameOnly(0.0f));
  const Pipeline::Motion m = stillInvalid(a);
  for (Pipeline* p : {&carry, &full}) p->runFrame(a, nullptr);
  const cv::Mat lines = carry.download(Stage::Lines);
  for (Pipeline* p : {&carry, &full}) p->runFrame(a, &m);
  const detail::CarryShares s = carry.carryShares();
  EXPECT_EQ(s.changed, 0.0);
  EXPECT_EQ(s.computed, 0.0);
  EXPECT_TRUE(s.latticeKept);
  EXPECT_FALSE(full.carryShares().latticeKept);
  EXPECT_EQ(maxDiff(carry.download(Stage::Lines), lines), 0.0);
  EXPECT_EQ(maxDiff(carry.download(Stage::Field), full.download(Stage::Field)), 0.0);
}

// A slow change adds up: each frame one grey level brighter, under a tolerance of 1.5
// levels. The first step changes no block; the second is two levels from what the
// blocks were computed from, and (almost) every block runs again.
TEST(GpuCarry, SlowChangesAddUpAgainstTheReference) {
  const cv::Mat a = chelseaCrop();
  Pipeline carry(frameOnly(1.5f));
  const Pipeline::Motion m = stillInvalid(a);
  carry.runFrame(a, nullptr);
  double changed[2] = {0, 0};
  for (int k = 1; k <= 2; ++k) {
    cv::Mat f = a + cv::Scalar(k, k, k);
    carry.runFrame(f, &m);
    changed[k - 1] = carry.carryShares().changed;
  }
  std::printf("[ carry ] +1 level: %.3f of the blocks changed; +2 levels: %.3f\n", changed[0], changed[1]);
  EXPECT_EQ(changed[0], 0.0);
  EXPECT_GT(changed[1], 0.9);
}
