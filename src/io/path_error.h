#pragma once
// The error type of everything that reads or writes a user's file (images in src/io,
// clips in video/): what() is the reason, path() the file, so the program can print
// "hedcut: error: <file>: <reason>".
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

}  // namespace hedcut
