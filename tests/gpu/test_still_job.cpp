// The still conversion as a library job (still/still_job.h): what it writes is the
// pipeline's picture, whole or in tiles, at the output's size, and what it refuses it
// names by the job's own members, before any work.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <string>

#include "gpu_test.h"
#include "io/image_io.h"
#include "pipeline/pipeline.h"
#include "still/still_job.h"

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
