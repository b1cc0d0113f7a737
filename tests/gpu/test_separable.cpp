// The separable passes read their window once for a run of pixels along their axis
// (common.glsl, RUN): each output pixel must still be its own formula's, at the frame's
// edges and across the runs' and work groups' boundaries. Frames of odd sizes, so that
// the last run and the last group are partial.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "gpu_test.h"
#include "pipeline/pass_util.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

// A crop of chelsea of an odd size: neither side a multiple of a run or of 16.
cv::Mat oddCrop() {
  const cv::Mat src = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  return src(cv::Rect(91, 47, 203, 149)).clone();
}

// One half of a separable pass on the CPU: out(p) = f(p, the texels along the axis about
// p as a function of the offset, clamped to the frame, and whether the offset lies in it).
using Tap = std::function<cv::Vec4f(int)>;
using Inside = std::function<bool(int)>;
cv::Mat alongAxis(const cv::Mat& src, bool alongY, const std::function<cv::Vec4f(const Tap&, const Inside&)>& f) {
  cv::Mat out(src.size(), CV_32FC4);
  for (int y = 0; y < src.rows; ++y)
    for (int x = 0; x < src.cols; ++x) {
      const int n = alongY ? src.rows : src.cols, at = alongY ? y : x;
      const Tap tap = [&](int i) {
        const int q = std::clamp(at + i, 0, n - 1);
        return alongY ? src.at<cv::Vec4f>(q, x) : src.at<cv::Vec4f>(y, q);
      };
      const Inside inside = [&](int i) { return at + i >= 0 && at + i < n; };
      out.at<cv::Vec4f>(y, x) = f(tap, inside);
    }
  return out;
}

}  // namespace

// T is the luminance blurred by the separable Gaussian of sigma toneSigma, the frame's
// edge clamped (gauss_blur.comp: the x half then the y half, four pixels an invocation).
TEST(GpuSeparable, ToneIsTheLuminanceBlurred) {
  const PipelineParams params;
  Pipeline p(params);
  p.upload(oddCrop());
  p.tonePass();
  cv::Mat lum = p.download(Stage::Luminance), tone = p.download(Stage::Tone);
  ASSERT_EQ(lum.type(), CV_32FC1);
  const std::vector<float> w = detail::normalisedHalf(detail::gaussianHalf(params.toneSigma));
  const int half = static_cast<int>(w.size()) - 1;
  cv::Mat lum4;
  cv::merge(std::vector<cv::Mat>(4, lum), lum4);
  auto blur = [&](const Tap& tap, const Inside&) {
    float s = 0.0f;
    for (int i = -half; i <= half; ++i) s += w[static_cast<size_t>(std::abs(i))] * tap(i)[0];
    return cv::Vec4f(s, s, s, s);
  };
  std::vector<cv::Mat> ch;
  cv::split(alongAxis(alongAxis(lum4, false, blur), true, blur), ch);
  double worst = 0.0;
  cv::minMaxLoc(cv::abs(ch[0] - tone), nullptr, &worst);
  std::printf("[ separable] T against the CPU's blur: max difference %.2g\n", worst);
  EXPECT_LT(worst, 1e-4);  // T is 16-bit unorm: 1.5e-5 a step
}

// One ETF iteration is Kang et al.'s formula (etf_smooth.comp): along x from the start, then
// along y from that, each pixel its own window's weighted sum, two pixels an invocation.
TEST(GpuSeparable, EtfIterationIsKangsFormula) {
  PipelineParams params;
  Pipeline p(params);
  p.upload(oddCrop());
  p.tonePass();
  p.etfPass(0);
  const cv::Mat start = p.download(Stage::Etf);
  p.etfPass(1);
  const cv::Mat once = p.download(Stage::Etf);
  ASSERT_EQ(start.type(), CV_32FC4);
  double maxMag = 0.0;
  std::vector<cv::Mat> ch;
  cv::split(start, ch);
  cv::minMaxLoc(ch[2], nullptr, &maxMag);
  const float inv = 1.0f / std::max(static_cast<float>(maxMag), 1e-6f), eta = params.etf.eta;
  const int mu = params.etf.radius;
  // first: e(y) from the magnitude; later halves read it from .w.
  auto smooth = [&](bool first) {
    return [&, first](const Tap& tap, const Inside& inside) {
      const cv::Vec4f c = tap(0);
      const float ex = std::exp(2.0f * eta * c[2] * inv);
      float rx = c[0], ry = c[1];
      if (rx * rx + ry * ry < 0.25f) {  // no gradient of its own: the strongest neighbour's
        float best = 0.0f;
        for (int i = -mu; i <= mu; ++i) {
          const cv::Vec4f o = tap(i);
          if (o[2] > best && o[0] * o[0] + o[1] * o[1] > 0.25f) {
            best = o[2];
            rx = o[0];
            ry = o[1];
          }
        }
      }
      float sx = 0.0f, sy = 0.0f;
      for (int i = -mu; i <= mu; ++i) {
        if (!inside(i)) continue;
        const cv::Vec4f o = tap(i);
        const float ey = first ? std::exp(-2.0f * eta * o[2] * inv) : o[3];
        const float k = (rx * o[0] + ry * o[1]) / (1.0f + ey * ex);
        sx += o[0] * k;
        sy += o[1] * k;
      }
      const float n = std::hypot(sx, sy);
      return n > 1e-9f ? cv::Vec4f(sx / n, sy / n, c[2], first ? 1.0f / ex : c[3])
                       : cv::Vec4f(c[0], c[1], c[2], first ? 1.0f / ex : c[3]);
    };
  };
  const cv::Mat expected = alongAxis(alongAxis(start, false, smooth(true)), true, smooth(false));
  // The GPU's start and result are half floats: tangents agree to a few of their steps,
  // except where the sum nearly cancels and its direction is rounding's (a few pixels).
  int off = 0;
  double worst = 0.0;
  for (int y = 0; y < once.rows; ++y)
    for (int x = 0; x < once.cols; ++x) {
      const cv::Vec4f a = once.at<cv::Vec4f>(y, x), b = expected.at<cv::Vec4f>(y, x);
      const double d = std::max(std::abs(a[0] - b[0]), std::abs(a[1] - b[1]));
      worst = std::max(worst, d);
      off += d > 0.01;
    }
  const double share = static_cast<double>(off) / static_cast<double>(once.total());
  std::printf("[ separable] ETF against the CPU's: %.3f %% of pixels off by > 0.01 (worst %.3f)\n", 100.0 * share,
              worst);
  EXPECT_LT(share, 0.002);
}
