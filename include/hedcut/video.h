#pragma once
// hedcut's public API for clips (the CMake target hedcut::job): the video frame loop,
// decode -> optical flow -> GPU pipeline -> encode on three threads through bounded
// queues, each frame's stripe synthesis warm-started from the previous frame's grid.
// Progress and warnings reach the caller through VideoJobCallbacks, never stderr; the
// stop request is the caller's flag. Whatever stage fails, every queue is closed, every
// thread joins, the temporary output is removed and that one error is thrown.
//
//   hedcut::job::VideoJobOptions o{.input = "in.mp4", .output = "out.mp4"};
//   std::atomic<bool> stop{false};
//   hedcut::job::convertVideo(o, hedcut::PipelineParams{}, stop);
#include <atomic>
#include <cctype>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hedcut/errors.h"
#include "hedcut/params.h"


namespace hedcut::job {

struct VideoJobOptions {
  // output empty: no file is written by the job; each frame reaches runVideoJob's
  // onFrame only (the CLI writes vector frames there).
  std::string input, output;
  double startSeconds = 0.0;   // --start
  int64_t maxFrames = -1;      // --frames; -1 = all
  double maxSeconds = -1.0;    // --duration: frames from the start up to this long; -1 = all
  // The output frames' size, 0 x 0: the input's. Larger, each frame's hedcut is drawn at
  // it from its grid (Pipeline::renderAt, as for stills: dots, not enlarged pixels);
  // smaller, area-averaged down from the input's size. The grid and the warm start stay
  // at the input's size, as its spacing does.
  int outputWidth = 0, outputHeight = 0;
  // Frames whose spacing is above this many px are drawn from copies at the working size
  // (hedcut::workingSize: scaled as they are decoded, the flow and the warm start there
  // too) at the output size above, or the input's; 0: at the input's own pixels.
  int workSpacing = kDefaultWorkSpacing;
  int warmupFrames = 0;        // decoded and stylised before the start, not written
  bool cold = false;           // --cold: every frame independent
  int crf = 18;
  std::string preset = "fast";
  bool noAudio = false;        // --no-audio: the video stream alone
  // --joinable: H.264 without B-frames, whose decode order is its display order, so that
  // parts of one clip made apart join by stream copy with rising timestamps (hedcut join).
  bool joinable = false;
  // A segment of a plan with cross-fades (hedcut run-segment): the first head frames go
  // to segmentHeadPath, the last tail frames of maxFrames to segmentTailPath (lossless
  // Matroska), the rest to output; each file's timestamps start at 0.
  int segmentHeadFrames = 0, segmentTailFrames = 0;
  std::string segmentHeadPath, segmentTailPath;
  bool quiet = false;           // the CLI prints no progress line or summary (the job prints nothing)
  bool timings = false;        // glFinish between passes and report each pass's mean time
  // The warm start's optical flow (docs/video.md): DIS at OpenCV's medium preset with its
  // patches searched down to full resolution (medium-full), the preset itself (medium, down
  // to half resolution), or the fast preset, on the frames or (fast-half) on frames halved
  // where they are at least halfFlowFromWidth wide; or gpu, DIS in compute shaders on the
  // GPU thread (motion::GpuMotion); auto: gpu on a real GPU, medium on a software
  // renderer such as llvmpipe (where the GPU's flow runs on the CPU, and slower).
  std::string warmFlow = "auto";
  // The warm start's consistency mask (docs/video.md item 2): inverse, the backward flow
  // checked against its own inverse (motion::invertFlow), which fails at disocclusions,
  // folds and motion boundaries; or flows, against a second flow computed the other way,
  // as the yardstick does, which fails also where the two flows' noise disagrees: the
  // same coherence on the suite at twice the flow's cost (docs/coherence.md).
  std::string warmMask = "inverse";
  int halfFlowFromWidth = 640;
  // Frames (and audio packets) in flight between the decoder and the GPU, and between
  // the GPU and the encoder: what keeps memory flat however long the clip. Each frame
  // waiting upstream holds its picture and its flow; two absorb the threads' jitter as
  // well as three did on this CPU, in less memory (docs/benchmarks.md, "Three refinement
  // iterations").
  int queueDepth = 2;
  std::uint64_t maxPixels = 40'000'000;  // --max-pixels, a frame's
  int maxTextureSize = 0;               // the GPU's (GL_MAX_TEXTURE_SIZE); 0 = unchecked
};

// A file a folder batch takes as a clip, by its extension (an animated GIF included).
inline bool isVideoPath(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {".mp4", ".mkv", ".mov", ".m4v", ".avi", ".webm", ".ts", ".mts", ".m2ts", ".mpg", ".mpeg", ".ogv",
                        ".flv", ".wmv", ".gif"})
    if (ext == e) return true;
  return false;
}

