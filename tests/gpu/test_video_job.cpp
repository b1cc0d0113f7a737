// The frame loop as a library part (job/video_job.h): it runs a clip end to end through
// the callbacks, and whatever stage fails (a writer that fails on frame N, a reader that
// fails), it ends promptly, joins its threads, leaves no temporary behind and passes the
// one error up.
#include <gtest/gtest.h>

#include <tuple>

#include <opencv2/imgproc.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpu_test.h"
#include "job/video_job.h"
#include "pipeline/pipeline.h"
#include "video/av.h"
#include "video/reader.h"
#include "video/writer.h"

using namespace hedcut;
namespace fs = std::filesystem;

namespace {

// A small clip of a textured square moving over a gradient, written once per test run
// with the library's own writer.
std::string testClip(int frames) {
  av_log_set_level(AV_LOG_QUIET);
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "video-job";
  fs::create_directories(dir);
  const std::string path = (dir / ("clip-" + std::to_string(frames) + ".mkv")).string();
  if (fs::exists(path)) return path;
  video::WriterConfig wc;
  wc.width = 96;
  wc.height = 64;
  wc.timeBase = {1, 25};
  wc.frameRate = {25, 1};
  video::VideoWriter w(path, wc, nullptr, [](const std::string&) {});
  for (int k = 0; k < frames; ++k) {
    cv::Mat f(wc.height, wc.width, CV_8UC3);
    for (int y = 0; y < f.rows; ++y)
      for (int x = 0; x < f.cols; ++x) f.at<cv::Vec3b>(y, x) = cv::Vec3b::all(static_cast<uchar>(40 + 2 * x));
    cv::rectangle(f, cv::Rect(10 + 2 * k, 16 + k / 2, 28, 24), cv::Scalar(230, 230, 230), cv::FILLED);
    cv::circle(f, {24 + 2 * k, 28 + k / 2}, 6, cv::Scalar(20, 20, 20), cv::FILLED);
    w.write(f, k);
  }
  w.finish();
  return path;
}

// What the output's folder holds besides the input clips: any leftover temporary shows.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind("clip-", 0) != 0) names.push_back(e.path().filename().string());
  return names;
}

// Runs the job here (this thread holds the GL context) under a watchdog: a loop that
// hangs fails the test by aborting, since a stuck thread cannot be joined, instead of
// hanging CTest.
template <typename F>
void runWithin(std::chrono::seconds limit, F f) {
  std::mutex m;
  std::condition_variable cv;
  bool done = false;
  std::thread watchdog([&] {
    std::unique_lock lock(m);
    if (!cv.wait_for(lock, limit, [&] { return done; })) {
      std::fprintf(stderr, "the frame loop did not end within %lld s\n", static_cast<long long>(limit.count()));
      std::abort();
    }
  });
  f();
  {
    std::lock_guard lock(m);
    done = true;
  }
  cv.notify_one();
  watchdog.join();
}

// The message of the E that `job` throws, run under the watchdog; empty when it throws
// none. Any other exception goes up and fails the test.
template <typename E, typename F>
std::string errorWithin(F job) {
  std::string error;
  runWithin(std::chrono::seconds(60), [&] {
    try {
      job();
    } catch (const E& e) {
      error = e.what();
    }
  });
  return error;
}

class FailingWriter : public video::VideoWriter {
 public:
  FailingWriter(const std::string& path, const video::WriterConfig& wc, const video::VideoReader* src,
                std::function<void(const std::string&)> warn, int failAt)
      : VideoWriter(path, wc, src, std::move(warn)), failAt_(failAt) {}
  void write(const cv::Mat& frame, int64_t pts) override {
    if (++n_ == failAt_) throw video::VideoError("out.mkv", "disk full (a test writer that fails)");
    VideoWriter::write(frame, pts);
  }

 private:
  int failAt_, n_ = 0;
};

