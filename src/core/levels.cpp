#include "core/levels.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hedcut::core {

namespace {

// The picture's Rec. 601 luminance, 8-bit levels counted.
std::array<double, 256> luminanceHistogram(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3);
  std::array<double, 256> hist{};
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      const double l = 0.299 * row[x][2] + 0.587 * row[x][1] + 0.114 * row[x][0];
      hist[static_cast<size_t>(std::clamp(static_cast<int>(l + 0.5), 0, 255))] += 1.0;
    }
  }
  return hist;
}

}  // namespace

double darkShare(const cv::Mat& bgr) {
  const std::array<double, 256> hist = luminanceHistogram(bgr);
  double dark = 0.0;
  for (size_t i = 0; i < 64; ++i) dark += hist[i];
  return bgr.total() > 0 ? dark / static_cast<double>(bgr.total()) : 0.0;
}

Levels autoLevels(const cv::Mat& bgr) {
  const std::array<double, 256> hist = luminanceHistogram(bgr);
  const double total = static_cast<double>(bgr.total());
  auto quantile = [&](double q) {
    double acc = 0.0;
    for (size_t i = 0; i < hist.size(); ++i) {
      acc += hist[i];
      if (acc >= q * total) return static_cast<float>(i) / 255.0f;
    }
    return 1.0f;
  };
  Levels lv;
  lv.black = quantile(0.005);
  lv.white = std::max(quantile(0.995), lv.black + 0.05f);
  const float m = (quantile(0.5) - lv.black) / (lv.white - lv.black);
  if (m > 0.0f && m < 1.0f) lv.exponent = std::clamp(std::log(0.45f) / std::log(m), 0.4f, 2.5f);
  return lv;
}

Levels blend(const Levels& a, const Levels& b, float w) {
  return {a.black + w * (b.black - a.black), a.white + w * (b.white - a.white),
          a.exponent + w * (b.exponent - a.exponent)};
}

}  // namespace hedcut::core
