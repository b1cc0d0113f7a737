#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

#include "gpu_test.h"
#include "metrics/quality.h"
#include "pipeline/pipeline.h"
#include "pipeline/tiled.h"

using namespace hedcut;

namespace {

cv::Mat chelseaAt(double scale) {
  cv::Mat img = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR), out;
  cv::resize(img, out, cv::Size(), scale, scale, scale > 1.0 ? cv::INTER_CUBIC : cv::INTER_AREA);
  return out;
}

// The tiled and the whole drawing compared a few dots wide (blurred at d / 2, the tone
// the eye reads): the mean difference within `band` px of the cores' seams, and away
// from them.
struct SeamFigures {
  double nearSeams = 0.0, elsewhere = 0.0, max = 0.0;
};

SeamFigures compare(const cv::Mat& whole, const cv::Mat& tiled, const std::vector<TileLayout>& tiles, int band,
                    double sigma) {
  cv::Mat a, b, diff;
  cv::GaussianBlur(whole, a, cv::Size(), sigma);
  cv::GaussianBlur(tiled, b, cv::Size(), sigma);
  cv::absdiff(a, b, diff);
  cv::Mat nearMask(whole.size(), CV_8U, cv::Scalar(0));
  for (const TileLayout& t : tiles) {
    // A core's left and top sides are seams unless they are the picture's.
    if (t.core.x > 0) nearMask(cv::Rect(t.core.x - band, t.core.y, 2 * band, t.core.height)) = 255;
    if (t.core.y > 0) nearMask(cv::Rect(t.core.x, t.core.y - band, t.core.width, 2 * band)) = 255;
  }
  SeamFigures f;
  f.nearSeams = cv::mean(diff, nearMask)[0];
  f.elsewhere = cv::mean(diff, ~nearMask)[0];
  cv::minMaxLoc(diff, nullptr, &f.max);
  return f;
}

}  // namespace

TEST(GpuTiles, PlanCoversThePictureOnceWithAlignedMargins) {
  const std::vector<TileLayout> tiles = planTiles(1001, 703, 250, 101, 6);
  cv::Mat cover(703, 1001, CV_32S, cv::Scalar(0));
  for (const TileLayout& t : tiles) {
    cover(t.core) += 1;
    EXPECT_EQ(t.core.x % 6, 0);
    EXPECT_EQ(t.core.y % 6, 0);
    EXPECT_EQ(t.tile.x % 6, 0);
    EXPECT_EQ(t.tile.y % 6, 0);
    EXPECT_EQ((t.tile & t.core), t.core);
    // The margin (101 rounded up to 102) on every side inside the picture.
    if (t.core.x > 0) EXPECT_EQ(t.core.x - t.tile.x, 102);
    if (t.core.br().x < 1001) EXPECT_EQ(t.tile.br().x - t.core.br().x, std::min(102, 1001 - t.core.br().x));
    if (t.core.y > 0) EXPECT_EQ(t.core.y - t.tile.y, 102);
    EXPECT_LE(t.core.width, 246);  // 250 rounded down to the alignment
  }
  double lo, hi;
  cv::minMaxLoc(cover, &lo, &hi);
  EXPECT_EQ(lo, 1.0);
  EXPECT_EQ(hi, 1.0);
  // Fits: no tiles; over the texture limit or the budget: tiles that fit both.
  EXPECT_EQ(autoTileCore(1000, 1000, 100, 2, 16384, 1e9), 0);
  const int core = autoTileCore(20000, 1000, 100, 2, 16384, 1e12);
  EXPECT_GT(core, 0);
  EXPECT_LE(core + 200, 16384);
  const int byBudget = autoTileCore(4000, 4000, 100, 2, 16384, 2000.0 * 2000.0 * kStillBytesPerPixel);
  EXPECT_GT(byBudget, 0);
  EXPECT_LE(byBudget + 200, 2000);
  EXPECT_THROW(autoTileCore(4000, 4000, 100, 2, 150, 1e12), std::invalid_argument);
}

