#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gpu_test.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

struct Patch {
  float b;       // the input tone, as stored in 8 bits
  float output;  // mean of the rendering over the patch's interior (hannMean)
};

// Mean of a patch under a Hann window, raised-cosine in x and y: a box's edges cut a
// periodic pattern at whatever phase the lattice has there, and a box d-aligned for an
// ideal lattice is not for a synthesised one, whose period differs a little from d. A
// regular lattice of period 5.8 px (a coarse-start grid on a flat patch) read 0.458 in a
// 24 x 48 box where its local tone, blurred at sigma 3 over the same box, was 0.502;
// the window's weights fall smoothly to zero at its edges, and the pattern's phase no
// longer enters.
double hannMean(const cv::Mat& img, const cv::Rect& r) {
  double s = 0, ws = 0;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const double w = (0.5 - 0.5 * std::cos(2.0 * CV_PI * (x + 0.5) / r.width)) *
                       (0.5 - 0.5 * std::cos(2.0 * CV_PI * (y + 0.5) / r.height));
      s += w * img.at<float>(r.y + y, r.x + x);
      ws += w;
    }
  return s / ws;
}

// A strip of flat gray patches b = 0.10, 0.15, ..., 0.95, each 48 x 96 px, rendered
// without feature lines; the mean is taken over each patch's interior (4 px in from its
// edges) under a Hann window (hannMean).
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
  CV_Assert(r.type() == CV_32FC1);
  for (int i = 0; i < n; ++i) out[static_cast<size_t>(i)].output = static_cast<float>(hannMean(r, cv::Rect(i * pw + 4, 4, pw - 8, ph - 8)));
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

// §6: the ink reproduces the tone within +-0.03 for b in [0.1, 0.95]: the paper's render
// alone (no tone feedback), from the stills' coarse start and from the full-resolution
// start video frames take; and with the feedback (the default) within 0.01, which it
// closes to about 0.002 (docs/method.md §7).
void expectToneBothWays(PipelineParams params, const char* what) {
  // Where the coarse start is not taken (adaptive spacing) both would draw the same.
  const int starts = params.coarseStart() ? 2 : 1;
  for (int k = 0; k < starts; ++k) {
    if (k == 1) params.coarseIterations = 0;
    const std::string start = params.coarseStart() ? ", coarse start" : ", full-resolution start";
    PipelineParams paper = params;
    paper.toneFitRounds = 0;
    expectTone(paper, (what + start + ", no feedback").c_str(), 0.03f);
    expectTone(params, (what + start).c_str(), 0.01f);
  }
}

TEST(GpuTone, DefaultStyleMixingReproducesTone) { expectToneBothWays(PipelineParams{}, "default (s_max = 3)"); }

// §6.4's dot-shape enhancement re-centres the dots in their cells; the tone holds.
TEST(GpuTone, DotEnhancementReproducesTone) {
  expectToneBothWays(PipelineParams{.enhanceDots = true}, "with dot-shape enhancement");
}

// Tone-adaptive spacing (end of §5.2, §7.2): a denser grid in dark tone, with primitives
// sized for the local spacing; the tone holds as with the fixed one.
TEST(GpuTone, AdaptiveSpacingReproducesTone) {
  expectToneBothWays(PipelineParams{.adaptive = {.enabled = true}}, "with adaptive spacing 0.5,1");
  expectToneBothWays(PipelineParams{.enhanceDots = true, .adaptive = {.enabled = true, .minScale = 0.4f, .maxScale = 0.8f}},
                     "adaptive 0.4,0.8 with enhancement");
}

TEST(GpuTone, PureHatchingReproducesTone) { expectToneBothWays(PipelineParams{.sMax = 0.0f}, "pure hatching (s_max = 0)"); }

