#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gpu_test.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

// Jump flooding (1+JFA+2) equals brute-force nearest-seed distances on random maps.
TEST(GpuJfa, EqualsBruteForceDistances) {
  const int w = 64, h = 48;
  for (double density : {0.002, 0.02, 0.1}) {
    std::mt19937 rng(static_cast<unsigned>(density * 1e4));
    std::bernoulli_distribution seed(density);
    cv::Mat feat(h, w, CV_32FC4, cv::Scalar(1, 0, 0, 0));
    std::vector<cv::Point> seeds;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (seed(rng)) {
          feat.at<cv::Vec4f>(y, x)[2] = 1.0f;
          seeds.emplace_back(x, y);
        }
    ASSERT_FALSE(seeds.empty());
    Pipeline p(PipelineParams{});
    p.resize(w, h);
    p.setStage(Stage::Features, feat);
    p.jfaPass();
    const cv::Mat s = p.download(Stage::Seeds);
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