class FailingReader : public video::VideoReader {
 public:
  FailingReader(const std::string& path, int failAt) : VideoReader(path), failAt_(failAt) {}
  bool read(video::DecodedFrame& f) override {
    if (++n_ == failAt_) throw video::VideoError(path(), "read error (a test reader that fails)");
    return VideoReader::read(f);
  }

 private:
  int failAt_, n_ = 0;
};

// An empty folder for one case beside the test clips, and the output path in it.
std::string freshOutput(const std::string& clip, const std::string& name) {
  const fs::path dir = fs::path(clip).parent_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return (dir / "out.mkv").string();
}

job::VideoJobOptions options(const std::string& in, const std::string& out) {
  job::VideoJobOptions o;
  o.input = in;
  o.output = out;
  o.preset = "ultrafast";
  return o;
}

PipelineParams smallParams() { return PipelineParams{.iterations = 2, .warmIterations = 1}; }

}  // namespace

// A clean run through the library: every frame written, progress reported per frame,
// warm frames after the first, and the output in place with no temporary beside it.
TEST(VideoJob, RunsAClipThroughTheCallbacks) {
  (void)test::context();
  const std::string in = testClip(12);
  const std::string out = freshOutput(in, "ok");
  const fs::path dir = fs::path(out).parent_path();
  std::vector<job::VideoJobProgress> seen;
  std::atomic<bool> stop{false};
  job::VideoJobResult r;
  video::VideoReader reader(in);
  job::VideoJobCallbacks cb;
  cb.progress = [&](const job::VideoJobProgress& p) { seen.push_back(p); };
  runWithin(std::chrono::seconds(120), [&] { r = job::runVideoJob(options(in, out), smallParams(), reader, stop, cb); });
  EXPECT_EQ(r.framesWritten, 12);
  ASSERT_EQ(seen.size(), 12u);
  EXPECT_EQ(seen.back().done, 12);
  EXPECT_FALSE(seen.front().warm);
  EXPECT_TRUE(seen.back().warm);
  EXPECT_TRUE(fs::exists(out));
  EXPECT_EQ(leftovers(dir), std::vector<std::string>{"out.mkv"});
  video::VideoReader check(out);
  video::DecodedFrame f;
  int frames = 0;
  while (check.read(f)) ++frames;
  EXPECT_EQ(frames, 12);
}

// --timings accounts the CPU a frame costs by what spends it: every pass's wall and CPU
// time, and the threads' CPU by group, the decoder (with the flow) and the encoder apart
// from the GPU thread and the driver's; each group did work, so each is above zero.
TEST(VideoJob, TimingsAccountTheThreadsCpuByWhatTheyDo) {
  (void)test::context();
  const std::string in = testClip(12);
  const std::string out = freshOutput(in, "timings");
  std::atomic<bool> stop{false};
  job::VideoJobResult r;
  video::VideoReader reader(in);
  job::VideoJobOptions o = options(in, out);
  o.timings = true;
  o.warmFlow = "medium";
  runWithin(std::chrono::seconds(120), [&] { r = job::runVideoJob(o, smallParams(), reader, stop, {}); });
  ASSERT_EQ(r.framesWritten, 12);
  ASSERT_FALSE(r.meanCpuMs.empty());
  ASSERT_LE(r.meanCpuMs.size(), r.meanMs.size());
  for (size_t i = 0; i < r.meanCpuMs.size(); ++i) EXPECT_EQ(r.meanCpuMs[i].first, r.meanMs[i].first);
  std::vector<std::string> groups;
  for (const auto& [name, ms] : r.threadCpuMs) {
    groups.push_back(name);
    EXPECT_GT(ms, 0.0) << name;
  }
  EXPECT_EQ(groups, (std::vector<std::string>{"hedcut-decode", "hedcut-encode", "gpu"}));
  EXPECT_GT(r.measuredWallMs, 0.0);
}