// A still drawn in 12 tiles draws what it draws whole: the same hedcut, to the GPU's
// rounding, with no more difference at the seams than elsewhere. With margins too narrow
// for the passes' reach the seams show, which is what the test guards against.
TEST(GpuTiles, TiledStillMatchesTheWholeWithoutSeams) {
  const cv::Mat img = chelseaAt(2.0);  // 902 x 600
  const PipelineParams params{};
  Pipeline p(params);
  const cv::Mat whole = p.run(img);
  const int core = 256;
  const cv::Mat tiled = runTiled(p, img, core);
  ASSERT_EQ(tiled.size(), whole.size());
  const int cell = floodCellFor(params), align = tileAlign(cell);
  const std::vector<TileLayout> tiles = planTiles(img.cols, img.rows, core, tileMargin(params), align);
  ASSERT_EQ(tiles.size(), 12u);
  const double sigma = 0.5 * params.spacing;
  const SeamFigures f = compare(whole, tiled, tiles, params.spacing, sigma);
  std::printf("tiled (margins %d px) against whole, blurred at %.1f px: near the seams %.5f, elsewhere %.5f, "
              "max %.4f\n", tileMargin(params), sigma, f.nearSeams, f.elsewhere, f.max);
  // (0.0003 while each tile's ETF took its own largest gradient as the whole picture's.)
  EXPECT_LT(f.elsewhere, 0.0002);
  EXPECT_LT(f.nearSeams, 2.0 * f.elsewhere + 0.001);
  // A few spots where the synthesis settled otherwise from the rounding (dots placed
  // differently, as a change of seed would), not seams.
  EXPECT_LT(f.max, 0.12);
  // The quality figures of the two drawings agree.
  const cv::Mat lum = metrics::luminance(img);
  const double toneWhole = metrics::blurredPsnr(whole, lum, 2.0), toneTiled = metrics::blurredPsnr(tiled, lum, 2.0);
  EXPECT_NEAR(toneTiled, toneWhole, 0.1);

  // Margins of one spacing: the tiles' passes see their borders, and the seams show.
  const cv::Mat narrow = runTiled(p, img, core, {}, params.spacing);
  const std::vector<TileLayout> narrowTiles = planTiles(img.cols, img.rows, core, params.spacing, align);
  const SeamFigures g = compare(whole, narrow, narrowTiles, params.spacing, sigma);
  std::printf("with %d-px margins: near the seams %.5f, elsewhere %.5f, max %.4f\n", params.spacing, g.nearSeams,
              g.elsewhere, g.max);
  EXPECT_GT(g.nearSeams, 2.0 * g.elsewhere + 0.001);

  // The pipeline is left for whole pictures: the next run is the first one's.
  const cv::Mat again = p.run(img);
  EXPECT_EQ(cv::countNonZero(again != whole), 0);
}

// A still wider than the GPU's texture limit, which Pipeline::run refuses, is drawn in
// tiles that fit (what the CLI and the library's Stylizer do on their own).
TEST(GpuTiles, StillsOverTheTextureLimitAreDrawnInTiles) {
  GLint maxSide = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSide);
  cv::Mat img;
  cv::resize(chelseaAt(1.0), img, cv::Size(maxSide + 64, 48), 0, 0, cv::INTER_AREA);
  const PipelineParams params{};
  Pipeline p(params);
  EXPECT_THROW(p.run(img), gpu::FrameSizeError);
  const int core = autoTileCore(params, img.cols, img.rows, maxSide, kDefaultStillBudgetBytes);
  ASSERT_GT(core, 0);
  const cv::Mat out = runTiled(p, img, core);
  ASSERT_EQ(out.size(), img.size());
  double lo, hi;
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_LT(lo, 0.01);
  EXPECT_GT(hi, 0.99);
  // The widest part the GPU takes whole draws the same, a few dots wide, up to the
  // margin before its cut-off side.
  const cv::Rect part(0, 0, maxSide, img.rows);
  const cv::Mat whole = p.run(img(part).clone());
  const cv::Rect same(0, 0, maxSide - tileMargin(params), img.rows);
  cv::Mat a, b, diff;
  cv::GaussianBlur(whole(same), a, cv::Size(), 3.0);
  cv::GaussianBlur(out(same), b, cv::Size(), 3.0);
  cv::absdiff(a, b, diff);
  const double mean = cv::mean(diff)[0];
  std::printf("%d x %d in tiles of %d px: against the widest whole part, blurred, mean %.5f\n", img.cols, img.rows,
              core, mean);
  EXPECT_LT(mean, 0.002);
}

// The options whose passes reach past a pixel's neighbourhood, or make something for the
// whole picture, draw in tiles what they draw whole: the automatic levels (the whole
// picture's histogram), the paper background, the dot-shape enhancement, the
// tone-adaptive spacing, the full-resolution start (the coarse one being the default).
TEST(GpuTiles, OptionsDrawInTilesWhatTheyDrawWhole) {
  const cv::Mat img = chelseaAt(1.0);
  PipelineParams levels, paper, enhance, adaptive, fullStart;
  levels.tone.autoLevels = true;
  paper.tone.background = Background::Paper;
  enhance.enhanceDots = true;
  adaptive.adaptive.enabled = true;
  adaptive.adaptive.minScale = 0.5f;
  fullStart.coarseIterations = 0;
  const std::pair<const char*, PipelineParams> cases[] = {
      {"auto-levels", levels}, {"paper", paper}, {"enhance", enhance}, {"adaptive", adaptive}, {"full-resolution start", fullStart}};
  for (const auto& [name, params] : cases) {
    // A fresh pipeline for the tiles, as the CLI has: nothing of the whole run carried over.
    Pipeline p(params), q(params);
    const cv::Mat whole = p.run(img);
    const cv::Mat tiled = runTiled(q, img, 160);
    cv::Mat a, b, diff;
    cv::GaussianBlur(whole, a, cv::Size(), 3.0);
    cv::GaussianBlur(tiled, b, cv::Size(), 3.0);
    cv::absdiff(a, b, diff);
    const double mean = cv::mean(diff)[0];
    std::printf("%s: tiled against whole, blurred, mean %.5f\n", name, mean);
    EXPECT_LT(mean, 0.002) << name;
  }
}
