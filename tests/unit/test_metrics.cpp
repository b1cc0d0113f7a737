#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

#include "metrics/quality.h"

using hedcut::metrics::measureDots;

namespace {
cv::Mat drawDots(const std::vector<cv::Point2f>& pts, cv::Size size) {
  cv::Mat img(size, CV_32FC1, cv::Scalar(1.0f));
  for (const auto& p : pts) cv::circle(img, cv::Point(cvRound(p.x * 4), cvRound(p.y * 4)), 6, cv::Scalar(0.0f), -1,
                                       cv::LINE_8, 2);
  return img;
}
}  // namespace

// A rotated square lattice: alignment near 0 deg, spacing CV near 0.
TEST(DotMetrics, SquareLatticeIsAligned) {
  std::vector<cv::Point2f> pts;
  const float a = 0.4f, d = 6.0f;
  for (int j = -60; j < 60; ++j)
    for (int i = -60; i < 60; ++i) {
      const float x = 150 + d * (i * std::cos(a) - j * std::sin(a)), y = 150 + d * (i * std::sin(a) + j * std::cos(a));
      if (x > 3 && y > 3 && x < 297 && y < 297) pts.emplace_back(x, y);
    }
  const auto st = measureDots(drawDots(pts, {300, 300}), d);
  EXPECT_GT(st.measured, 1500u);
  EXPECT_LT(st.medianDeviationDeg, 3.0);
  EXPECT_LT(st.spacingCv, 0.06);
}

// Uniform random points with a minimum distance (a blue-noise stand-in): far from aligned.
TEST(DotMetrics, BlueNoiseIsNotAligned) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(3.0f, 297.0f);
  std::vector<cv::Point2f> pts;
  for (int tries = 0; tries < 200000 && pts.size() < 2300; ++tries) {
    cv::Point2f p(u(rng), u(rng));
    bool ok = true;
    for (const auto& q : pts)
      if (cv::norm(p - q) < 5.2) { ok = false; break; }
    if (ok) pts.push_back(p);
  }
  const auto st = measureDots(drawDots(pts, {300, 300}), 6.0);
  EXPECT_GT(st.measured, 500u);
  EXPECT_GT(st.medianDeviationDeg, 15.0);
}

TEST(BlurredPsnr, IdenticalIsHighAndNoiseIsLower) {
  cv::Mat a(64, 64, CV_32FC1, cv::Scalar(0.5f)), b = a.clone();
  EXPECT_GT(hedcut::metrics::blurredPsnr(a, b, 4.0), 100.0);
  cv::randu(b, 0.0f, 1.0f);
  const double p = hedcut::metrics::blurredPsnr(a, b, 4.0);
  EXPECT_LT(p, 60.0);
  EXPECT_GT(p, 15.0);
}