// Pure stippling, the two dot-area models on their own (no feedback, which hides the
// difference): the exact disc area within 0.01, Appendix B's approximation, which
// overlaps dots in the dark end differently, worse (0.062 on this ramp from the coarse
// start, 0.074 from the full-resolution one, against the exact area's 0.005 and 0.016;
// docs/method.md), with a bound of its own so that it cannot drift unseen.
TEST(GpuTone, PureStipplingExactAreaReproducesTone) {
  for (int coarse : {5, 0}) {
    const float exact = expectTone(PipelineParams{.coarseIterations = coarse, .sMax = 100.0f, .toneFitRounds = 0, .dotModel = DotModel::Exact},
                                   coarse ? "pure stippling, exact area, coarse start" : "pure stippling, exact area", coarse ? 0.01f : 0.025f);
    const float appB = expectTone(PipelineParams{.coarseIterations = coarse, .sMax = 100.0f, .toneFitRounds = 0, .dotModel = DotModel::AppendixB},
                                  coarse ? "pure stippling, Appendix B, coarse start" : "pure stippling, Appendix B", 0.08f);
    EXPECT_LT(exact, appB);
  }
}

namespace {

// A straight structure grid at `angle` shifted by `offset` px along `dir`, as phases:
// x0 counts along the normal, x1 along the tangent (stripe_common.glsl).
cv::Mat shiftedGrid(int w, int h, float angle, glm::vec2 shift, float d) {
  const glm::vec2 t = test::tangentAt(angle), n = test::normalOf(t);
  cv::Mat g(h, w, CV_32FC4);
  auto fold = [d](float x) { x -= d * std::floor(x / d); return x; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec2 q = glm::vec2(x, y) - shift;
      const float x0 = fold(glm::dot(q, n) + 0.37f), x1 = fold(glm::dot(q, t) + 1.21f);
      g.at<cv::Vec4f>(y, x) = {std::min(x0, d - x0), std::min(x1, d - x1), x0, x1};
    }
  return g;
}

// Gaussian-weighted mean (sigma 40 px about the centre): a fixed window's edges would
// cut a moving periodic pattern and change its mean by themselves.
double weightedMean(const cv::Mat& img) {
  double s = 0, ws = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double dx = x - img.cols / 2.0, dy = y - img.rows / 2.0, w = std::exp(-(dx * dx + dy * dy) / (2 * 40.0 * 40.0));
      s += w * img.at<float>(y, x);
      ws += w;
    }
  return s / ws;
}

// The spread (max - min) of the mean tone as the grid moves in 0.1 px steps over 1 px.
// `ramp` renders on the CPU with the paper's band ramp on the folded distances instead,
// the model the exact coverage replaced, to show that the yardstick tells them apart.
double toneSpreadUnderShift(const PipelineParams& params, float b, float angle, bool ramp) {
  const int w = 320, h = 320;
  const float d = static_cast<float>(params.spacing);
  Pipeline p(params);
  p.resize(w, h);
  p.setStage(Stage::Tone, cv::Mat(h, w, CV_32FC1, cv::Scalar(b)));
  p.setStage(Stage::Lines, cv::Mat(h, w, CV_32FC2, cv::Scalar(1.0f, 0.0f)));
  p.setStage(Stage::Field, test::constantField(w, h, angle));
  const glm::vec2 dir(0.6f, 0.8f);
  double lo = 1e9, hi = -1e9;
  for (int k = 0; k <= 10; ++k) {
    const cv::Mat g = shiftedGrid(w, h, angle, dir * (0.1f * static_cast<float>(k)), d);
    cv::Mat out;
    if (ramp) {
      out.create(h, w, CV_32FC1);
      const bool hatch = params.sMax < 1.0f;
      const float s = d * std::sqrt((1.0f - b) / 3.14159265f), e = 0.5f * d * (1.0f - std::sqrt(b));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const cv::Vec4f v = g.at<cv::Vec4f>(y, x);
          const float dist = hatch ? std::min(v[0], v[1]) : std::hypot(v[0], v[1]), edge = hatch ? e : s;
          out.at<float>(y, x) = 1.0f - std::clamp(edge + 0.5f - dist, 0.0f, 1.0f);
        }
    } else {
      p.setStage(Stage::GridPhase, g);
      p.renderPass();
      out = p.download(Stage::Output);
    }
    const double m = weightedMean(out);
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  return hi - lo;
}

}  // namespace

