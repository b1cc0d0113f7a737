#pragma once
// Shared by the libFuzzer harnesses: the bytes under test as a file (the image and
// video paths read files, as the program does), and a main() for builds without
// libFuzzer that runs the harness once on each file given, so that the regression inputs
// run in the ordinary test suite (tests/CMakeLists.txt, FuzzRegressions).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace hedcut::fuzz {

// One file per process, rewritten for each input, removed at exit.
inline const std::string& scratchFile(const char* suffix) {
  static const std::string path = [&] {
    std::string p = "/tmp/hedcut-fuzz-" + std::to_string(::getpid()) + suffix;
    return p;
  }();
  static const struct Remover {
    ~Remover() { std::remove(path.c_str()); }
  } remover;
  return path;
}

inline bool writeFile(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

// The bytes as a command line: "hedcut", then the bytes split at NUL into up to 24
// arguments (the option harnesses').
inline std::vector<std::string> commandLine(const uint8_t* data, size_t size) {
  std::vector<std::string> args{"hedcut"};
  std::string cur;
  for (size_t i = 0; i < size && args.size() < 25; ++i) {
    if (data[i] == 0) {
      args.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(static_cast<char>(data[i]));
    }
  }
  if (!cur.empty() && args.size() < 25) args.push_back(cur);
  return args;
}

}  // namespace hedcut::fuzz

#ifdef HEDCUT_FUZZ_STANDALONE
int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::ifstream f(argv[i], std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "running %s (%zu bytes)\n", argv[i], bytes.size());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  return 0;
}
#endif
