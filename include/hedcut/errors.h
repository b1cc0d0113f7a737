#pragma once
// The errors hedcut's public API throws (all std::runtime_error).
//  - PathError: a user's file could not be read or written, or was refused by a limit;
//    what() is the reason and path() the file, so that a program can print
//    "<file>: <reason>". field(), when not empty, names the option member whose value
//    refused it (VideoJobOptions::startSeconds as "startSeconds", maxPixels), in the
//    library's terms: a program tells its own name for it.
//  - GpuUnavailable: no GPU context could be made (no EGL, no OpenGL 4.5), or a GL call
//    failed.
#include <stdexcept>
#include <string>

namespace hedcut {

class PathError : public std::runtime_error {
 public:
  PathError(std::string path, const std::string& reason, std::string field = {})
      : std::runtime_error(reason), path_(std::move(path)), field_(std::move(field)) {}
  const std::string& path() const { return path_; }
  const std::string& field() const { return field_; }

 private:
  std::string path_, field_;
};

class GpuUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hedcut
