// The segments library (src/segments) without a GPU: a plan of a small clip, and the video
// job each segment's part is made with, filled from the manifest; the checks that stop a
// run or a join before any work.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgproc.hpp>

#include "hedcut/errors.h"
#include "segments/segments.h"
#include "video/av.h"
#include "video/writer.h"

using namespace hedcut;
namespace fs = std::filesystem;

namespace {

// 60 frames at 25 fps of a square moving over a gradient.
std::string planClip(const fs::path& dir) {
  av_log_set_level(AV_LOG_QUIET);
  const std::string path = (dir / "clip.mkv").string();
  video::WriterConfig wc;
  wc.width = 64;
  wc.height = 48;
  wc.timeBase = {1, 25};
  wc.frameRate = {25, 1};
  video::VideoWriter w(path, wc, nullptr, [](const std::string&) {});
  for (int k = 0; k < 60; ++k) {
    cv::Mat f(wc.height, wc.width, CV_8UC3);
    for (int x = 0; x < f.cols; ++x) f.col(x).setTo(cv::Scalar::all(40 + 3 * x));
    cv::rectangle(f, cv::Rect(4 + k / 2, 10, 16, 16), cv::Scalar::all(230), cv::FILLED);
    w.write(f, k);
  }
  w.finish();
  return path;
}

}  // namespace

TEST(SegmentsLibrary, EachSegmentsJobComesFromItsManifest) {
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "segments-library";
  fs::remove_all(dir);
  fs::create_directories(dir);
  segments::PlanOptions po;
  po.input = planClip(dir);
  po.folder = (dir / "plan").string();
  po.segments = 3;
  po.warmup = 5;
  po.fade = 4;
  po.crf = 23;
  po.preset = "veryfast";
  po.args = {"--spacing", "8"};
  const segments::PlanResult r = segments::plan(po);
  EXPECT_EQ(r.frames, 60);
  EXPECT_EQ(r.segments, 3u);
  EXPECT_TRUE(fs::exists(r.sbatch));
  EXPECT_TRUE(fs::exists(r.parallel));

  const segments::Manifest m = segments::loadManifest(r.manifest);
  ASSERT_EQ(m.segments.size(), 3u);
  EXPECT_EQ(m.args, po.args);
  int64_t covered = 0;
  job::VideoJobOptions conversion;
  conversion.warmFlow = "medium-full";  // the conversion's own choice, kept
  for (size_t i = 0; i < m.segments.size(); ++i) {
    const segments::Segment& s = m.segments[i];
    EXPECT_EQ(s.startFrame, covered) << "segment " << i;
    covered += s.frames;
    const job::VideoJobOptions v = segments::segmentJob(m, i, conversion);
    EXPECT_EQ(v.input, m.input);
    EXPECT_EQ(v.output, m.partPath(i).string());
    EXPECT_EQ(v.maxFrames, s.frames + s.tail);
    EXPECT_EQ(v.warmupFrames, s.warmup);
    EXPECT_DOUBLE_EQ(v.startSeconds, s.startSeconds);
    EXPECT_EQ(v.crf, 23);
    EXPECT_EQ(v.preset, "veryfast");
    EXPECT_TRUE(v.joinable);
    EXPECT_TRUE(v.noAudio);
    EXPECT_EQ(v.warmFlow, "medium-full");
    // The first segment has no warm-up or fade in; the later ones, cut within the shot,
    // have both, and every segment but the last a tail for the next fade.
    EXPECT_EQ(s.warmup, i == 0 ? 0 : 5) << "segment " << i;
    EXPECT_EQ(v.segmentHeadFrames, i == 0 ? 0 : 4) << "segment " << i;
    EXPECT_EQ(v.segmentTailFrames, i + 1 < m.segments.size() ? 4 : 0) << "segment " << i;
    EXPECT_EQ(v.segmentHeadPath.empty(), i == 0);
    EXPECT_TRUE(fs::is_directory(m.partPath(i).parent_path()));
  }
  EXPECT_EQ(covered, 60);

  // Nothing made yet: every segment is broken, each file told, and the Slurm list is whole.
  int told = 0;
  const std::vector<size_t> bad = segments::brokenSegments(m, [&](size_t, const segments::FileCheck& c) {
    EXPECT_FALSE(c.why.empty());
    ++told;
  });
  EXPECT_EQ(bad, (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(told, 1 + 2 + 2 + 2);  // parts, heads of 1 and 2, tails of 0 and 1
  EXPECT_EQ(segments::arrayList(bad), "0-2");
  EXPECT_EQ(segments::arrayList({0, 1, 3, 5, 6, 7}), "0,1,3,5-7");

  // An input changed since the plan is refused, naming it.
  { std::ofstream(m.input, std::ios::app) << "x"; }
  try {
    segments::segmentJob(m, 0, conversion);
    ADD_FAILURE() << "a changed input was taken";
  } catch (const PathError& e) {
    EXPECT_EQ(e.path(), m.input);
  }
  // The plan's own options are refused among the conversion's.
  po.args = {"--frames", "3"};
  EXPECT_THROW(segments::plan(po), PathError);
}
