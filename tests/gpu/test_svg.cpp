#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gpu_test.h"
#include "pipeline/pipeline.h"
#include "metrics/quality.h"
#include "vector/svg.h"

using namespace hedcut;
namespace fs = std::filesystem;

namespace {

// The SVG rasterised by librsvg at 8 x and area-averaged back down, as gray in [0, 1].
// librsvg flattens a circle into a polygon inside it with a tolerance in the document's
// units, so small circles come out light: on chelsea the mean tone at 1 x was 0.013
// above the exact area's, at 4 x 0.003, at 8 x 0.0007.
cv::Mat rasterise(const std::string& svg, const std::string& name) {
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "svg";
  fs::create_directories(dir);
  const fs::path in = dir / (name + ".svg"), out = dir / (name + ".png");
  std::ofstream(in) << svg;
  const std::string cmd = "rsvg-convert --zoom 8 '" + in.string() + "' -o '" + out.string() + "'";
  if (std::system(cmd.c_str()) != 0) return {};
  cv::Mat big = cv::imread(out.string(), cv::IMREAD_GRAYSCALE), small;
  if (big.empty()) return {};
  cv::resize(big, small, {}, 0.125, 0.125, cv::INTER_AREA);
  small.convertTo(small, CV_32F, 1.0 / 255.0);
  return small;
}

bool haveRsvg() { return std::system("rsvg-convert --version > /dev/null 2>&1") == 0; }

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
  EXPECT_GT(scene.hatching.size(), 10u);
  EXPECT_GT(scene.lineLoops.size(), 10u);
}

// The yardstick on the bundled stills: the SVG rasterised by librsvg and the
// raster output, each blurred at sigma 4 against the input's luminance (docs/quality.md's
// tone PSNR), over the interior (12 px in, where the page cuts circles and the raster
// is not cut), within 1 dB of each other.
TEST(GpuSvg, BundledStillsKeepTheRastersTonePsnr) {
  if (!haveRsvg()) GTEST_SKIP() << "rsvg-convert (librsvg2-bin) not installed";
  for (const char* name : {"chelsea", "coffee"}) {
    const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/" + name + ".png", cv::IMREAD_COLOR);
    ASSERT_FALSE(bgr.empty());
    const PipelineParams params;
    Pipeline p(params);
    const cv::Mat raster = p.run(bgr);
    const cv::Mat lum = p.download(Stage::Luminance);
    const auto scene = vector::extractScene(vector::sceneInputs(p, params), params);
    const cv::Mat svg = rasterise(vector::toSvg(scene, params), std::string("still-") + name);
    ASSERT_FALSE(svg.empty());
    const cv::Rect inner(12, 12, raster.cols - 24, raster.rows - 24);
    const double a = metrics::blurredPsnr(raster(inner).clone(), lum(inner).clone(), 4.0);
    const double b = metrics::blurredPsnr(svg(inner).clone(), lum(inner).clone(), 4.0);
    std::printf("[ svg      ] %s: tone PSNR raster %.2f dB, svg %.2f dB (%zu dots, %zu hatch runs)\n", name, a, b,
                scene.dots.size(), scene.hatching.size());
    EXPECT_GT(b, a - 1.0) << name;
  }
}
