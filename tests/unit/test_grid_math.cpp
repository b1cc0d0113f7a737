#include <gtest/gtest.h>

#include <glm/vec2.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/grid_math.h"
#include "core/levels.h"
#include "gpu/shaders.h"
#include "pipeline/pass_util.h"

using namespace hedcut;
using namespace hedcut::core;

TEST(PeriodicS, MatchesDefinition) {
  const float d = 6.0f;
  EXPECT_FLOAT_EQ(periodicS(0.0f, d), 0.0f);
  EXPECT_FLOAT_EQ(periodicS(1.5f, d), 1.5f);
  EXPECT_FLOAT_EQ(periodicS(3.0f, d), 3.0f);
  EXPECT_FLOAT_EQ(periodicS(4.0f, d), 2.0f);
  EXPECT_FLOAT_EQ(periodicS(6.0f, d), 0.0f);
  EXPECT_FLOAT_EQ(periodicS(-1.0f, d), 1.0f);  // periodic: S(-1) = S(5)
  for (float x = -20.0f; x < 20.0f; x += 0.37f) {
    EXPECT_NEAR(periodicS(x, d), periodicS(x + d, d), 1e-5f);
    EXPECT_GE(periodicS(x, d), 0.0f);
    EXPECT_LE(periodicS(x, d), d / 2);
  }
}

// The analytic minimiser of §5.2 against a brute-force search over x.
TEST(AnalyticMatch, EqualsBruteForceOnRandomWindows) {
  std::mt19937 rng(7);
  for (int d : {4, 6, 7, 8}) {
    for (int r : {d, d / 2 + 1}) {
      std::uniform_real_distribution<float> val(0.0f, 0.5f * static_cast<float>(d));
      std::uniform_real_distribution<float> shift(0.0f, static_cast<float>(d));
      std::normal_distribution<float> noise(0.0f, 0.4f);
      for (int trial = 0; trial < 40; ++trial) {
        std::vector<float> w(static_cast<size_t>(2 * r + 1));
        const bool structured = trial % 2 == 0;  // half near a true stripe, half pure noise
        const float x0 = shift(rng);
        for (int i = -r; i <= r; ++i)
          w[static_cast<size_t>(i + r)] = structured
              ? periodicS(static_cast<float>(i) + x0, static_cast<float>(d)) + noise(rng)
              : val(rng);
        const StripeMatch a = analyticMatch(w, static_cast<float>(d));
        // Brute force on a 1e-4 grid, then a local refinement on 1e-6.
        double bestE = 1e30, bestX = 0;
        for (int k = 0; k < d * 10000; ++k) {
          const double x = k * 1e-4;
          const double e = stripeCost(w, static_cast<float>(d), static_cast<float>(x));
          if (e < bestE) { bestE = e; bestX = x; }
        }
        for (int k = -100; k <= 100; ++k) {
          const double x = bestX + k * 1e-6;
          const double e = stripeCost(w, static_cast<float>(d), static_cast<float>(x));
          if (e < bestE) { bestE = e; bestX = x; }
        }
        EXPECT_NEAR(a.cost, stripeCost(w, static_cast<float>(d), a.x), 1e-3f) << "cost formula, d=" << d;
        // E at the analytic x is the brute-force minimum, to 1e-4.
        const double eA = stripeCost(w, static_cast<float>(d), a.x);
        EXPECT_NEAR(eA, bestE, 1e-4) << "d=" << d << " r=" << r << " trial=" << trial;
        // Where the minimum is clear, the updated value t = S(x) agrees too.
        EXPECT_NEAR(a.t, periodicS(static_cast<float>(bestX), static_cast<float>(d)), 2e-3f)
            << "d=" << d << " r=" << r << " trial=" << trial;
      }
    }
  }
}

TEST(AnalyticMatch, RecoversExactShift) {
  const float d = 6.0f;
  for (float x0 : {0.0f, 0.3f, 1.25f, 2.9f, 3.5f, 5.75f}) {
    std::vector<float> w;
    for (int i = -6; i <= 6; ++i) w.push_back(periodicS(static_cast<float>(i) + x0, d));
    const StripeMatch m = analyticMatch(w, d);
    EXPECT_NEAR(m.cost, 0.0f, 1e-4f);
    EXPECT_NEAR(m.t, periodicS(x0, d), 1e-4f);
  }
}