// A library caller's warmFlow and warmMask are strings: one the job does not know is
// refused with the field named in the library's terms (not the CLI's option) as the
// error's field(), before a frame is read or an output made.
TEST(VideoJob, AnUnknownFlowOrMaskIsRefusedBeforeAnyWork) {
  (void)test::context();
  const std::string in = testClip(4);
  for (const auto& [flow, mask, named] : {std::tuple<const char*, const char*, const char*>{"dis", "inverse", "warmFlow"},
                                          {"medium-full", "both", "warmMask"}}) {
    const std::string out = freshOutput(in, std::string("unknown-") + mask);
    job::VideoJobOptions o = options(in, out);
    o.warmFlow = flow;
    o.warmMask = mask;
    std::atomic<bool> stop{false};
    video::VideoReader reader(in);
    std::string field;
    const std::string error = errorWithin<video::VideoError>([&] {
      try {
        job::runVideoJob(o, smallParams(), reader, stop, {});
      } catch (const video::VideoError& e) {
        field = e.field();
        throw;
      }
    });
    EXPECT_EQ(field, named) << error;
    EXPECT_EQ(error.find("--"), std::string::npos) << error;
    EXPECT_TRUE(leftovers(fs::path(out).parent_path()).empty());
  }
}

// --warm-flow gpu: the flow computed on the GPU thread (motion::GpuMotion) warm-starts every
// frame after the first, and the same clip gives the same frames twice over.
TEST(VideoJob, TheGpuFlowWarmStartsEveryFrameAndRepeatsItself) {
  (void)test::context();
  const std::string in = testClip(12);
  std::vector<std::vector<cv::Mat>> runs;
  for (int run = 0; run < 2; ++run) {
    std::vector<cv::Mat> frames;
    std::vector<bool> warm;
    job::VideoJobOptions o = options(in, "");
    o.warmFlow = "gpu";
    std::atomic<bool> stop{false};
    video::VideoReader reader(in);
    job::VideoJobResult r;
    auto keep = [&](const Pipeline& p, const job::VideoJobProgress& g) {
      frames.push_back(p.download(Stage::Output));
      warm.push_back(g.warm);
    };
    runWithin(std::chrono::seconds(300), [&] { r = job::runVideoJob(o, smallParams(), reader, stop, {}, keep); });
    ASSERT_EQ(frames.size(), 12u);
    EXPECT_EQ(r.sceneCuts, 0);
    EXPECT_FALSE(warm.front());
    for (size_t k = 1; k < warm.size(); ++k) EXPECT_TRUE(warm[k]) << "frame " << k;
    runs.push_back(std::move(frames));
  }
  for (size_t k = 0; k < runs[0].size(); ++k) EXPECT_EQ(cv::norm(runs[0][k], runs[1][k], cv::NORM_INF), 0.0) << "frame " << k;
}

// The encoder fails on frame N while the decoder, ahead of it, fills its queue: the loop
// must close every queue (the decoder used to wait forever on a full one), join, remove
// the temporary and throw the writer's error, once.
TEST(VideoJob, AWriterThatFailsEndsTheRunCleanly) {
  (void)test::context();
  const std::string in = testClip(40);
  for (int failAt : {1, 4}) {
    const std::string out = freshOutput(in, ("writer-fails-" + std::to_string(failAt)));
    const fs::path dir = fs::path(out).parent_path();
    std::atomic<bool> stop{false};
    video::VideoReader reader(in);
    job::VideoJobCallbacks cb;
    std::vector<std::string> warnings;
    cb.warn = [&](const std::string& w) { warnings.push_back(w); };
    const job::MakeWriter makeWriter = [&](const std::string& path, const video::WriterConfig& wc,
                                           const video::VideoReader* src,
                                           std::function<void(const std::string&)> warn) -> std::unique_ptr<video::VideoWriter> {
      return std::make_unique<FailingWriter>(path, wc, src, std::move(warn), failAt);
    };
    const auto t0 = std::chrono::steady_clock::now();
    const std::string error = errorWithin<video::VideoError>([&] {
      job::runVideoJob(options(in, out), smallParams(), reader, stop, cb, {}, makeWriter);
    });
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ job ] writer fails on frame %d: ended in %.2f s with \"%s\"\n", failAt, s, error.c_str());
    EXPECT_EQ(error, "disk full (a test writer that fails)");
    EXPECT_TRUE(warnings.empty());
    EXPECT_TRUE(leftovers(dir).empty()) << "left behind: " << (leftovers(dir).empty() ? "" : leftovers(dir)[0]);
  }
}

