#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "gpu_test.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

struct Patch {
  float b;       // the input tone, as stored in 8 bits
  float output;  // mean of the rendering over the patch's centre
};

// A strip of flat gray patches b = 0.10, 0.15, ..., 0.95, each 48 x 96 px, rendered
// without feature lines; the mean is taken over each patch's central 24 x 48 px (whole
// grid cells, away from the patch edges).
std::vector<Patch> toneRamp(PipelineParams params) {
  const int pw = 48, ph = 96, n = 18;
  cv::Mat img(ph, pw * n, CV_8UC3);
  std::vector<Patch> out;
  for (int i = 0; i < n; ++i) {
    const int v = static_cast<int>(std::lround((0.10 + 0.05 * i) * 255.0));
    img(cv::Rect(i * pw, 0, pw, ph)).setTo(cv::Scalar(v, v, v));
    out.push_back({static_cast<float>(v) / 255.0f, 0.0f});
  }
  params.drawLines = false;
  Pipeline p(params);
  const cv::Mat r = p.run(img);
  for (int i = 0; i < n; ++i) out[static_cast<size_t>(i)].output = static_cast<float>(cv::mean(r(cv::Rect(i * pw + 12, 24, 24, 48)))[0]);
  return out;
}

float expectTone(const PipelineParams& params, const char* what, float tolerance) {
  float worst = 0.0f;
  for (const Patch& p : toneRamp(params)) {
    EXPECT_NEAR(p.output, p.b, tolerance) << what << ": tone " << p.b;
    worst = std::max(worst, std::abs(p.output - p.b));
    if (std::getenv("HEDCUT_TEST_VERBOSE")) std::printf("  b %.3f -> %.3f\n", p.b, p.output);
  }
  std::printf("[ tone     ] %-40s worst |mean - b| = %.4f\n", what, worst);
  return worst;
}

}  // namespace

// §6: the ink reproduces the tone within +-0.03 for b in [0.1, 0.95].
TEST(GpuTone, DefaultStyleMixingReproducesTone) { expectTone(PipelineParams{}, "default (s_max = 3, Appendix B)", 0.03f); }

TEST(GpuTone, PureHatchingReproducesTone) { expectTone(PipelineParams{.sMax = 0.0f}, "pure hatching (s_max = 0)", 0.03f); }

// Pure stippling: the dark end overlaps dots, where the synthesized grid's flattened
// peaks (a period a little over d leaves t at d/2 over a plateau) widen the white
// corners; 0.04 is what the exact dot area reaches there. Appendix B's approximation
// does worse (docs/method.md gives both figures), which this checks too.
TEST(GpuTone, PureStipplingExactAreaReproducesTone) {
  const float exact = expectTone(PipelineParams{.sMax = 100.0f, .dotModel = DotModel::Exact},
                                 "pure stippling, exact dot area", 0.04f);
  const float appB = expectTone(PipelineParams{.sMax = 100.0f, .dotModel = DotModel::AppendixB},
                                "pure stippling, Appendix B", 1.0f);
  EXPECT_LT(exact, appB);
}
