#pragma once
// The temporary name an output is written under before it is renamed into place: a
// hidden sibling, ".NAME.tmp-PID.EXT", keeping the extension last so that encoders and
// muxers that choose their format by extension still see it.
#include <filesystem>
#include <string>

#include <unistd.h>

namespace hedcut::io {

inline std::string temporarySibling(const std::string& path) {
  const std::filesystem::path p(path);
  std::string name = ".";
  name += p.stem().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

}  // namespace hedcut::io