// The reader fails part way: the GPU thread and the encoder, waiting on it, end; nothing
// is renamed into place and no temporary is left; the reader's error comes up.
TEST(VideoJob, AReaderThatFailsEndsTheRunCleanly) {
  (void)test::context();
  const std::string in = testClip(40);
  for (int failAt : {1, 6}) {
    const std::string out = freshOutput(in, ("reader-fails-" + std::to_string(failAt)));
    const fs::path dir = fs::path(out).parent_path();
    std::atomic<bool> stop{false};
    FailingReader reader(in, failAt);
    const std::string error = errorWithin<video::VideoError>([&] {
      job::runVideoJob(options(in, out), smallParams(), reader, stop, {});
    });
    EXPECT_EQ(error, "read error (a test reader that fails)");
    EXPECT_TRUE(leftovers(dir).empty()) << "left behind: " << (leftovers(dir).empty() ? "" : leftovers(dir)[0]);
  }
}

// The GPU thread fails part way (the per-frame hook runs on it, inside the same guard as
// the passes): the decoder, blocked on a full queue, and the encoder both end; the
// temporary is removed and the GPU thread's error comes up.
TEST(VideoJob, AGpuStageThatFailsEndsTheRunCleanly) {
  (void)test::context();
  const std::string in = testClip(40);
  // Both flows: the CPU's on the decode thread, the GPU's on the GPU thread itself.
  for (const char* flow : {"medium-full", "gpu"})
    for (int failAt : {1, 5}) {
      const std::string out = freshOutput(in, "gpu-fails-" + std::string(flow) + "-" + std::to_string(failAt));
      const fs::path dir = fs::path(out).parent_path();
      std::atomic<bool> stop{false};
      video::VideoReader reader(in);
      auto failing = [&](const Pipeline&, const job::VideoJobProgress& p) {
        if (p.done == failAt) throw std::runtime_error("GPU lost (a test stage that fails)");
      };
      job::VideoJobOptions o = options(in, out);
      o.warmFlow = flow;
      const std::string error = errorWithin<std::runtime_error>([&] {
        job::runVideoJob(o, smallParams(), reader, stop, {}, failing);
      });
      EXPECT_EQ(error, "GPU lost (a test stage that fails)") << flow;
      EXPECT_TRUE(leftovers(dir).empty()) << "left behind: " << (leftovers(dir).empty() ? "" : leftovers(dir)[0]);
    }
}

// No output file (the frames go to the per-frame hook alone, as the CLI's SVG and PDF
// frames do): the whole clip reaches the hook, and a hook that fails part way, or a reader
// that fails, still ends the run with every queue closed and every thread joined (the
// encoder thread, with no writer, only drains its queue).
TEST(VideoJob, WithoutAWriterEveryFrameReachesTheHookAndFailuresEndTheRun) {
  (void)test::context();
  const std::string in = testClip(40);
  {
    std::atomic<bool> stop{false};
    video::VideoReader reader(in);
    int64_t seen = 0;
    job::VideoJobResult r;
    runWithin(std::chrono::seconds(120), [&] {
      r = job::runVideoJob(options(in, ""), smallParams(), reader, stop, {},
                           [&](const Pipeline&, const job::VideoJobProgress& p) { seen = p.done; });
    });
    EXPECT_EQ(seen, 40);
    EXPECT_EQ(r.framesWritten, 40);
  }
  for (int failAt : {1, 5}) {
    std::atomic<bool> stop{false};
    video::VideoReader reader(in);
    auto failing = [&](const Pipeline&, const job::VideoJobProgress& p) {
      if (p.done == failAt) throw std::runtime_error("disk full (a test hook that fails)");
    };
    const std::string error = errorWithin<std::runtime_error>([&] {
      job::runVideoJob(options(in, ""), smallParams(), reader, stop, {}, failing);
    });
    EXPECT_EQ(error, "disk full (a test hook that fails)") << "hook fails on frame " << failAt;
  }
  {
    std::atomic<bool> stop{false};
    FailingReader reader(in, 6);
    const std::string error = errorWithin<video::VideoError>([&] {
      job::runVideoJob(options(in, ""), smallParams(), reader, stop, {}, [](const Pipeline&, const job::VideoJobProgress&) {});
    });
    EXPECT_EQ(error, "read error (a test reader that fails)");
  }
}

