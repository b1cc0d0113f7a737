#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gpu_test.h"
#include "../tools/rsvg_raster.h"
#include "pipeline/pipeline.h"
#include "metrics/quality.h"
#include "vector/draw.h"
#include "vector/svg.h"

using namespace hedcut;
namespace fs = std::filesystem;

namespace {

// The SVG rasterised by librsvg at 8 x (tests/tools/rsvg_raster.h), into the tests' output.
cv::Mat rasterise(const std::string& svg, const std::string& name) {
  return test::rsvgRaster(svg, fs::path(HEDCUT_TEST_OUT_DIR) / "svg", name);
}

bool haveRsvg() { return std::system("rsvg-convert --version > /dev/null 2>&1") == 0; }

// The yardstick (docs/quality.md's tone PSNR): the SVG rasterised by librsvg and
// the raster output, each blurred at sigma 4 against the input's luminance, over the
// interior (12 px in, where the page cuts circles and the raster is not cut); and with
// `paper`, the raster as the paper draws it (--tone-fit 0).
struct ToneGap {
  double raster = 0, svg = 0, paper = 0;
  bool failed = true;
};
ToneGap toneGap(const std::string& path, const std::string& name, bool paper) {
  ToneGap g;
  const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) return g;
  const PipelineParams params;
  Pipeline p(params);
  const cv::Mat raster = p.run(bgr);
  const cv::Mat lum = p.download(Stage::Luminance);
  const auto scene = vector::extractScene(vector::sceneInputs(p, params), params);
  const cv::Mat svg = rasterise(vector::toSvg(scene, params), name);
  if (svg.empty()) return g;
  const cv::Rect inner(12, 12, raster.cols - 24, raster.rows - 24);
  auto tone = [&](const cv::Mat& m) { return metrics::blurredPsnr(m(inner).clone(), lum(inner).clone(), 4.0); };
  g.raster = tone(raster);
  g.svg = tone(svg);
  if (paper) {
    PipelineParams paperParams;
    paperParams.toneFitRounds = 0;
    g.paper = tone(Pipeline(paperParams).run(bgr));
  }
  g.failed = false;
  std::printf("[ svg      ] %s: tone PSNR raster %.2f dB, svg %.2f dB (%.2f below; %zu dots, %zu hatch runs)\n", name.c_str(),
              g.raster, g.svg, g.raster - g.svg, scene.dots.size(), scene.hatching.size());
  if (paper) std::printf("[ svg      ] %s: the paper's raster (--tone-fit 0) %.2f dB\n", name.c_str(), g.paper);
  return g;
}

}  // namespace

// Flat grey patches, dots and hatching: the SVG's circles (sized by their Voronoi cells)
// and hatch strokes, rasterised, give the raster renderer's tone over the patches'
// interiors within 0.01.
TEST(GpuSvg, FlatPatchesKeepTheRastersTone) {
  if (!haveRsvg()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) not installed";
  for (const double g : {0.2, 0.3, 0.5, 0.7, 0.9}) {
    cv::Mat img(160, 160, CV_8UC3, cv::Scalar::all(std::lround(g * 255)));
    const PipelineParams params{.drawLines = false};
    Pipeline p(params);
    const cv::Mat raster = p.run(img);
    const auto scene = vector::extractScene(vector::sceneInputs(p, params), params);
    const cv::Mat svg = rasterise(vector::toSvg(scene, params), "flat" + std::to_string(std::lround(g * 100)));
    ASSERT_FALSE(svg.empty());
    const cv::Rect inner(20, 20, 120, 120);
    const double a = cv::mean(raster(inner))[0], b = cv::mean(svg(inner))[0];
    std::printf("[ svg      ] grey %.2f: raster %.4f, svg %.4f (%zu dots, %zu hatch runs)\n", g, a, b, scene.dots.size(),
                scene.hatching.size());
    EXPECT_NEAR(b, a, 0.01) << "grey " << g;
    EXPECT_FALSE(scene.dots.empty() && scene.hatching.empty());
  }
}