// Ink is the covered area of each pixel's square (render.comp), so a primitive moved by a
// sub-pixel amount keeps its total ink: as a dot field and a hatch field move in 0.1 px
// steps, the mean tone stays within 0.002. Grids along the pixel axes, where every primitive
// has the same sub-pixel offset, were the worst case
// of the paper's ramp, which the same measure shows failing.
TEST(GpuTone, SubPixelMovesKeepTheTone) {
  const PipelineParams dots{.sMax = 100.0f, .drawLines = false}, hatch{.sMax = 0.0f, .drawLines = false};
  for (float angle : {0.0f, 0.4f}) {
    for (float b : {0.9f, 0.75f, 0.5f}) {
      const double sd = toneSpreadUnderShift(dots, b, angle, false), sh = toneSpreadUnderShift(hatch, b, angle, false);
      std::printf("[ tone     ] angle %.2f, b %.2f: mean tone spread under 0.1 px moves: dots %.5f, hatching %.5f\n",
                  angle, b, sd, sh);
      EXPECT_LE(sd, 0.002) << "dots, b " << b << ", angle " << angle;
      EXPECT_LE(sh, 0.002) << "hatching, b " << b << ", angle " << angle;
    }
  }
  const double rampDots = toneSpreadUnderShift(dots, 0.9f, 0.0f, true), rampHatch = toneSpreadUnderShift(hatch, 0.5f, 0.0f, true);
  std::printf("[ tone     ] the band ramp on the same moves: dots %.5f, hatching %.5f\n", rampDots, rampHatch);
  EXPECT_GT(std::max(rampDots, rampHatch), 0.002);
}

namespace {

// Mean |render - T| over the interior (12 px in), both blurred at sigma = d / 2: the
// local tone error a few dots wide, which the tone feedback closes.
double localToneError(const cv::Mat& render, const cv::Mat& tone, float sigma) {
  cv::Mat a, b, diff;
  cv::GaussianBlur(render, a, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(tone, b, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  cv::absdiff(a, b, diff);
  return cv::mean(diff(cv::Rect(12, 12, diff.cols - 24, diff.rows - 24)))[0];
}

}  // namespace

// The tone feedback (tone_fit.comp): on real photographs, whose grids have stretched,
// squeezed and merged cells that Appendix B's tone does not know, the render's local
// tone follows the tone map with under 0.6 times the error of the paper's render alone (about
// half, measured: docs/method.md); and
// the feedback changes the primitives' sizes only, so the same pixels hatch.
TEST(GpuTone, FeedbackFollowsTheToneMapOnTheBundledStills) {
  for (const char* name : {"chelsea", "coffee"}) {
    const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/" + name + ".png", cv::IMREAD_COLOR);
    ASSERT_FALSE(bgr.empty());
    PipelineParams paper;
    paper.toneFitRounds = 0;
    const PipelineParams fitted;
    ASSERT_GT(fitted.toneFitRounds, 0);
    Pipeline a(paper), b(fitted);
    const cv::Mat ra = a.run(bgr), rb = b.run(bgr);
    const float sigma = fitted.toneFitSigma();
    const double ea = localToneError(ra, a.download(Stage::Tone), sigma);
    const double eb = localToneError(rb, b.download(Stage::Tone), sigma);
    std::printf("[ tone     ] %s: mean local tone error %.4f without the feedback, %.4f with %d rounds\n", name, ea, eb,
                fitted.toneFitRounds);
    EXPECT_LT(eb, 0.6 * ea) << name;
    cv::Mat diff;
    cv::absdiff(a.download(Stage::Style), b.download(Stage::Style), diff);
    EXPECT_EQ(cv::countNonZero(diff), 0) << name << ": the feedback switched pixels between dots and hatching";
  }
}
