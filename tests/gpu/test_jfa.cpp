#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gpu_test.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

// A w x h feature map with each pixel a seed with probability `density` (seeded), the
// seeds' coordinates, and the seeds jump-flooded at `scale` (Stage::Seeds read back).
struct Flooded {
  std::vector<cv::Point> seeds;
  cv::Mat found;
};
Flooded floodRandomSeeds(int w, int h, double density, unsigned rngSeed, int scale) {
  std::mt19937 rng(rngSeed);
  std::bernoulli_distribution seed(density);
  cv::Mat feat(h, w, CV_32FC2, cv::Scalar(0, 0));  // kind * tangent: none
  Flooded f;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (seed(rng)) {
        feat.at<cv::Vec2f>(y, x) = {1.0f, 0.0f};  // a line pixel
        f.seeds.emplace_back(x, y);
      }
  Pipeline p(PipelineParams{});
  p.resize(w, h);
  p.setStage(Stage::Features, feat);
  p.jfaPass(0, scale);
  f.found = p.download(Stage::Seeds);
  return f;
}

}  // namespace

// Jump flooding (1+JFA+2) equals brute-force nearest-seed distances on random maps.
TEST(GpuJfa, EqualsBruteForceDistances) {
  const int w = 64, h = 48;
  for (double density : {0.002, 0.02, 0.1}) {
    const Flooded f = floodRandomSeeds(w, h, density, static_cast<unsigned>(density * 1e4), 1);
    const std::vector<cv::Point>& seeds = f.seeds;
    const cv::Mat& s = f.found;
    ASSERT_FALSE(seeds.empty());
    int wrong = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        double brute = 1e30;
        for (const auto& q : seeds) brute = std::min(brute, std::hypot(double(q.x - x), double(q.y - y)));
        const cv::Vec2f found = s.at<cv::Vec2f>(y, x);
        ASSERT_GE(found[0], 0.0f) << "pixel without a seed at " << x << "," << y;
        const double got = std::hypot(double(found[0] - x), double(found[1] - y));
        if (std::abs(got - brute) > 1e-4) ++wrong;
      }
    EXPECT_EQ(wrong, 0) << "density " << density;
  }
}

// Video warm frames flood 2 x 2 pixel cells: every pixel's distance to its cell's seed is
// the distance to a real feature pixel, at most 2 sqrt(1/2) + sqrt(2) = 2.83 px farther
// than the nearest one (Pipeline::jfaPass), and most pixels are far closer to exact.
TEST(GpuJfa, CoarseCellsStayWithinTheirBound) {
  const int w = 66, h = 47;  // odd height: the last cell row is half outside
  const Flooded f = floodRandomSeeds(w, h, 0.01, 7, 2);
  const std::vector<cv::Point>& seeds = f.seeds;
  const cv::Mat& s = f.found;
  ASSERT_FALSE(seeds.empty());
  ASSERT_EQ(s.cols, (w + 1) / 2);
  ASSERT_EQ(s.rows, (h + 1) / 2);
  double worst = 0.0, sum = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double brute = 1e30;
      for (const auto& q : seeds) brute = std::min(brute, std::hypot(double(q.x - x), double(q.y - y)));
      const cv::Vec2f found = s.at<cv::Vec2f>(y / 2, x / 2);
      ASSERT_GE(found[0], 0.0f) << "pixel without a seed at " << x << "," << y;
      const cv::Point fp(static_cast<int>(found[0]), static_cast<int>(found[1]));
      ASSERT_NE(std::find(seeds.begin(), seeds.end(), fp), seeds.end()) << "not a feature pixel: " << fp;
      const double err = std::hypot(double(fp.x - x), double(fp.y - y)) - brute;
      worst = std::max(worst, err);
      sum += err;
    }
  EXPECT_LE(worst, 2.0 * std::sqrt(0.5) + std::sqrt(2.0) + 1e-4);
  EXPECT_LT(sum / (w * h), 0.5) << "mean excess distance";
}
