#pragma once
// The video frame loop: decode -> optical flow -> GPU pipeline -> encode, overlapped on
// three threads through bounded queues. The GPU pipeline runs on the calling thread,
// which must hold the GL context.
//
// A segment (start, count) with warm-up frames before it can run on its own: the
// warm-up frames are decoded and stylised to prime the grid but not written.
#include <atomic>
#include <cctype>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"

namespace hedcut::video {
class VideoReader;
struct VideoInfo;
}

namespace hedcut::app {

struct VideoJobOptions {
  std::string input, output;
  double startSeconds = 0.0;   // --start
  int64_t maxFrames = -1;      // --frames; -1 = all
  int warmupFrames = 0;        // decoded and stylised before the start, not written
  bool cold = false;           // --cold: every frame independent
  int crf = 18;
  std::string preset = "fast";
  bool quiet = false;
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

// Runs the job. `stop` is polled between frames (SIGINT/SIGTERM set it): the frame in
// hand is finished, the encoder flushed and the trailer written, so the output plays.
// Throws video::VideoError or gpu::GlError; warnings go to `warn`.
// The limits a job checks before it allocates anything for the frames: --max-pixels, the
// GPU's texture size (when options.maxTextureSize is set), --start within the clip.
// Throws video::VideoError naming the input.
void checkVideoJob(const VideoJobOptions& options, const video::VideoInfo& info);

// `reader` is the input, opened once by the caller (so that bad input is told before any
// GPU work, and a pipe is read once) and not yet read; the job seeks it.
VideoJobResult runVideoJob(const VideoJobOptions& options, const PipelineParams& params, video::VideoReader& reader,
                           const std::atomic<bool>& stop, const std::function<void(const std::string&)>& warn);

}  // namespace hedcut::app
