// The still conversion as a library job (still/still_job.h): what it writes is the
// pipeline's picture, whole or in tiles, at the output's size, and what it refuses it
// names by the job's own members, before any work.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>

#include "gpu_test.h"
#include "io/image_io.h"
#include "pipeline/pipeline.h"
#include "still/still_job.h"
#include "vector/svg.h"

using namespace hedcut;

namespace {

cv::Mat chelseaCrop() {
  const cv::Mat src = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  return src(cv::Rect(60, 40, 200, 150)).clone();
}

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "hedcut-still-job";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// The field a refusal names, or "none".
std::string refusal(const still::StillJobOptions& o, const PipelineParams& p = {}) {
  try {
    still::convertStill(o, p, chelseaCrop(), test::context());
  } catch (const still::StillJobError& e) {
    EXPECT_TRUE(e.usage) << e.what();
    return e.field;
  }
  return "none";
}

// The crop at `params` (a spacing above the working one, 6) as the job analyses it: its
// working copy, the working parameters, and a pipeline that has run on the copy.
struct WorkingRun {
  WorkingSize work;
  PipelineParams params;
  std::unique_ptr<Pipeline> pipeline;
};
WorkingRun runWorkingCopy(const cv::Mat& bgr, const PipelineParams& params) {
  WorkingRun r{workingSize(params, bgr.cols, bgr.rows, 6), {}, nullptr};
  cv::Mat small;
  cv::resize(bgr, small, cv::Size(r.work.width, r.work.height), 0, 0, cv::INTER_AREA);
  r.params = workingParams(params, r.work, 6);
  r.pipeline = std::make_unique<Pipeline>(r.params);
  r.pipeline->run(small);
  return r;
}

}  // namespace

