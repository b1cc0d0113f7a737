#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/mba.h"

using hedcut::core::MbaPoint;
using hedcut::core::mbaApproximate;

namespace {
float smoothField(float x, float y) { return std::sin(x * 0.031f) * std::cos(y * 0.023f) + 0.002f * x; }
}  // namespace

// MBA reproduces a smooth function from scattered samples, at the samples and between.
TEST(Mba, ReproducesSmoothFunction) {
  const int w = 200, h = 150;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> ux(0.0f, w - 1.0f), uy(0.0f, h - 1.0f);
  std::vector<MbaPoint> pts;
  for (int i = 0; i < 1500; ++i) {
    const float x = ux(rng), y = uy(rng);
    const float f = smoothField(x, y);
    pts.push_back({x, y, {f, 2.0f * f, -f}});
  }
  const auto L = mbaApproximate(pts, w, h, 4);
  double maxAtPoints = 0.0;
  for (const auto& p : pts) {
    const auto v = L.evaluate(p.x, p.y);
    maxAtPoints = std::max(maxAtPoints, double(std::abs(v[0] - p.z[0])));
    EXPECT_NEAR(v[1], 2.0f * v[0], 1e-4f);  // channels are independent and linear
  }
  EXPECT_LT(maxAtPoints, 0.02);
  double sumErr = 0.0;
  int n = 0;
  for (int y = 5; y < h - 5; y += 3)
    for (int x = 5; x < w - 5; x += 3) {
      sumErr += std::abs(L.evaluate(float(x), float(y))[0] - smoothField(float(x), float(y)));
      ++n;
    }
  EXPECT_LT(sumErr / n, 0.02) << "mean error between the samples";
}

// The multilevel lattices merged by refinement equal the sum of the levels evaluated
// one by one; checked indirectly: more levels can only fit the samples better.
TEST(Mba, MoreLevelsFitBetter) {
  std::vector<MbaPoint> pts;
  for (int i = 0; i < 400; ++i) {
    const float x = float(i * 37 % 199), y = float(i * 53 % 149);
    pts.push_back({x, y, {smoothField(3 * x, 2 * y), 0.0f, 0.0f}});
  }
  double prev = 1e9;
  for (int cell : {200, 50, 12, 3}) {
    const auto L = mbaApproximate(pts, 200, 150, cell);
    double err = 0.0;
    for (const auto& p : pts) err += std::abs(L.evaluate(p.x, p.y)[0] - p.z[0]);
    err /= double(pts.size());
    EXPECT_LT(err, prev + 1e-6) << "cell " << cell;
    prev = err;
  }
  EXPECT_LT(prev, 0.01);
}

TEST(Mba, NoPointsGivesZero) {
  const auto L = mbaApproximate({}, 40, 30, 8);
  const auto v = L.evaluate(10.0f, 10.0f);
  EXPECT_EQ(v[0], 0.0f);
}
