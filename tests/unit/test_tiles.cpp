#include <gtest/gtest.h>

#include <random>

#include "pipeline/tiled.h"

using hedcut::detail::SeedIndex;

namespace {

// jfa_step.comp's rule, by brute force over every cell's own seed.
cv::Vec2f bruteNearest(const SeedIndex& idx, int cw, int ch, int cell, int gx, int gy) {
  const float px = (static_cast<float>(gx) + 0.5f) * static_cast<float>(cell) - 0.5f;
  const float py = (static_cast<float>(gy) + 0.5f) * static_cast<float>(cell) - 0.5f;
  cv::Vec2f best(-1.0f, -1.0f);
  float bestD = 1e30f;
  for (int j = 0; j < ch; ++j)
    for (int i = 0; i < cw; ++i) {
      const cv::Vec2f s = idx.own(i, j);
      if (s[0] < 0.0f) continue;
      const float d = (s[0] - px) * (s[0] - px) + (s[1] - py) * (s[1] - py);
      if (d < bestD || (d == bestD && (s[1] < best[1] || (s[1] == best[1] && s[0] < best[0])))) {
        bestD = d;
        best = s;
      }
    }
  return best;
}

}  // namespace

// The tiles' flood seeds (pipeline/tiled.cpp): a cell keeps its first feature pixel in
// raster order, and the bucket search finds what a search of every seed finds, ties too.
TEST(TileSeeds, NearestMatchesABruteForceSearch) {
  const int w = 700, h = 450, cell = 2;
  const int cw = (w + cell - 1) / cell, ch = (h + cell - 1) / cell;
  for (const int count : {0, 1, 5, 400}) {
    SeedIndex idx(w, h, cell);
    std::mt19937 rng(static_cast<unsigned>(count) + 3u);
    std::vector<cv::Point> pts;
    for (int k = 0; k < count; ++k) pts.push_back({static_cast<int>(rng() % w), static_cast<int>(rng() % h)});
    std::sort(pts.begin(), pts.end(), [](cv::Point a, cv::Point b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
    for (const cv::Point& p : pts) idx.add(p.x, p.y);
    for (int q = 0; q < 300; ++q) {
      const int gx = static_cast<int>(rng() % cw), gy = static_cast<int>(rng() % ch);
      EXPECT_EQ(idx.nearest(gx, gy), bruteNearest(idx, cw, ch, cell, gx, gy)) << count << " seeds, cell " << gx << ", " << gy;
    }
  }
  // The first pixel of a cell in raster order is its seed.
  SeedIndex one(8, 8, 4);
  one.add(3, 1);
  one.add(1, 2);
  EXPECT_EQ(one.own(0, 0), cv::Vec2f(3.0f, 1.0f));
  EXPECT_EQ(one.own(1, 1), cv::Vec2f(-1.0f, -1.0f));
  // Seeds as near as each other: the smaller y, then the smaller x, as the shader breaks
  // ties ((10, 100) and (190, 100) are 90 px from (100, 100), the other two 104).
  SeedIndex tie(200, 200, 1);
  tie.add(150, 10);
  tie.add(50, 190);
  tie.add(190, 100);
  tie.add(10, 100);
  EXPECT_EQ(tie.nearest(100, 100), cv::Vec2f(10.0f, 100.0f));
  EXPECT_EQ(tie.nearest(100, 55), cv::Vec2f(150.0f, 10.0f));
  // A tile's start: its own cells' seeds, and the picture's nearest along its inner sides.
  const cv::Mat start = tie.forTile(cv::Rect(60, 60, 80, 80), 200, 200);
  ASSERT_EQ(start.size(), cv::Size(80, 80));
  EXPECT_EQ(start.at<cv::Vec2f>(40, 40), cv::Vec2f(-1.0f, -1.0f));
  EXPECT_EQ(start.at<cv::Vec2f>(0, 40), tie.nearest(100, 60));
  EXPECT_EQ(start.at<cv::Vec2f>(40, 0), cv::Vec2f(10.0f, 100.0f));
}