// A stop request (the CLI's SIGINT) between frames: the frames done so far are written
// and the file is whole and playable.
TEST(VideoJob, AStopRequestLeavesAPlayableFile) {
  (void)test::context();
  const std::string in = testClip(40);
  const std::string out = freshOutput(in, "stopped");
  const fs::path dir = fs::path(out).parent_path();
  std::atomic<bool> stop{false};
  video::VideoReader reader(in);
  job::VideoJobCallbacks cb;
  cb.progress = [&](const job::VideoJobProgress& p) {
    if (p.done == 5) stop.store(true);
  };
  job::VideoJobResult r;
  runWithin(std::chrono::seconds(60), [&] { r = job::runVideoJob(options(in, out), smallParams(), reader, stop, cb); });
  EXPECT_TRUE(r.interrupted);
  EXPECT_GE(r.framesWritten, 5);
  EXPECT_LT(r.framesWritten, 40);
  EXPECT_EQ(leftovers(dir), std::vector<std::string>{"out.mkv"});
  video::VideoReader check(out);
  video::DecodedFrame f;
  int64_t frames = 0;
  while (check.read(f)) ++frames;
  EXPECT_EQ(frames, r.framesWritten);
}

// 8-bit SDR out, whatever came in: an HDR clip's frames are mapped to SDR as they are
// read (BT.2100's PQ or HLG to display light, BT.2408's 203-nit white, a curve to SDR),
// and its colour description becomes BT.709's, which the output is tagged with. The
// mapping's values are the formulas worked by hand for code 128: PQ 94 nits, which SDR
// shows at code 159; HLG 51 nits, at 131 (HLG is made to look right on SDR).
TEST(VideoJob, HdrInputIsReadAsSdrBt709) {
  EXPECT_NEAR(255.0 * video::hdrToSdr(128.0 / 255.0, true), 159.2, 0.5);
  EXPECT_NEAR(255.0 * video::hdrToSdr(128.0 / 255.0, false), 131.3, 0.5);
  EXPECT_DOUBLE_EQ(video::hdrToSdr(0.0, true), 0.0);
  EXPECT_LE(video::hdrToSdr(1.0, true), 1.0);
  av_log_set_level(AV_LOG_QUIET);
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "video-job";
  fs::create_directories(dir);
  struct Case {
    const char* name;
    AVColorTransferCharacteristic trc;
    AVColorPrimaries primaries;
    AVColorSpace space;
    const char* hdr;
  };
  const Case cases[] = {
      {"sdr", AVCOL_TRC_UNSPECIFIED, AVCOL_PRI_UNSPECIFIED, AVCOL_SPC_UNSPECIFIED, ""},
      {"pq", AVCOL_TRC_SMPTE2084, AVCOL_PRI_BT2020, AVCOL_SPC_BT2020_NCL, "PQ"},
      {"hlg", AVCOL_TRC_ARIB_STD_B67, AVCOL_PRI_BT2020, AVCOL_SPC_BT2020_NCL, "HLG"},
  };
  // The same grey written under each tag: the SDR clip's reads as the code the encoder
  // and decoder leave, and the HDR clips' as that code mapped.
  double sdr = 0.0;
  for (const Case& c : cases) {
    const std::string path = (dir / (std::string("hdr-") + c.name + ".mkv")).string();
    video::WriterConfig wc;
    wc.width = 64;
    wc.height = 48;
    wc.colorTransfer = c.trc;
    wc.colorPrimaries = c.primaries;
    wc.colorSpace = c.space;
    {
      video::VideoWriter w(path, wc, nullptr, [](const std::string&) {});
      for (int k = 0; k < 3; ++k) w.write(cv::Mat(wc.height, wc.width, CV_8UC3, cv::Scalar::all(128)), k);
      w.finish();
    }
    video::VideoReader r(path);
    EXPECT_EQ(r.info().hdr, c.hdr) << c.name;
    if (*c.hdr) {
      EXPECT_EQ(r.info().colorTransfer, AVCOL_TRC_BT709) << c.name;
      EXPECT_EQ(r.info().colorPrimaries, AVCOL_PRI_BT709) << c.name;
      EXPECT_EQ(r.info().colorSpace, AVCOL_SPC_BT709) << c.name;
      const video::WriterConfig out = job::writerConfig(job::VideoJobOptions{}, r, false);
      EXPECT_EQ(out.colorTransfer, AVCOL_TRC_BT709) << c.name << ": the output is tagged SDR";
      EXPECT_EQ(out.colorPrimaries, AVCOL_PRI_BT709) << c.name;
    }
    video::DecodedFrame f;
    ASSERT_TRUE(r.read(f)) << c.name;
    const double mean = cv::mean(f.bgr)[0];
    std::printf("[ hdr      ] %s: grey 128 written, read as %.1f\n", c.name, mean);
    if (!*c.hdr) sdr = mean;
    else EXPECT_NEAR(mean, 255.0 * video::hdrToSdr(sdr / 255.0, c.trc == AVCOL_TRC_SMPTE2084), 1.5) << c.name;
  }
}

