#pragma once
// The libav side of a segmented conversion (hedcut plan, run-segment and join;
// docs/segments.md): a clip's frames scanned from its packets, the scene changes between
// tiny thumbnails, a part checked as joinable, a cross-fade between two parts' ends, and
// the parts joined by stream copy with the input's audio by the writer's own policy
// (audio_convert.h). Errors throw VideoError naming the file.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "av.h"

namespace hedcut::video {

struct WriterConfig;

// Opens a container and reads its streams' set-up: 0, or libav's error code.
int openContainer(const std::string& path, InputFormatPtr& fmt);
// Opens a clip and returns its best video stream's index; throws VideoError naming it.
int openVideo(const std::string& path, InputFormatPtr& fmt);

// A clip's frames, from its packets alone (no decoding but for its upright size).
struct ClipScan {
  AVRational timeBase{1, 25}, frameRate{25, 1};
  int64_t startTime = 0;     // the video stream's, in timeBase
  std::vector<int64_t> pts;  // every frame's, in display order
  std::vector<char> key;     // key frame?
  int width = 0, height = 0;  // as the reader gives the frames: upright, square pixels
  double seconds(size_t frame) const {
    // As the reader computes a frame's time (video/reader.cpp), so that a segment's start
    // selects exactly this frame.
    return static_cast<double>(pts[frame]) * av_q2d(timeBase) - static_cast<double>(startTime) * av_q2d(timeBase);
  }
};
ClipScan scanClip(const std::string& path);

// Frame-to-frame change of tiny grey thumbnails over frames [from, to) of the clip
// (decoded from the key frame before `from`): change[i] is between frame from+i-1 and
// from+i (change[0] is 0).
std::vector<double> thumbnailChanges(const std::string& path, const ClipScan& clip, size_t from, size_t to);

// A part joins by stream copy when it opens, holds one video stream of the clip's size
// whose packets are `frames` frames with rising timestamps from 0, decode order = display
// order (written without B-frames), and carries the same codec set-up (extradata) as the
// first part (`extradata`, when given).
struct PartCheck {
  bool ok = false;
  std::string why;  // when not ok
  int64_t frames = 0;
  std::vector<uint8_t> extradata;  // its codec set-up, when it opened
};
PartCheck checkPart(const std::string& path, int64_t frames, int width, int height, const std::vector<uint8_t>* extradata);

// A cross-fade over pts.size() frames from the first frames of `fromPath` to those of
// `toPath`: frame j is (1 - w) from + w to, w = (j + 1) / (frames + 1), so the second
// rises from 1 / (F + 1) to F / (F + 1). Written to `outPath` at timestamps `pts`, with
// the config `configFor(colour)` gives (grey frames when every mixed frame of the first
// is grey, as the parts were encoded from black ink on white).
void writeCrossFade(const std::string& fromPath, const std::string& toPath, const std::vector<int64_t>& pts,
                    const std::function<WriterConfig(bool colour)>& configFor, const std::string& outPath);

// One piece of a joined clip: a file of one video stream, its timestamps shifted by
// `shift` (in the audio source's video time base: where its first frame is in the input).
struct ConcatPiece {
  std::string path;
  int64_t shift = 0;
};
// Joins `pieces` by stream copy into `tmpPath` (the output, shown as `output` in errors;
// its container by `output`'s extension), with `audioSource`'s metadata and audio streams
// from its video's first frame: copied where the container holds their codec, else
// converted to AAC, else left out (each said through `warn`), and none past the last
// frame's end. Returns the video packets written.
int64_t concatenate(const std::vector<ConcatPiece>& pieces, const std::string& audioSource, const std::string& tmpPath,
                    const std::string& output, const std::function<void(const std::string&)>& warn);

}  // namespace hedcut::video
