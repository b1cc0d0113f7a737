// libFuzzer harness: a plan's manifest, read as run-segment and join read it
// (src/segments). Refused with a PathError (naming the manifest and the key) is the
// expected outcome of bad bytes; any other exception, a crash or a sanitizer report is a
// finding, and so is a manifest taken whose segment files leave its folder.
#include <filesystem>

#include "segments/segments.h"
#include "fuzz_common.h"
#include "hedcut/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = hedcut::fuzz::scratchFile(".json");
  if (!hedcut::fuzz::writeFile(path, data, size)) return 0;
  std::vector<std::string> files;
  try {
    files = hedcut::segments::manifestFiles(path);
  } catch (const hedcut::PathError& e) {
    if (e.path() != path) __builtin_trap();  // the error names the manifest
    return 0;
  }
  if (files.empty()) __builtin_trap();  // a manifest of no segments is refused
  for (const std::string& f : files) {
    const std::filesystem::path p(f);
    if (p.is_absolute() || p.has_root_name() || p.has_root_directory()) __builtin_trap();
    for (const auto& part : p.lexically_normal())
      if (part == "..") __builtin_trap();
  }
  return 0;
}