TEST(DotRadius, FollowsSection61BelowHalfSpacing) {
  const float d = 6.0f;
  for (float b = 0.95f; b > 0.22f; b -= 0.05f)
    EXPECT_NEAR(dotRadius(b, d, DotModel::AppendixB), d * std::sqrt((1 - b) / std::numbers::pi_v<float>), 1e-5f);
}

TEST(DotRadius, ContinuousAtHalfSpacingAndMonotone) {
  for (float d : {4.0f, 6.0f, 9.0f}) {
    for (DotModel model : {DotModel::AppendixB, DotModel::Exact}) {
      const float bHalf = 1.0f - std::numbers::pi_v<float> / 4.0f;  // s = d/2 here
      EXPECT_NEAR(dotRadius(bHalf + 1e-4f, d, model), d / 2, 2e-3f);
      EXPECT_NEAR(dotRadius(bHalf - 1e-4f, d, model), d / 2, 2e-3f);
      float prev = 1e9f;
      for (int k = 0; k <= 1000; ++k) {
        const float b = static_cast<float>(k) / 1000.0f;
        const float s = dotRadius(b, d, model);
        EXPECT_LE(s, prev + 1e-5f) << "radius must fall as tone brightens, b=" << b;
        prev = s;
      }
      EXPECT_NEAR(dotRadius(0.0f, d, model), d / std::numbers::sqrt2_v<float>, 1e-3f);  // full cover
      EXPECT_NEAR(dotRadius(1.0f, d, model), 0.0f, 1e-6f);
    }
  }
}

TEST(DotRadius, ExactModelReproducesCoveredArea) {
  const float d = 6.0f;
  for (float b = 0.02f; b < 0.99f; b += 0.03f) {
    const float s = dotRadius(b, d, DotModel::Exact);
    EXPECT_NEAR(clippedDiscArea(s, d) / (d * d), 1.0f - b, 1e-4f) << "b=" << b;
  }
}

TEST(HatchWidth, PreservesToneInCell) {
  const float d = 6.0f;
  EXPECT_FLOAT_EQ(hatchWidth(1.0f, d), 0.0f);
  EXPECT_FLOAT_EQ(hatchWidth(0.0f, d), d);
  for (float b = 0.0f; b <= 1.0f; b += 0.1f) {
    const float h = hatchWidth(b, d);
    EXPECT_NEAR((d - h) * (d - h) / (d * d), b, 1e-5f);  // §6.2: b = (d - h)^2 / d^2
  }
}