// The job's PNG is the pipeline's own picture, to the byte, and progress names each pass
// as it begins.
TEST(StillJob, WritesThePipelinesPicture) {
  const cv::Mat bgr = chelseaCrop();
  const PipelineParams params;
  Pipeline pipeline(params);
  const cv::Mat expected = io::toOutput(pipeline.run(bgr), params);
  still::StillJobOptions o;
  o.input = "chelsea crop";
  o.output = scratch("whole.png");
  int passes = 0;
  still::StillJobCallbacks cb;
  cb.progress = [&](const still::StillJobProgress& p) {
    EXPECT_FALSE(p.pass.empty());
    EXPECT_EQ(p.tiles, 0);
    ++passes;
  };
  const still::StillJobResult r = still::convertStill(o, params, bgr, test::context(), nullptr, cb);
  EXPECT_FALSE(r.tiled);
  EXPECT_EQ(r.size.width, bgr.cols);
  EXPECT_GT(passes, 5);
  const cv::Mat written = cv::imread(o.output, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(written.size(), expected.size());
  EXPECT_EQ(cv::norm(written, expected, cv::NORM_INF), 0.0);
}

// Tiles asked for: drawn in tiles, reported by tile, and the same picture as whole
// (pipeline/tiled.h's seamless tiles); a larger output size is drawn at that size.
TEST(StillJob, TilesAndSizes) {
  const cv::Mat bgr = chelseaCrop();
  still::StillJobOptions o;
  o.input = "chelsea crop";
  o.output = scratch("whole.png");
  still::convertStill(o, {}, bgr, test::context());
  const cv::Mat whole = cv::imread(o.output, cv::IMREAD_UNCHANGED);
  o.output = scratch("tiled.png");
  o.tile = 96;
  int maxTiles = 0;
  still::StillJobCallbacks cb;
  cb.progress = [&](const still::StillJobProgress& p) { maxTiles = std::max(maxTiles, p.tiles); };
  const auto r = still::convertStill(o, {}, bgr, test::context(), nullptr, cb);
  EXPECT_TRUE(r.tiled);
  EXPECT_GE(maxTiles, 2);
  const cv::Mat tiled = cv::imread(o.output, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(tiled.size(), whole.size());
  EXPECT_EQ(cv::norm(tiled, whole, cv::NORM_INF), 0.0);
  o.tile = 0;
  o.output = scratch("large.png");
  o.size.width = 2 * bgr.cols;
  const auto large = still::convertStill(o, {}, bgr, test::context());
  EXPECT_EQ(cv::imread(o.output, cv::IMREAD_UNCHANGED).cols, 2 * bgr.cols);
  EXPECT_DOUBLE_EQ(large.size.scale, 2.0);
}

// What the job refuses, by the member at fault, with no file written.
TEST(StillJob, RefusalsNameTheJobsMembers) {
  still::StillJobOptions o;
  o.input = "chelsea crop";
  o.output = scratch("refused.svg");
  std::filesystem::remove(o.output);
  o.tile = 96;
  EXPECT_EQ(refusal(o), "tile");  // shapes are drawn whole
  o.tile = 0;
  PipelineParams mosaic;
  mosaic.style = Style::Mosaic;
  EXPECT_EQ(refusal(o, mosaic), "output");
  EXPECT_FALSE(std::filesystem::exists(o.output));
  o.output = scratch("refused.png");
  o.size.width = 4000;
  o.maxPixels = 1'000'000;
  EXPECT_EQ(refusal(o), "size");
  o.size.width = 0;
  o.gpuMemoryMiB = -1;
  EXPECT_EQ(refusal(o), "gpuMemoryMiB");
  o.gpuMemoryMiB = 4096;
  o.size.dpi = 300;  // without a print size
  try {
    still::convertStill(o, {}, chelseaCrop(), test::context());
    ADD_FAILURE() << "a resolution without a print size was taken";
  } catch (const still::OutputSizeError& e) {
    EXPECT_EQ(e.field, "size.dpi");
  }
}

// A spacing above the working spacing: the still is drawn from its copy at the working
// size (hedcut::workingSize), and the job's picture is that pipeline's, drawn at the
// still's own size from its grid, to the byte. At its own pixels (workSpacing 0) it is
// another drawing of the same tone.
TEST(StillJob, LargeSpacingDrawsFromTheWorkingSize) {
  const cv::Mat bgr = chelseaCrop();
  PipelineParams params;
  params.spacing = 12;
  const WorkingRun run = runWorkingCopy(bgr, params);
  ASSERT_TRUE(run.work.reduced());
  EXPECT_EQ(run.work.width, 100);
  EXPECT_EQ(run.work.height, 75);
  const PipelineParams& wp = run.params;
  Pipeline& pipeline = *run.pipeline;
  // The job's picture is the enlarged drawing with the feedback's round on it, which
  // brings its blurred tone closer to the still's than the drawing before that round.
  const cv::Mat plain = pipeline.renderAt(bgr.cols, bgr.rows);
  pipeline.refitAt(bgr.cols, bgr.rows);
  const cv::Mat fitted = pipeline.renderAt(bgr.cols, bgr.rows);
  const cv::Mat expected = io::toOutput(fitted, wp);
  {
    cv::Mat g, a, b;
    cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
    g.convertTo(g, CV_32F, 1.0 / 255.0);
    const double sigma = 6.0;  // d / 2 at the still's spacing
    cv::GaussianBlur(g, g, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
    cv::GaussianBlur(plain, a, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
    cv::GaussianBlur(fitted, b, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
    const cv::Rect in(24, 24, bgr.cols - 48, bgr.rows - 48);
    const double before = cv::norm(a(in), g(in), cv::NORM_L2), after = cv::norm(b(in), g(in), cv::NORM_L2);
    std::printf("blurred tone error of the enlarged drawing: %.4f before its feedback round, %.4f after\n",
                before / std::sqrt(in.area()), after / std::sqrt(in.area()));
    EXPECT_LT(after, 0.9 * before);
  }
  still::StillJobOptions o;
  o.input = "chelsea crop";
  o.output = scratch("working.png");
  const still::StillJobResult r = still::convertStill(o, params, bgr, test::context());
  const cv::Mat written = cv::imread(o.output, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(written.size(), bgr.size());
  EXPECT_EQ(r.size.width, bgr.cols);
  EXPECT_EQ(cv::norm(written, expected, cv::NORM_INF), 0.0);

  o.output = scratch("own-pixels.png");
  o.workSpacing = 0;
  still::convertStill(o, params, bgr, test::context());
  const cv::Mat own = cv::imread(o.output, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(own.size(), bgr.size());
  EXPECT_GT(cv::norm(own, written, cv::NORM_L1) / static_cast<double>(own.total()), 1.0);  // another lattice
  // Both keep the still's tone where the dots blur into it (sigma = d), to a few levels.
  cv::Mat gray, g0, g1, g2;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  using Pair = std::pair<const cv::Mat*, cv::Mat*>;
  for (auto [m, out] : {Pair{&gray, &g0}, Pair{&written, &g1}, Pair{&own, &g2}}) {
    m->convertTo(*out, CV_32F, 1.0 / 255.0);
    cv::GaussianBlur(*out, *out, cv::Size(), 12, 12, cv::BORDER_REFLECT);
  }
  const cv::Rect inner(24, 24, bgr.cols - 48, bgr.rows - 48);
  const double errWorking = cv::norm(g1(inner), g0(inner), cv::NORM_L2) / std::sqrt(inner.area());
  const double errOwn = cv::norm(g2(inner), g0(inner), cv::NORM_L2) / std::sqrt(inner.area());
  EXPECT_LT(errWorking, 0.03);
  EXPECT_LT(errOwn, 0.03);
  std::printf("blurred tone error (rms): working size %.4f, own pixels %.4f\n", errWorking, errOwn);

  o.workSpacing = -1;
  EXPECT_EQ(refusal(o, params), "workSpacing");
}

// The same still as shapes: the working copy's scene (its own spacing), scaled to the
// still's pixels, which the SVG's viewBox and page are in; its dots keep the tone there.
TEST(StillJob, LargeSpacingShapesComeFromTheWorkingSize) {
  const cv::Mat bgr = chelseaCrop();
  PipelineParams params;
  params.spacing = 12;
  const WorkingRun run = runWorkingCopy(bgr, params);
  ASSERT_TRUE(run.work.reduced());
  vector::Scene expected = vector::extractScene(vector::sceneInputs(*run.pipeline, run.params), run.params);
  ASSERT_EQ(expected.width, run.work.width);
  vector::scaleScene(expected, bgr.cols, bgr.rows);
  still::StillJobOptions o;
  o.input = "chelsea crop";
  o.shapesInMemory = true;
  const still::StillJobResult r = still::convertStill(o, params, bgr, test::context());
  EXPECT_EQ(r.scene.width, bgr.cols);
  EXPECT_EQ(r.scene.height, bgr.rows);
  ASSERT_EQ(r.scene.dots.size(), expected.dots.size());
  ASSERT_FALSE(r.scene.dots.empty());
  for (size_t i = 0; i < r.scene.dots.size(); ++i) EXPECT_EQ(r.scene.dots[i], expected.dots[i]) << i;
  EXPECT_NE(r.document.find("viewBox=\"0 0 200 150\""), std::string::npos);
  // A dot of the scaled scene is about twice a working pixel's size: radii up to 0.75 of
  // the still's spacing, not of the working one.
  float largest = 0.0f;
  for (const cv::Vec3f& d : r.scene.dots) largest = std::max(largest, d[2]);
  EXPECT_GT(largest, 0.75f * 6.0f);
  EXPECT_LE(largest, 0.75f * 12.0f * 1.01f);
  // At its own pixels the scene is the still's at its own spacing: another drawing.
  o.workSpacing = 0;
  const still::StillJobResult own = still::convertStill(o, params, bgr, test::context());
  EXPECT_EQ(own.scene.width, bgr.cols);
  EXPECT_NE(own.scene.dots.size(), r.scene.dots.size());
}