// The writer and the reader convert exactly: a flat grey, and a flat colour, written and
// read back come out within a level or two (H.264's own rounding). swscale's fast paths
// read every grey 4 to 5 levels dark (128 as 123), a tone shift in every clip.
// A BT.2020 clip's colours are read in BT.709's gamut, converted in linear light: a
// colour written under BT.2020's tags (SDR transfer) reads back as the same light in
// BT.709's primaries, worked by hand: R'G'B' (0.5, 0.5, 0.8) is linear (0.189, 0.189,
// 0.586), in BT.709 (0.160, 0.186, 0.633), R'G'B' (0.466, 0.496, 0.827). Unconverted, it
// would read as written. A grey is the same in both.
TEST(VideoJob, WideGamutInputIsReadInBt709) {
  av_log_set_level(AV_LOG_QUIET);
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "video-job";
  fs::create_directories(dir);
  struct Case {
    cv::Scalar written, expected;
  };
  const Case cases[] = {{cv::Scalar(204, 128, 128), cv::Scalar(0.827 * 255, 0.496 * 255, 0.466 * 255)},
                        {cv::Scalar::all(128), cv::Scalar::all(128)}};
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = (dir / ("bt2020-" + std::to_string(k++) + ".mkv")).string();
    video::WriterConfig wc;
    wc.width = 64;
    wc.height = 48;
    wc.colour = true;
    wc.colorTransfer = AVCOL_TRC_BT2020_10;
    wc.colorPrimaries = AVCOL_PRI_BT2020;
    wc.colorSpace = AVCOL_SPC_BT2020_NCL;
    {
      video::VideoWriter w(path, wc, nullptr, [](const std::string&) {});
      for (int i = 0; i < 3; ++i) w.write(cv::Mat(wc.height, wc.width, CV_8UC3, c.written), i);
      w.finish();
    }
    video::VideoReader r(path);
    EXPECT_EQ(r.info().colorPrimaries, AVCOL_PRI_BT709);
    EXPECT_EQ(r.info().colorSpace, AVCOL_SPC_BT709);
    video::DecodedFrame f;
    ASSERT_TRUE(r.read(f));
    const cv::Scalar m = cv::mean(f.bgr);
    std::printf("[ gamut    ] BT.2020 (%.0f %.0f %.0f) read as BT.709 (%.1f %.1f %.1f), expected (%.1f %.1f %.1f)\n",
                c.written[0], c.written[1], c.written[2], m[0], m[1], m[2], c.expected[0], c.expected[1], c.expected[2]);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(m[ch], c.expected[ch], 3.0) << "channel " << ch;
  }
}

