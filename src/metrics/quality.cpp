#include "metrics/quality.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace hedcut::metrics {

std::vector<cv::Point2d> detectDots(const cv::Mat& render, double spacing) {
  CV_Assert(render.type() == CV_32FC1);
  cv::Mat ink = render <= 0.1f;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(ink, labels, stats, centroids, 8, CV_32S);
  // A dot is a component no larger than one grid cell; merged dots (dark tone) and lines
  // are left out.
  std::vector<cv::Point2d> dots;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area > 0.8 * spacing * spacing) continue;
    dots.emplace_back(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
  }
  return dots;
}

namespace {

double median(std::vector<double> v) {
  auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The figures over the measured dots' deviations and nearest-neighbour distances.
void summarise(DotStats& out, const std::vector<double>& deviations, const std::vector<double>& nearest) {
  out.measured = deviations.size();
  if (deviations.empty()) return;
  out.medianDeviationDeg = median(deviations);
  double sum = 0.0, sum2 = 0.0;
  for (double v : nearest) {
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / static_cast<double>(nearest.size());
  out.spacingMean = mean;
  out.spacingCv = std::sqrt(std::max(0.0, sum2 / static_cast<double>(nearest.size()) - mean * mean)) / mean;
}

}  // namespace

DotStats measureDots(const cv::Mat& render, double spacing) {
  const std::vector<cv::Point2d> dots = detectDots(render, spacing);
  DotStats out;
  out.dots = dots.size();
  if (dots.size() < 5) return out;

  // Bucket the dots by cells of size `spacing` for neighbour search.
  const double cell = spacing;
  const int gw = static_cast<int>(render.cols / cell) + 1, gh = static_cast<int>(render.rows / cell) + 1;
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw) * gh);
  for (size_t i = 0; i < dots.size(); ++i) {
    const int gx = std::clamp(static_cast<int>(dots[i].x / cell), 0, gw - 1);
    const int gy = std::clamp(static_cast<int>(dots[i].y / cell), 0, gh - 1);
    grid[static_cast<size_t>(gy) * gw + gx].push_back(static_cast<int>(i));
  }
  const double reach = 1.25 * spacing;
  std::vector<double> deviations, nearest, all;
  for (size_t i = 0; i < dots.size(); ++i) {
    const cv::Point2d p = dots[i];
    std::vector<std::pair<double, int>> cand;
    const int gx = static_cast<int>(p.x / cell), gy = static_cast<int>(p.y / cell);
    for (int y = gy - 2; y <= gy + 2; ++y)
      for (int x = gx - 2; x <= gx + 2; ++x) {
        if (x < 0 || y < 0 || x >= gw || y >= gh) continue;
        for (int j : grid[static_cast<size_t>(y) * gw + x]) {
          if (static_cast<size_t>(j) == i) continue;
          const double dd = cv::norm(dots[static_cast<size_t>(j)] - p);
          cand.emplace_back(dd, j);
        }
      }
    if (cand.size() < 4) continue;
    std::partial_sort(cand.begin(), cand.begin() + 4, cand.end());
    std::array<double, 4> ang;
    for (int k = 0; k < 4; ++k) {
      const cv::Point2d v = dots[static_cast<size_t>(cand[static_cast<size_t>(k)].second)] - p;
      ang[static_cast<size_t>(k)] = std::atan2(v.y, v.x) * 180.0 / std::numbers::pi;
    }
    std::sort(ang.begin(), ang.end());
    double dev = 0.0;
    for (int k = 0; k < 4; ++k) {
      double gap = (k < 3 ? ang[static_cast<size_t>(k + 1)] : ang[0] + 360.0) - ang[static_cast<size_t>(k)];
      dev += std::abs(gap - 90.0);
    }
    all.push_back(dev / 4.0);
    if (cand[3].first > reach) continue;
    deviations.push_back(dev / 4.0);
    nearest.push_back(cand[0].first);
    out.samples.push_back({p.x, p.y, dev / 4.0, cand[0].first});
  }
  if (!all.empty()) out.medianDeviationAllDeg = median(all);
  summarise(out, deviations, nearest);
  return out;
}

std::vector<cv::Point2d> fieldSingularities(const cv::Mat& tangents) {
  CV_Assert(tangents.type() == CV_32FC2);
  std::vector<cv::Point2d> out;
  cv::Mat angle2(tangents.size(), CV_64F);  // the doubled angle: free of the tangent's sign
  for (int y = 0; y < tangents.rows; ++y)
    for (int x = 0; x < tangents.cols; ++x) {
      const cv::Vec2f t = tangents.at<cv::Vec2f>(y, x);
      angle2.at<double>(y, x) = 2.0 * std::atan2(static_cast<double>(t[1]), static_cast<double>(t[0]));
    }
  auto turn = [](double a, double b) { return std::remainder(b - a, 2.0 * std::numbers::pi); };  // in [-pi, pi]
  for (int y = 0; y + 1 < tangents.rows; ++y)
    for (int x = 0; x + 1 < tangents.cols; ++x) {
      const double a = angle2.at<double>(y, x), b = angle2.at<double>(y, x + 1), c = angle2.at<double>(y + 1, x + 1),
                   d = angle2.at<double>(y + 1, x);
      const double winding = turn(a, b) + turn(b, c) + turn(c, d) + turn(d, a);
      if (std::abs(winding) > std::numbers::pi) out.emplace_back(x + 1.0, y + 1.0);
    }
  return out;
}

DotStats dotsNear(const DotStats& stats, const std::vector<cv::Point2d>& points, double radius) {
  DotStats out;
  std::vector<double> deviations, nearest;
  for (const DotSample& s : stats.samples) {
    const bool near = std::any_of(points.begin(), points.end(), [&](const cv::Point2d& q) {
      return (s.x - q.x) * (s.x - q.x) + (s.y - q.y) * (s.y - q.y) <= radius * radius;
    });
    if (!near) continue;
    deviations.push_back(s.deviationDeg);
    nearest.push_back(s.nearestPx);
    out.samples.push_back(s);
  }
  summarise(out, deviations, nearest);
  return out;
}

cv::Mat drawDotMap(const cv::Mat& render, const DotStats& stats) {
  cv::Mat u8, vis;
  render.convertTo(u8, CV_8U, 255.0);
  cv::cvtColor(u8, vis, cv::COLOR_GRAY2BGR);
  vis = vis * 0.4 + cv::Scalar(153, 153, 153);
  for (const DotSample& s : stats.samples) {
    const cv::Scalar c = s.deviationDeg < 8 ? cv::Scalar(0, 160, 0) : s.deviationDeg < 20 ? cv::Scalar(0, 160, 255)
                                                                                          : cv::Scalar(0, 0, 255);
    cv::circle(vis, cv::Point(cvRound(s.x), cvRound(s.y)), 2, c, -1);
  }
  return vis;
}

cv::Mat luminance(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat out(bgr.size(), CV_32FC1);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      out.at<float>(y, x) = (0.114f * c[0] + 0.587f * c[1] + 0.299f * c[2]) / 255.0f;
    }
  return out;
}

double blurredPsnr(const cv::Mat& a, const cv::Mat& b, double sigma) {
  cv::Mat ba, bb;
  cv::GaussianBlur(a, ba, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(b, bb, cv::Size(0, 0), sigma, sigma, cv::BORDER_REFLECT);
  cv::Mat diff = ba - bb;
  const double mse = cv::mean(diff.mul(diff))[0];
  return mse <= 1e-12 ? 120.0 : 10.0 * std::log10(1.0 / mse);
}

}  // namespace hedcut::metrics
