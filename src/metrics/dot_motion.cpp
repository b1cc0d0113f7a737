#include "metrics/dot_motion.h"

#include "metrics/temporal_metrics.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace hedcut::metrics {

cv::Matx23d KnownMotion::pairMap(size_t t) const {
  auto full = [](const cv::Matx23d& m) { return cv::Matx33d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), 0, 0, 1); };
  const cv::Matx33d p = full(sourceToFrame.at(t)) * full(sourceToFrame.at(t - 1)).inv();
  return {p(0, 0), p(0, 1), p(0, 2), p(1, 0), p(1, 1), p(1, 2)};
}

KnownMotion readKnownMotion(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot read");
  KnownMotion m;
  try {
    const nlohmann::json j = nlohmann::json::parse(f);
    m.width = j.at("width").get<int>();
    m.height = j.at("height").get<int>();
    for (const auto& r : j.at("source_to_frame")) {
      const auto v = r.get<std::vector<double>>();
      if (v.size() != 6) throw std::runtime_error("a map has " + std::to_string(v.size()) + " numbers, not 6");
      m.sourceToFrame.emplace_back(v[0], v[1], v[2], v[3], v[4], v[5]);
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a motion file of hedcut-make-clip --motion (" + e.what() + ")");
  }
  if (m.sourceToFrame.empty()) throw std::runtime_error(path + ": no frames");
  return m;
}

std::vector<TrackedDot> findTrackedDots(const cv::Mat& render, double spacing) {
  cv::Mat ink = 1.0 - render;
  cv::Mat core = ink > 0.5, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(core, labels, stats, centroids, 8, CV_32S);
  const double maxArea = 0.8 * spacing * spacing, maxSide = spacing + 2.0, r = 0.5 * spacing;
  std::vector<TrackedDot> out;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) > maxArea || stats.at<int>(i, cv::CC_STAT_WIDTH) > maxSide ||
        stats.at<int>(i, cv::CC_STAT_HEIGHT) > maxSide)
      continue;
    // The ink within d / 2 of the centre, not the core's pixels alone: the antialiased rim
    // carries the sub-pixel position and much of the ink.
    double cx = centroids.at<double>(i, 0), cy = centroids.at<double>(i, 1), mass = 0.0;
    for (int it = 0; it < 3; ++it) {
      double sx = 0.0, sy = 0.0;
      mass = 0.0;
      const int x0 = std::max(0, static_cast<int>(std::floor(cx - r))), x1 = std::min(ink.cols - 1, static_cast<int>(std::ceil(cx + r)));
      const int y0 = std::max(0, static_cast<int>(std::floor(cy - r))), y1 = std::min(ink.rows - 1, static_cast<int>(std::ceil(cy + r)));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r) continue;
          const double v = std::max(0.0f, ink.at<float>(y, x));
          mass += v;
          sx += v * x;
          sy += v * y;
        }
      if (mass <= 0.0) break;
      cx = sx / mass;
      cy = sy / mass;
    }
    if (mass > 0.0) out.push_back({{cx, cy}, mass});
  }
  return out;
}

void DotMotionMeter::add(const cv::Mat& prev, const cv::Mat& cur, const cv::Matx23d& map) {
  const cv::Size size = cur.size();
  // The warping error with the exact motion, where the source lies 8 px or more inside
  // the previous frame (and the pixel as far inside this one): the σ 3 blur then reads no
  // replicated edge.
  cv::Mat moved, inside;
  cv::warpAffine(prev, moved, cv::Mat(map), size, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpAffine(cv::Mat(prev.size(), CV_32F, cv::Scalar(1.0f)), inside, cv::Mat(map), size, cv::INTER_NEAREST,
                 cv::BORDER_CONSTANT, cv::Scalar(0.0f));
  const int margin = 8;
  cv::erode(inside, inside, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * margin + 1, 2 * margin + 1)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0.0f));
  if (cv::countNonZero(inside) > 0) {
    const WarpFigures f = warpFigures(cur, moved, inside);
    rawSum_ += f.maeRaw;
    blurredSum_ += f.maeBlurred;
    ++pairs_;
  }
  if (!trackDots_) return;

  const std::vector<TrackedDot> a = findTrackedDots(prev, spacing_), b = findTrackedDots(cur, spacing_);
  const double cell = spacing_;
  const int gw = size.width / static_cast<int>(cell) + 1, gh = size.height / static_cast<int>(cell) + 1;
  std::vector<std::vector<int>> grid(static_cast<size_t>(gw) * static_cast<size_t>(gh));
  auto cellOf = [&](const cv::Point2d& p) {
    return cv::Point(std::clamp(static_cast<int>(p.x / cell), 0, gw - 1), std::clamp(static_cast<int>(p.y / cell), 0, gh - 1));
  };
  for (size_t i = 0; i < b.size(); ++i) {
    const cv::Point c = cellOf(b[i].centre);
    grid[static_cast<size_t>(c.y) * static_cast<size_t>(gw) + static_cast<size_t>(c.x)].push_back(static_cast<int>(i));
  }
  const double reach = spacing_ / 3.0;
  for (const TrackedDot& d : a) {
    const cv::Point2d q(map(0, 0) * d.centre.x + map(0, 1) * d.centre.y + map(0, 2),
                        map(1, 0) * d.centre.x + map(1, 1) * d.centre.y + map(1, 2));
    // Dots carried to within d of the frame's edge may have left it.
    if (q.x < spacing_ || q.y < spacing_ || q.x > size.width - 1 - spacing_ || q.y > size.height - 1 - spacing_) continue;
    ++candidates_;
    const cv::Point c = cellOf(q);
    double best = 1e30;
    const TrackedDot* match = nullptr;
    for (int y = c.y - 1; y <= c.y + 1; ++y)
      for (int x = c.x - 1; x <= c.x + 1; ++x) {
        if (x < 0 || y < 0 || x >= gw || y >= gh) continue;
        for (int j : grid[static_cast<size_t>(y) * static_cast<size_t>(gw) + static_cast<size_t>(x)]) {
          const double dist = cv::norm(b[static_cast<size_t>(j)].centre - q);
          if (dist < best) {
            best = dist;
            match = &b[static_cast<size_t>(j)];
          }
        }
      }
    if (!match || best > reach) continue;
    residuals_.push_back(best);
    inkChanges_.push_back(std::abs(match->ink - d.ink) / d.ink);
  }
}

namespace {
Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[static_cast<size_t>(std::lround(q * static_cast<double>(v.size() - 1)))]; };
  double sum = 0.0;
  for (double x : v) sum += x;
  p.mean = sum / static_cast<double>(v.size());
  p.p50 = at(0.5);
  p.p90 = at(0.9);
  p.p99 = at(0.99);
  return p;
}
}  // namespace

DotMotion DotMotionMeter::result() const {
  DotMotion r;
  r.tracked = residuals_.size();
  r.lostShare = candidates_ ? 1.0 - static_cast<double>(residuals_.size()) / static_cast<double>(candidates_) : 0.0;
  r.residualPx = percentiles(residuals_);
  r.inkChange = percentiles(inkChanges_);
  r.maeRaw = pairs_ ? rawSum_ / pairs_ : 0.0;
  r.maeBlurred = pairs_ ? blurredSum_ / pairs_ : 0.0;
  return r;
}

}  // namespace hedcut::metrics