TEST(VideoJob, WrittenFramesReadBackAsWritten) {
  av_log_set_level(AV_LOG_QUIET);
  const fs::path dir = fs::path(HEDCUT_TEST_OUT_DIR) / "video-job";
  fs::create_directories(dir);
  struct Case {
    cv::Scalar bgr;
    bool colour;
    int height = 48;  // above 576 rows the stream is BT.709's, below BT.601's
  };
  const Case cases[] = {{cv::Scalar::all(16), false},  {cv::Scalar::all(128), false}, {cv::Scalar::all(235), false},
                        {cv::Scalar::all(128), true},  {cv::Scalar(40, 120, 200), true},
                        {cv::Scalar(40, 120, 200), true, 720}};
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = (dir / ("round-trip-" + std::to_string(k++) + ".mkv")).string();
    video::WriterConfig wc;
    wc.width = 64;
    wc.height = c.height;
    wc.colour = c.colour;
    {
      video::VideoWriter w(path, wc, nullptr, [](const std::string&) {});
      for (int i = 0; i < 3; ++i) w.write(cv::Mat(wc.height, wc.width, CV_8UC3, c.bgr), i);
      w.finish();
    }
    video::VideoReader r(path);
    video::DecodedFrame f;
    ASSERT_TRUE(r.read(f));
    const cv::Scalar m = cv::mean(f.bgr);
    std::printf("[ convert  ] (%.0f %.0f %.0f) at %d rows read back as (%.1f %.1f %.1f)\n", c.bgr[0], c.bgr[1], c.bgr[2],
                c.height, m[0], m[1], m[2]);
    // Grey output is written as grey (luma only): exact to a level. Colour goes through
    // 4:2:0 chroma, whose quantisation leaves a little more.
    const double tolerance = c.colour ? 2.5 : 1.0;
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(m[ch], c.bgr[ch], tolerance) << "channel " << ch;
  }
}

// A spacing above the working spacing: the frames are scaled as they are decoded, the
// pipeline runs at the working size with the working spacing, and the frames are written
// at the clip's own size, drawn from the grid; workSpacing 0 runs at the clip's pixels.
TEST(VideoJob, ALargeSpacingRunsAtTheWorkingSize) {
  (void)test::context();
  const std::string in = testClip(12);
  PipelineParams params = smallParams();
  params.spacing = 9;
  for (int workSpacing : {6, 0}) {
    const std::string out = freshOutput(in, "working-" + std::to_string(workSpacing));
    job::VideoJobOptions o = options(in, out);
    o.workSpacing = workSpacing;
    std::atomic<bool> stop{false};
    video::VideoReader reader(in);
    int pipelineWidth = 0, pipelineSpacing = 0;
    job::VideoJobResult r;
    runWithin(std::chrono::seconds(120), [&] {
      r = job::runVideoJob(o, params, reader, stop, {}, [&](const Pipeline& p, const job::VideoJobProgress&) {
        pipelineWidth = p.texture(Stage::Output).width();
        pipelineSpacing = p.params().spacing;
      });
    });
    EXPECT_EQ(r.framesWritten, 12);
    EXPECT_EQ(pipelineWidth, workSpacing > 0 ? 64 : 96);
    EXPECT_EQ(pipelineSpacing, workSpacing > 0 ? 6 : 9);
    video::VideoReader check(out);
    EXPECT_EQ(check.info().width, 96);
    EXPECT_EQ(check.info().height, 64);
  }
}