// Exact coverage: summed over the pixels, a disc's coverage is its area wherever its
// centre lies (a sub-pixel move keeps its ink), and the same for a strip of lines' width.
TEST(DiscCoverage, SumsToTheDiscsAreaAtAnyOffset) {
  for (float delta : {1.0f, 0.7f})
    for (float s : {0.3f, 1.1f, 2.6f})
      for (float ox : {0.0f, 0.13f, 0.5f, 0.77f})
        for (float oy : {0.0f, 0.31f, 0.5f}) {
          double sum = 0.0;
          for (int y = -5; y <= 5; ++y)
            for (int x = -5; x <= 5; ++x)
              sum += discCoverage(glm::vec2(ox, oy) - glm::vec2(x, y) * delta, s, delta);
          EXPECT_NEAR(sum * delta * delta, 3.14159265 * s * s, 2e-4 * (1 + s * s)) << s << " " << ox << " " << oy;
        }
  // A disc inside the footprint covers its area; one over all of it, everything.
  EXPECT_NEAR(discCoverage({0.1f, -0.05f}, 0.3f, 1.0f), 3.14159265f * 0.09f, 1e-5f);
  EXPECT_FLOAT_EQ(discCoverage({0.2f, 0.1f}, 2.0f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(discCoverage({3.0f, 0.0f}, 2.0f, 1.0f), 0.0f);
  EXPECT_FLOAT_EQ(discCoverage({0.5f, 0.0f}, 0.6f, 0.0f), 1.0f);  // delta 0: the centre alone
}

TEST(StripCoverage, SumsToTheLinesWidthAtAnyAngleAndOffset) {
  const float d = 6.0f;
  for (float angle : {0.0f, 0.3f, 0.785398f})
    for (float e : {0.1f, 0.45f, 1.2f, 2.9f})
      for (float off : {0.0f, 0.21f, 0.5f}) {
        // Pixels along one row across vertical-ish lines: the ink per unit length across
        // the lines, over one period, is the line width 2e.
        const glm::vec2 normal(std::cos(angle), std::sin(angle));
        double sum = 0.0;
        const int n = 6000;
        for (int k = 0; k < n; ++k) {
          // Pixel centres spread uniformly over one period along the normal.
          const float m = -3.0f + d * (static_cast<float>(k) + off) / n;
          sum += stripCoverage(m, e, normal, d, 1.0f);
        }
        EXPECT_NEAR(sum / n * d, 2.0f * e, 2e-3) << angle << " " << e << " " << off;
      }
  EXPECT_FLOAT_EQ(stripCoverage(0.0f, 1.0f, {1.0f, 0.0f}, d, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(stripCoverage(2.5f, 1.0f, {1.0f, 0.0f}, d, 1.0f), 0.0f);
  EXPECT_NEAR(stripCoverage(1.0f, 1.0f, {1.0f, 0.0f}, d, 1.0f), 0.5f, 1e-6f);  // the edge through the centre
}

// --auto-levels: the black and white points are the luminance's 0.5 % and 99.5 % points,
// and a low-key frame (most pixels dark, a few highlights) has its mid-tones lifted, to
// the exponent's floor of 0.4 here; blend mixes two settings field by field.
TEST(AutoLevels, StretchesALowKeyFrameAndLiftsItsMidTones) {
  cv::Mat img(100, 100, CV_8UC3);
  cv::RNG rng(3);
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 100; ++x) {
      const int v = y < 95 ? rng.uniform(8, 40) : 210;  // 5 % highlights
      img.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<uchar>(v));
    }
  const hedcut::core::Levels lv = hedcut::core::autoLevels(img);
  EXPECT_NEAR(lv.black, 8.0f / 255.0f, 1.5f / 255.0f);
  EXPECT_NEAR(lv.white, 210.0f / 255.0f, 1.5f / 255.0f);
  EXPECT_FLOAT_EQ(lv.exponent, 0.4f);
  // A frame already spread over the range is left nearly as it is.
  cv::Mat ramp(1, 256, CV_8UC3);
  for (int x = 0; x < 256; ++x) ramp.at<cv::Vec3b>(0, x) = cv::Vec3b::all(static_cast<uchar>(x));
  const hedcut::core::Levels full = hedcut::core::autoLevels(ramp);
  EXPECT_LT(full.black, 0.01f);
  EXPECT_GT(full.white, 0.99f);
  EXPECT_NEAR(full.exponent, 1.15f, 0.05f);  // the median 0.5 taken to 0.45
  const hedcut::core::Levels mid = hedcut::core::blend(full, lv, 0.5f);
  EXPECT_NEAR(mid.exponent, 0.5f * (full.exponent + 0.4f), 1e-6);
  EXPECT_NEAR(mid.white, 0.5f * (full.white + lv.white), 1e-6);
}

// The refine blocks' size and margins are written twice, as C++ constants (what the host
// counts and allocates) and as the shaders' defines (what the passes run): they must agree.
TEST(RefineConstants, MatchTheShaders) {
  // (The embedded programs have common.glsl inlined.)
  const std::string common = gpu::shaderSource("refine_lists.comp");
  EXPECT_NE(common.find("#define REFINE_BLOCK " + std::to_string(detail::kRefineBlock) + "\n"), std::string::npos);
  EXPECT_NE(common.find("#define REFINE_MARGIN " + std::to_string(detail::kRefineMargin) + "\n"), std::string::npos);
  EXPECT_NE(common.find("#define REFINE_ROWS " + std::to_string(detail::kRefineRows) + "\n"), std::string::npos);
}