// A still: one circle per grid cell drawn as dots, strokes where it hatched, outlines of
// the feature lines.
TEST(GpuSvg, StillHasDotsHatchingAndLines) {
  const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  const PipelineParams params;
  Pipeline p(params);
  p.run(bgr);
  const auto scene = vector::extractScene(vector::sceneInputs(p, params), params);
  const cv::Mat style = p.download(Stage::Style);
  const double dotCells = static_cast<double>(style.total() - static_cast<size_t>(cv::countNonZero(style > 0.5f))) / 36.0;
  std::printf("[ svg      ] chelsea: %zu dots for %.0f cells of dots, %zu hatch runs, %zu line outlines\n",
              scene.dots.size(), dotCells, scene.hatching.size(), scene.lineLoops.size());
  EXPECT_NEAR(static_cast<double>(scene.dots.size()) / dotCells, 1.0, 0.15);
  // The document holds the scene: a <circle> per dot, a filled outline per run (its width
  // varies along it), a subpath per line outline, in their groups, and librsvg parses it.
  const std::string svg = vector::toSvg(scene, params);
  auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = svg.find(what); at != std::string::npos; at = svg.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<circle "), scene.dots.size());
  const size_t hatchingAt = svg.find("<g id=\"hatching\""), hatchingEnd = svg.find("</g>", hatchingAt);
  ASSERT_NE(hatchingEnd, std::string::npos);
  const std::string hatching = svg.substr(hatchingAt, hatchingEnd - hatchingAt);
  size_t outlines = 0;
  for (size_t at = hatching.find("<path d=\"M"); at != std::string::npos; at = hatching.find("<path d=\"M", at + 1)) ++outlines;
  EXPECT_EQ(outlines, scene.hatching.size());
  EXPECT_EQ(hatching.find("<polyline"), std::string::npos) << "no pen: no stroked runs";
  EXPECT_EQ(count(" Z"), scene.lineLoops.size());
  for (const char* g : {"<g id=\"hatching\"", "<g id=\"dots\"", "<g id=\"lines\""}) EXPECT_EQ(count(g), 1u) << g;
  if (haveRsvg()) EXPECT_FALSE(rasterise(svg, "counts").empty()) << "librsvg could not read the SVG";
  EXPECT_GT(scene.hatching.size(), 10u);
  EXPECT_GT(scene.lineLoops.size(), 10u);
}

// The yardstick on the bundled stills: the SVG rasterised by librsvg and the
// raster output, each blurred at sigma 4 against the input's luminance (docs/quality.md's
// tone PSNR), over the interior (12 px in, where the page cuts circles and the raster
// is not cut), within 1 dB of the raster it is fitted to (the default, with the tone
// feedback), and so above the raster as the paper draws it (--tone-fit 0).
TEST(GpuSvg, BundledStillsKeepTheRastersTonePsnr) {
  if (!haveRsvg()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) not installed";
  for (const char* name : {"chelsea", "coffee"}) {
    const ToneGap g = toneGap(std::string(HEDCUT_CLIPS_DIR) + "/" + name + ".png", std::string("still-") + name, true);
    ASSERT_FALSE(g.failed) << name;
    EXPECT_GT(g.raster, g.paper) << name << ": the tone feedback made the raster's tone worse";
    EXPECT_GT(g.svg, g.paper - 1.0) << name;
    // Issue 38's bound (docs/vector.md: runs whose width varies along them, and the
    // lines' outlines fitted, took coffee from 1.7 to 0.7 dB below the raster).
    EXPECT_GT(g.svg, g.raster - 1.0) << name;
  }
}

// The same bound on the photos the fit was not tuned on (tests/heldout-photos.txt, from
// Debian's opencv-doc: scripts/fetch-heldout.sh, which CI runs; SKIP without them).
TEST(GpuSvg, HeldOutPhotosKeepTheRastersTonePsnr) {
  if (!haveRsvg()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) not installed";
  const fs::path dir = HEDCUT_HELDOUT_DIR;
  std::ifstream list(HEDCUT_HELDOUT_LIST);
  ASSERT_TRUE(list) << HEDCUT_HELDOUT_LIST;
  std::vector<std::string> names;
  for (std::string line; std::getline(list, line);) {
    std::istringstream words(line);
    std::string name;
    if (words >> name && name[0] != '#') names.push_back(name);
  }
  ASSERT_GE(names.size(), 5u) << "issue 38 asks for five photos or more";
  for (const std::string& name : names)
    if (!fs::exists(dir / name)) GTEST_SKIP() << dir / name << " missing: run scripts/fetch-heldout.sh";
  for (const std::string& name : names) {
    const ToneGap g = toneGap((dir / name).string(), "heldout-" + fs::path(name).stem().string(), false);
    ASSERT_FALSE(g.failed) << name;
    EXPECT_GT(g.svg, g.raster - 1.0) << name;
  }
}