// Frames smaller than this on either side run cold (too small for the optical flow).
inline constexpr int kMinFlowSide = 16;

// The choices VideoJobOptions::warmFlow and ::warmMask take: the CLI offers these, and the
// job refuses any other string a library caller passes.
inline const std::vector<std::string> kWarmFlows{"auto", "medium", "medium-full", "fast", "fast-half", "gpu"};
inline const std::vector<std::string> kWarmMasks{"inverse", "flows"};
// libx264's presets, fastest first (VideoJobOptions::preset).
inline const std::vector<std::string> kX264Presets{"ultrafast", "superfast", "veryfast", "faster", "fast",
                                                   "medium",    "slow",      "slower",   "veryslow", "placebo"};

struct VideoJobResult {
  int64_t framesWritten = 0;
  int64_t framesExpected = 0;  // 0 if unknown
  int64_t corruptPackets = 0;
  int64_t sceneCuts = 0;
  std::string warmFlow;  // the flow the warm start used (auto resolved); empty when cold
  bool truncated = false;
  bool interrupted = false;
  double seconds = 0.0;
  // With timings: mean milliseconds per frame of each GPU pass (over the frames after the
  // first two, which include shader compilation, when there are more), and of the other
  // threads' work (decode, flow, encode, over every frame), in order.
  std::vector<std::pair<std::string, double>> meanMs;
  // With timings, on Linux: the same passes' mean CPU milliseconds, of the GPU thread and
  // a software renderer's threads together (a real GPU's work is not in them); and every
  // thread's, summed by what it does ("hedcut-decode": decoding and the CPU's flow, with
  // OpenCV's workers; "hedcut-encode": encoding and muxing, with the codec's workers;
  // "gpu": this thread, the GPU's flow and the driver's), over the frames after the first
  // two, with the wall milliseconds a frame those frames took.
  std::vector<std::pair<std::string, double>> meanCpuMs, threadCpuMs;
  double measuredWallMs = 0.0;
  // With timings: the mean share of refine blocks flagged on warm frames (the rest of the
  // warped grid is kept as it is), the shares the stripe match and its row averages ran
  // on (the flagged blocks with the margins their windows need), and the number of warm
  // frames.
  double refinedShare = 0.0, matchedShare = 0.0, rowShare = 0.0;
  int64_t warmFrames = 0;
  // With timings, on warm frames: the mean shares of 16 x 16 blocks whose tone changed and
  // of those the line passes computed (the rest carried, PipelineParams::carryTolerance),
  // and the frames that kept the last MBA lattice or computed every block because the
  // gradient's maximum moved.
  double carryChangedShare = 0.0, carryComputedShare = 0.0;
  int64_t latticeKeptFrames = 0, carryRefusedFrames = 0;
  int64_t keptFrames = 0;  // of those, kept whole: nothing changed or moved (a static shot)
};

// After each written frame: how far the job is.
struct VideoJobProgress {
  int64_t done = 0;         // frames written
  int64_t total = 0;        // frames expected, 0 if unknown
  double elapsedSeconds = 0.0;
  bool warm = false;        // the last frame was warm-started
  // The first frame written's share of input pixels darker than a quarter of white (its
  // hedcut is then mostly ink: --auto-levels lifts it); -1 on the frames after it.
  double darkShare = -1.0;
};

struct VideoJobCallbacks {
  std::function<void(const std::string&)> warn;           // one line, no newline
  std::function<void(const VideoJobProgress&)> progress;  // called on the GPU thread
};

// The options that cannot be used, by their names here ("warmFlow", "maxFrames"): an
// unknown flow or mask, a frame count, start or warm-up out of range; empty when none.
// (hedcut::validate(PipelineParams) checks the parameters.)
std::vector<ParamError> validate(const VideoJobOptions& options);

// Opens options.input, checks it (size limits, the start; validate() for both the options
// and the parameters), makes a headless GPU context on this thread and runs the loop (its
// GPU work on this thread). Throws hedcut::PathError (path() names the file) for bad input
// or output or options, and hedcut::GpuUnavailable when no GPU context can be made or the
// GPU fails (hedcut/errors.h).
VideoJobResult convertVideo(const VideoJobOptions& options, const PipelineParams& params,
                            const std::atomic<bool>& stop, const VideoJobCallbacks& callbacks = {});

}  // namespace hedcut::job
