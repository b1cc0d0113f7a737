#include <gtest/gtest.h>

#include <cmath>

#include "vector/svg.h"

// Marching squares: the level set of the distance from a point is one closed loop on the
// circle of that radius (to the interpolation's error), and a field with no crossing
// gives none.
TEST(VectorIsolines, CircleIsOneClosedLoop) {
  cv::Mat f(40, 50, CV_32FC1);
  const cv::Point2f c(24.3f, 19.6f);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) f.at<float>(y, x) = std::hypot(x + 0.5f - c.x, y + 0.5f - c.y);
  const auto loops = hedcut::vector::isolines(f, 10.0f);
  ASSERT_EQ(loops.size(), 1u);
  const auto& loop = loops[0];
  ASSERT_GT(loop.size(), 40u);
  EXPECT_LT(cv::norm(loop.front() - loop.back()), 1e-3);  // closed
  for (const cv::Point2f& p : loop) EXPECT_NEAR(cv::norm(p - c), 10.0, 0.05);
  EXPECT_TRUE(hedcut::vector::isolines(f, 100.0f).empty());
}

// The SVG document: the paper, and the three groups in drawing order, each shape in the
// ink colour.
TEST(VectorSvg, WritesTheGroupsInOrder) {
  hedcut::vector::Scene s;
  s.width = 20;
  s.height = 10;
  s.dots = {{5.0f, 5.0f, 1.5f}, {11.0f, 5.0f, 2.0f}};
  s.hatching = {{{{0.0f, 1.0f}, {20.0f, 1.0f}}, 1.25f}};
  s.lineLoops = {{{1.0f, 1.0f}, {3.0f, 1.0f}, {3.0f, 3.0f}, {1.0f, 1.0f}}};
  hedcut::PipelineParams p;
  p.ink = {0x12, 0x34, 0x56};
  const std::string svg = hedcut::vector::toSvg(s, p);
  const size_t hatching = svg.find("<g id=\"hatching\""), dots = svg.find("<g id=\"dots\""),
               lines = svg.find("<g id=\"lines\"");
  ASSERT_NE(hatching, std::string::npos);
  ASSERT_NE(dots, std::string::npos);
  ASSERT_NE(lines, std::string::npos);
  EXPECT_LT(hatching, dots);
  EXPECT_LT(dots, lines);  // the feature lines on top
  EXPECT_NE(svg.find("viewBox=\"0 0 20 10\""), std::string::npos);
  EXPECT_NE(svg.find("<circle cx=\"11\" cy=\"5\" r=\"2\"/>"), std::string::npos);
  EXPECT_NE(svg.find("stroke-width=\"1.25\" points=\"0,1 20,1\""), std::string::npos);
  EXPECT_NE(svg.find("#123456"), std::string::npos);
  size_t circles = 0;
  for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 2u);
}