// The PDF (cairo) holds the same shapes as the SVG, on a page of the output's size:
// rasterised by poppler's pdftocairo, it matches the SVG rasterised by librsvg, blurred,
// and is deterministic. (Not its tone PSNR against the input: poppler fills a shape a
// little bolder than its exact area, 1.5 % more ink on 2 px circles at 8 x, which on
// chelsea darkens the whole page by 0.009.)
TEST(GpuSvg, PdfHoldsTheSvgsShapes) {
  if (!haveRsvg()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) not installed";
  if (std::system("pdftocairo -v > /dev/null 2>&1") != 0) GTEST_SKIP() << "pdftocairo (poppler-utils) not installed";
  const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  const PipelineParams params;
  Pipeline p(params);
  const cv::Mat raster = p.run(bgr);
  const auto scene = vector::extractScene(vector::sceneInputs(p, params), params);
  const std::string pdf = vector::toPdf(scene, params);
  ASSERT_EQ(pdf.compare(0, 5, "%PDF-"), 0);
  EXPECT_EQ(pdf, vector::toPdf(scene, params)) << "the same scene gives the same bytes";
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "svg";
  fs::create_directories(dir);
  std::ofstream(dir / "chelsea.pdf", std::ios::binary) << pdf;
  // The page is the pixels at 96 per inch: -r 768 draws it at 8 x.
  const std::string cmd = "pdftocairo -png -r 768 -gray -singlefile '" + (dir / "chelsea.pdf").string() + "' '" +
                          (dir / "chelsea-pdf").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  cv::Mat big = cv::imread((dir / "chelsea-pdf.png").string(), cv::IMREAD_GRAYSCALE), fromPdf;
  ASSERT_FALSE(big.empty());
  ASSERT_EQ(big.cols, raster.cols * 8);
  ASSERT_EQ(big.rows, raster.rows * 8);
  cv::resize(big, fromPdf, raster.size(), 0, 0, cv::INTER_AREA);
  fromPdf.convertTo(fromPdf, CV_32F, 1.0 / 255.0);
  const cv::Mat fromSvg = rasterise(vector::toSvg(scene, params), "pdf-twin");
  ASSERT_FALSE(fromSvg.empty());
  cv::Mat a, b;
  cv::GaussianBlur(fromPdf, a, cv::Size(), 4.0);
  cv::GaussianBlur(fromSvg, b, cv::Size(), 4.0);
  const double psnr = cv::PSNR(a, b, 1.0), bias = cv::mean(fromPdf)[0] - cv::mean(fromSvg)[0];
  std::printf("[ pdf      ] chelsea: %zu bytes; against the SVG, blurred: PSNR %.1f dB, mean %+.4f\n", pdf.size(), psnr,
              bias);
  EXPECT_GT(psnr, 35.0);
  EXPECT_LT(std::abs(bias), 0.015);
}

// A 3 x output drawn from the grid is sharper than the 1 x output enlarged (few pixels
// between ink and paper, where the enlargement's edges are three pixels of grey), and
// has its tone: area-averaged back to 1 x, blurred, the two agree.
TEST(GpuSvg, LargerOutputIsDrawnNotEnlarged) {
  const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  const PipelineParams params;
  Pipeline p(params);
  const cv::Mat one = p.run(bgr);
  const cv::Mat three = p.renderAt(one.cols * 3, one.rows * 3);
  ASSERT_EQ(three.cols, one.cols * 3);
  cv::Mat enlarged, back;
  cv::resize(one, enlarged, three.size(), 0, 0, cv::INTER_CUBIC);
  auto greyShare = [](const cv::Mat& m) {
    return static_cast<double>(cv::countNonZero((m > 0.1f) & (m < 0.9f))) / static_cast<double>(m.total());
  };
  const double g3 = greyShare(three), gUp = greyShare(enlarged);
  cv::resize(three, back, one.size(), 0, 0, cv::INTER_AREA);
  cv::Mat b1, b3;
  cv::GaussianBlur(one, b1, cv::Size(), 4.0);
  cv::GaussianBlur(back, b3, cv::Size(), 4.0);
  const double psnr = cv::PSNR(b1, b3, 1.0);
  const double meanDiff = cv::mean(back)[0] - cv::mean(one)[0];
  std::printf("[ size     ] 3x: grey pixels %.3f drawn, %.3f enlarged; tone back at 1x: PSNR %.1f dB, mean %+.4f\n", g3,
              gUp, psnr, meanDiff);
  EXPECT_LT(g3, 0.5 * gUp);
  EXPECT_GT(psnr, 35.0);
  EXPECT_LT(std::abs(meanDiff), 0.005);
  // At 1 x the scaled render is the frame's own.
  const cv::Mat same = p.renderAt(one.cols, one.rows);
  EXPECT_EQ(cv::norm(same, one, cv::NORM_INF), 0.0);
}
