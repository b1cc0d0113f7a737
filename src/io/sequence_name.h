#pragma once
// Image-sequence names (frames/%04d.png): the one parser that decides what is one, for
// the command line, the libav reader and writer, and the batch. A sequence pattern is a
// name with an image's or a vector's extension holding exactly one %d or %0Nd (N
// digits); %% is a literal %, and so is any other %. So "50% off.png" is a still, and
// "50%done.mp4" a clip: a container is never a sequence.
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace hedcut::io {

bool isSequencePattern(const std::string& name);

// Frame n's file name under `pattern` (its %% become %); `pattern` itself if it is not one.
std::string sequenceFrame(const std::string& pattern, long long n);

// The files that exist under `pattern`, as (frame number, path), in number order: what a
// sequence written there would replace. Empty for a name that is not a pattern.
std::vector<std::pair<long long, std::string>> existingFrames(const std::string& pattern);

// The file writing `output` would replace: the output itself, or for a sequence its first
// frame's name or else the first frame already under its pattern (a sequence replaces every
// frame there); empty when there is none.
std::string existingOutput(const std::string& output);

// A sequence's folder (frames/ of frames/%04d.png), made if it is missing, as a batch's
// output folder is: before the output's lock, which lies beside it. Nothing for another
// name; error() says why it cannot be made. A run that fails before its first frame (a
// missing input, a refused option) must not leave folders behind that it made, so the
// destructor removes those that are still empty, innermost first; one that holds frames,
// or that was there before, stays.
class SequenceFolder {
 public:
  explicit SequenceFolder(const std::string& output);
  ~SequenceFolder();
  SequenceFolder(const SequenceFolder&) = delete;
  SequenceFolder& operator=(const SequenceFolder&) = delete;
  const std::error_code& error() const { return error_; }

 private:
  std::vector<std::filesystem::path> made_;  // outermost first
  std::error_code error_;
};

// The files of `dir` named prefix + digits + suffix, with 1 to maxDigits digits, as (the
// digits, the file's path): the frames under a pattern, and the temporaries of an output
// (io/temp_name.h), are both named so.
std::vector<std::pair<std::string, std::filesystem::path>> numberedFiles(const std::filesystem::path& dir,
                                                                         const std::string& prefix,
                                                                         const std::string& suffix, size_t maxDigits);

}  // namespace hedcut::io
