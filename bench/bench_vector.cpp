// The vector output's figures for docs/vector.md, on the bundled stills: the tone PSNR of
// the SVG (rasterised by librsvg at 8 x, area-averaged back) beside the raster's, file
// sizes, the time of each step, and the pen-up travel before and after --plot-order.
// Usage: hedcut-vector-bench [OUT_DIR [PHOTO ...]]   (needs rsvg-convert and an EGL context)
// Each PHOTO (a held-out still, docs/vector.md; bench/svg_tone.sh fetches five) adds a row at
// the defaults; the bundled stills get a row for each variant.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gpu/context.h"
#include "metrics/quality.h"
#include "pipeline/pipeline.h"
#include "vector/draw.h"
#include "vector/plot.h"
#include "vector/svg.h"
#include "../tests/tools/rsvg_raster.h"

using namespace hedcut;
namespace fs = std::filesystem;

namespace {

double ms(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "hedcut-vector-bench";
  fs::create_directories(dir);
  std::string why;
  auto ctx = gpu::GpuContext::create(why);
  if (!ctx) {
    std::fprintf(stderr, "no GPU context: %s\n", why.c_str());
    return 77;
  }
  struct Variant {
    const char* name;
    PipelineParams params;
  };
  PipelineParams noLines;
  noLines.drawLines = false;
  PipelineParams dots = noLines, hatching = noLines;
  dots.sMax = 100.0f;
  hatching.sMax = 0.0f;
  const Variant variants[] = {{"defaults", {}}, {"--no-lines", noLines}, {"dots only", dots}, {"hatching only", hatching}};
  std::printf("| still, options | raster | SVG | gap | SVG unfitted | SVG file | PDF file | shapes: dots, runs, outlines | extract, fit ms |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  std::vector<std::string> stills{std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", std::string(HEDCUT_CLIPS_DIR) + "/coffee.png"};
  for (int i = 2; i < argc; ++i) stills.push_back(argv[i]);
  for (const std::string& path : stills) {
    const std::string name = fs::path(path).stem().string();
    const char* still = name.c_str();
    const cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      std::fprintf(stderr, "%s: cannot read\n", path.c_str());
      return 1;
    }
    for (const Variant& v : variants) {
      if (name != "chelsea" && name != "coffee" && std::string(v.name) != "defaults") continue;
      Pipeline p(v.params);
      const cv::Mat raster = p.run(bgr);
      const cv::Mat lum = p.download(Stage::Luminance);
      vector::SceneInputs in = vector::sceneInputs(p, v.params);
      const cv::Mat render = in.render;
      in.render.release();
      auto t0 = std::chrono::steady_clock::now();
      const vector::Scene raw = vector::extractScene(in, v.params);
      const double extractMs = ms(t0);
      in.render = render;
      t0 = std::chrono::steady_clock::now();
      const vector::Scene scene = vector::extractScene(in, v.params);
      const double fitMs = ms(t0) - extractMs;
      const std::string svg = vector::toSvg(scene, v.params), pdf = vector::toPdf(scene, v.params);
      const cv::Rect inner(12, 12, raster.cols - 24, raster.rows - 24);
      auto tone = [&](const cv::Mat& m) { return metrics::blurredPsnr(m(inner).clone(), lum(inner).clone(), 4.0); };
      const cv::Mat a = test::rsvgRaster(svg, dir, std::string(still) + "-fitted");
      const cv::Mat b = test::rsvgRaster(vector::toSvg(raw, v.params), dir, std::string(still) + "-raw");
      if (a.empty() || b.empty()) {
        std::fprintf(stderr, "rsvg-convert failed\n");
        return 1;
      }
      const double ta = tone(raster), tb = tone(a);
      std::printf("| %s, %s | %.1f dB | %.1f dB | %.2f dB | %.1f dB | %zu KB | %zu KB | %zu, %zu, %zu | %.0f, %.0f |\n", still, v.name,
                  ta, tb, ta - tb, tone(b), svg.size() / 1000, pdf.size() / 1000, scene.dots.size(),
                  scene.hatching.size(), scene.lineLoops.size(), extractMs, fitMs);
    }
  }
  // The plotter's order, on the defaults and on pen-drawn dots.
  std::printf("\n| still, dots | group | shapes | pen-up travel before | after | less | order ms |\n| --- | --- | --- | --- | --- | --- | --- |\n");
  for (const char* still : {"chelsea", "coffee"}) {
    const cv::Mat bgr = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/" + still + ".png", cv::IMREAD_COLOR);
    const PipelineParams params;
    Pipeline p(params);
    p.run(bgr);
    const vector::Scene base = vector::extractScene(vector::sceneInputs(p, params), params);
    for (const char* style : {"filled", "spiral, pen 1 px"}) {
      vector::Scene s = base;
      if (std::string(style) != "filled") vector::applyPen(s, vector::DotStyle::Spiral, 1.0f);
      const auto t0 = std::chrono::steady_clock::now();
      const auto report = vector::orderForPlotter(s);
      const double orderMs = ms(t0);
      double before = 0, after = 0;
      for (const auto& r : report) {
        std::printf("| %s, %s | %s | %zu | %.0f px | %.0f px | %.1f %% | |\n", still, style, r.group.c_str(), r.shapes,
                    r.before, r.after, 100.0 * (1.0 - r.after / std::max(r.before, 1e-9)));
        before += r.before;
        after += r.after;
      }
      std::printf("| %s, %s | all | | %.0f px | %.0f px | %.1f %% | %.0f |\n", still, style, before, after,
                  100.0 * (1.0 - after / before), orderMs);
    }
  }
  return 0;
}
