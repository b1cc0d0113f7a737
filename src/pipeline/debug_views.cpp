#include "pipeline/debug_views.h"

#include <glm/glm.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "io/image_io.h"

namespace hedcut {

cv::Mat lineIntegralConvolution(const cv::Mat& field, int halfLength) {
  CV_Assert(field.type() == CV_32FC2);
  const int w = field.cols, h = field.rows;
  cv::Mat noise(h, w, CV_32F);
  cv::RNG rng(12345);  // fixed: the view is deterministic
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat out(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float sum = noise.at<float>(y, x);
      int count = 1;
      for (int dir = -1; dir <= 1; dir += 2) {
        auto at = [&field](int yy, int xx) {
          const cv::Vec2f v = field.at<cv::Vec2f>(yy, xx);
          return glm::vec2(v[0], v[1]);
        };
        glm::vec2 p = glm::vec2(x, y) + 0.5f;
        glm::vec2 prev = at(y, x) * static_cast<float>(dir);
        for (int s = 0; s < halfLength; ++s) {
          const int ix = static_cast<int>(std::floor(p.x)), iy = static_cast<int>(std::floor(p.y));
          if (ix < 0 || iy < 0 || ix >= w || iy >= h) break;
          glm::vec2 t = at(iy, ix);
          if (glm::dot(t, prev) < 0.0f) t = -t;
          p += t;
          const int jx = static_cast<int>(std::floor(p.x)), jy = static_cast<int>(std::floor(p.y));
          if (jx < 0 || jy < 0 || jx >= w || jy >= h) break;
          sum += noise.at<float>(jy, jx);
          ++count;
          prev = t;
        }
      }
      out.at<float>(y, x) = sum / static_cast<float>(count);
    }
  // Stretch the contrast the averaging took away.
  cv::Scalar mean, stddev;
  cv::meanStdDev(out, mean, stddev);
  out = (out - mean[0]) / (4.0 * std::max(stddev[0], 1e-6)) + 0.5;
  return out;
}

std::vector<DebugView> debugViews(const Pipeline& p) {
  const float halfD = 0.5f * static_cast<float>(p.params().spacing);
  std::vector<DebugView> v;
  v.push_back({"01-tone.png", io::toU8(p.download(Stage::Tone))});
  std::vector<cv::Mat> lines;
  cv::split(p.download(Stage::Lines), lines);
  v.push_back({"02-lines.png", io::toU8(lines[0])});
  const cv::Mat feat = p.download(Stage::Features);
  cv::Mat fv(feat.size(), CV_8UC3, cv::Scalar(255, 255, 255));
  for (int y = 0; y < feat.rows; ++y)
    for (int x = 0; x < feat.cols; ++x) {
      const cv::Vec2f f = feat.at<cv::Vec2f>(y, x);
      const float kind = std::hypot(f[0], f[1]);  // kind * tangent
      if (kind > 1.5f) fv.at<cv::Vec3b>(y, x) = {255, 90, 0};  // isophote: blue (BGR)
      else if (kind > 0.5f) fv.at<cv::Vec3b>(y, x) = {0, 0, 0};
    }
  v.push_back({"03-features.png", fv});
  v.push_back({"04-field-lic.png", io::toU8(lineIntegralConvolution(p.download(Stage::Field), 12))});
  std::vector<cv::Mat> g;
  cv::split(p.download(Stage::Grid), g);
  v.push_back({"05-stripes-t0.png", io::toU8(g[0] / halfD)});
  v.push_back({"06-stripes-t1.png", io::toU8(g[1] / halfD)});
  cv::Mat gmin = cv::min(g[0], g[1]);
  v.push_back({"07-grid.png", io::toU8(gmin / halfD)});
  v.push_back({"08-output.png", io::toU8(p.download(Stage::Output))});
  return v;
}

}  // namespace hedcut
