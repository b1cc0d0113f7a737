#pragma once
// A long clip over many machines (docs/segments.md) as a library: plan() cuts a clip into
// segments at scene cuts or key frames and writes a manifest, a Slurm job-array script and
// the GNU parallel command; segmentJob() gives the video job that makes one segment's part
// (its warm-up frames first, unwritten), and finishSegment() stamps it; join() checks every
// part and joins them by stream copy, with the cross-fades encoded as the parts are and
// the input's audio taken once, by the writer's own audio policy. The programs bind their
// options to these (src/app/segments.cpp): nothing here parses a command line.
//
// Every error is a hedcut::PathError (or video::VideoError) naming the file, or the
// manifest and the key at fault.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hedcut/video.h"

namespace hedcut::segments {

struct Segment {
  int64_t startFrame = 0, frames = 0;
  int warmup = 0;
  std::string cut;   // what the cut before it is: "start", "scene cut", "key frame", "frame"
  std::string part;  // relative to the manifest's folder
  // The cross-fade into this segment: its first fadeIn frames go to `head` (lossless), the
  // part holds the rest; `tail` frames past its end go to `tailFile` for the next fade.
  int fadeIn = 0, tail = 0;
  std::string head, tailFile;
  int64_t startPts = 0, bodyStartPts = 0;  // from the clip's first frame, input time base
  double startSeconds = 0.0;
  int64_t bodyFrames() const { return frames - fadeIn; }
};

struct Manifest {
  std::filesystem::path path;  // of the manifest file
  std::string input;
  int64_t inputBytes = 0;
  int64_t frames = 0;
  int width = 0, height = 0;
  int crf = 18;
  std::string preset, inputSha256;  // inputSha256 empty: not recorded
  std::vector<std::string> args;    // the plan's conversion options, as the main command takes them
  std::vector<Segment> segments;
  std::filesystem::path folder() const { return path.parent_path(); }
  std::filesystem::path partPath(size_t i) const { return folder() / segments[i].part; }
  std::filesystem::path headPath(size_t i) const { return folder() / segments[i].head; }
  std::filesystem::path tailPath(size_t i) const { return folder() / segments[i].tailFile; }
};

// Reads a manifest: throws PathError naming the manifest and the key at fault
// ("segments[3].part"); every file it names lies inside its folder.
Manifest loadManifest(const std::string& path);
// Every file a manifest names for its segments (parts, heads, tails), relative to its
// folder (the manifest fuzzer's entry).
std::vector<std::string> manifestFiles(const std::string& path);

// --- plan -----------------------------------------------------------------------------------

struct PlanOptions {
  std::string input;
  std::string folder;           // empty: INPUT.segments
  int segments = 0;             // how many; or, when 0,
  double segmentSeconds = 0.0;  // segments of about this length
  int warmup = 16;              // frames before each segment stylised, not written (none at a scene cut)
  int fade = 16;                // cross-fade frames at a cut within a shot (0: a hard cut)
  int crf = 18;
  std::string preset = "fast";  // libx264's
  std::string program;          // the hedcut the scripts run (empty: this process's own)
  std::vector<std::string> args;  // conversion options (the caller has checked them)
};

struct PlanResult {
  std::string input, manifest, sbatch, parallel;
  int64_t frames = 0;
  size_t segments = 0;
  int sceneCuts = 0, keyFrames = 0;  // cuts placed at each; the rest at frames
};

// Refuses, with a PathError naming it, an option among the conversion's that the plan
// sets for each segment itself (-o, --start, --frames, --warmup, --crf, --x264-preset).
void checkConversionArgs(const std::vector<std::string>& args);

PlanResult plan(const PlanOptions& options);

// --- one segment ----------------------------------------------------------------------------

// A segment's file checked: joinable, and for its part, made with its manifest's options.
struct FileCheck {
  std::filesystem::path file;
  bool ok = false;
  bool stale = false;  // whole, but made from other options than the manifest's
  std::string why;     // when not ok
  std::vector<uint8_t> extradata;  // the part's codec set-up (join checks every part against the first)
};
// Segment i's files: the part, and the head and tail files of its fades. extradata, when
// given: the codec set-up every part must share.
std::vector<FileCheck> checkSegment(const Manifest& m, size_t i, const std::vector<uint8_t>* extradata = nullptr);
bool whole(const std::vector<FileCheck>& files);

// The manifest's input is there, and of the size planned; else PathError naming it.
void checkInput(const Manifest& m);
// The video job that makes segment i's part, on the conversion's options `conversion`
// (the manifest's args as the caller parsed them): its input, part, start, frames,
// warm-up, encoder and fade files set. Checks that the input is the plan's, takes away the
// part's old stamp (a run that fails leaves no part that claims the options) and makes its
// folder. Throws PathError.
job::VideoJobOptions segmentJob(const Manifest& m, size_t i, const job::VideoJobOptions& conversion);
// After the job: stamps the part with the manifest's options, and checks every file it
// wrote. Throws PathError naming a file that is not whole.
void finishSegment(const Manifest& m, size_t i);

// --- join -----------------------------------------------------------------------------------

// The segments whose files are not whole, each file's fault told to `report`.
std::vector<size_t> brokenSegments(const Manifest& m, const std::function<void(size_t, const FileCheck&)>& report);
// "0,3,5-7": a Slurm --array list of the segment indices.
std::string arrayList(const std::vector<size_t>& indices);
// Joins every part into `output` (.mp4, .mkv, .mov; written to a temporary name and
// renamed when whole); returns the frames joined. Call when brokenSegments is empty.
int64_t join(const Manifest& m, const std::string& output, bool overwrite,
             const std::function<void(const std::string&)>& warn);

}  // namespace hedcut::segments
