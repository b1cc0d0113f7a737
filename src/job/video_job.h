#pragma once
// The video frame loop, a part of the library that any program can drive (the CLI's
// progress line is one client of it): decode -> optical flow -> GPU pipeline -> encode,
// overlapped on three threads through bounded queues. The GPU pipeline runs on the
// calling thread, which must hold the GL context. Progress and warnings reach the caller
// through VideoJobCallbacks, never stderr; the stop request is the caller's flag.
//
// Whatever stage fails (the reader, the flow, the GPU, the encoder), every queue is
// closed, every thread joins, the temporary output is removed (the writer's destructor),
// and that one error is thrown to the caller.
//
// A segment (start, count) with warm-up frames before it can run on its own: the
// warm-up frames are decoded and stylised to prime the grid but not written.
#include <atomic>
#include <cctype>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"

namespace hedcut::video {
class VideoReader;
class VideoWriter;
struct VideoInfo;
struct WriterConfig;
}

namespace hedcut::job {

struct VideoJobOptions {
  std::string input, output;
  double startSeconds = 0.0;   // --start
  int64_t maxFrames = -1;      // --frames; -1 = all
  int warmupFrames = 0;        // decoded and stylised before the start, not written
  bool cold = false;           // --cold: every frame independent
  int crf = 18;
  std::string preset = "fast";
  bool quiet = false;           // the CLI prints no progress line or summary (the job prints nothing)
  bool timings = false;        // glFinish between passes and report each pass's mean time
  // The warm start's optical flow (docs/video.md): DIS at OpenCV's medium preset at full
  // resolution, or the fast preset, at full resolution or (fast-half) at half resolution
  // from 640 px wide.
  std::string warmFlow = "medium";
  std::uint64_t maxPixels = 40'000'000;  // --max-pixels, a frame's
  int maxTextureSize = 0;               // the GPU's (GL_MAX_TEXTURE_SIZE); 0 = unchecked
};

// A file a folder batch takes as a clip, by its extension.
inline bool isVideoPath(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* e : {".mp4", ".mkv", ".mov", ".m4v", ".avi", ".webm", ".ts", ".mts", ".m2ts", ".mpg", ".mpeg", ".ogv",
                        ".flv", ".wmv"})
    if (ext == e) return true;
  return false;
}

// Frames smaller than this on either side run cold (too small for the optical flow).
inline constexpr int kMinFlowSide = 16;

struct VideoJobResult {
  int64_t framesWritten = 0;
  int64_t framesExpected = 0;  // 0 if unknown
  int64_t corruptPackets = 0;
  int64_t sceneCuts = 0;
  bool truncated = false;
  bool interrupted = false;
  double seconds = 0.0;
  // With timings: mean milliseconds per frame of each GPU pass (over the frames after the
  // first two, which include shader compilation, when there are more), and of the other
  // threads' work (decode, flow, encode, over every frame), in order.
  std::vector<std::pair<std::string, double>> meanMs;
  // With timings: the mean share of refine blocks flagged on warm frames (the rest of the
  // warped grid is kept as it is), and the number of warm frames.
  double refinedShare = 0.0;
  int64_t warmFrames = 0;
};

// After each written frame: how far the job is.
struct VideoJobProgress {
  int64_t done = 0;         // frames written
  int64_t total = 0;        // frames expected, 0 if unknown
  double elapsedSeconds = 0.0;
  bool warm = false;        // the last frame was warm-started
};

struct VideoJobCallbacks {
  std::function<void(const std::string&)> warn;           // one line, no newline
  std::function<void(const VideoJobProgress&)> progress;  // called on the GPU thread
  // Makes the encoder for the output (default: a video::VideoWriter at options.output):
  // a program can wrap it or stand in another sink, a test can make one that fails.
  std::function<std::unique_ptr<video::VideoWriter>(const std::string& path, const video::WriterConfig&,
                                                    const video::VideoReader*,
                                                    std::function<void(const std::string&)> warn)>
      makeWriter;
};

// The limits a job checks before it allocates anything for the frames: --max-pixels, the
// GPU's texture size (when options.maxTextureSize is set), --start within the clip.
// Throws video::VideoError naming the input.
void checkVideoJob(const VideoJobOptions& options, const video::VideoInfo& info);

// Runs the job. `reader` is the input, opened once by the caller (so that bad input is
// told before any GPU work, and a pipe is read once) and not yet read; the job seeks it.
// `stop` is polled between frames (SIGINT/SIGTERM set it in the CLI): the frame in hand
// is finished, the encoder flushed and the trailer written, so the output plays.
// Throws video::VideoError or gpu::GlError, or whatever a stage threw, once.
VideoJobResult runVideoJob(const VideoJobOptions& options, const PipelineParams& params, video::VideoReader& reader,
                           const std::atomic<bool>& stop, const VideoJobCallbacks& callbacks = {});

}  // namespace hedcut::job
