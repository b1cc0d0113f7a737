#pragma once
// The errors hedcut's public API throws (all std::runtime_error).
//  - PathError: a user's file could not be read or written; what() is the reason and
//    path() the file, so that a program can print "<file>: <reason>".
//  - GpuUnavailable: no GPU context could be made (no EGL, no OpenGL 4.5), or a GL call
//    failed.
#include <stdexcept>
#include <string>

namespace hedcut {

class PathError : public std::runtime_error {
 public:
  PathError(std::string path, const std::string& reason) : std::runtime_error(reason), path_(std::move(path)) {}
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class GpuUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hedcut
