#include "motion/contrib_flow.h"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

namespace hedcut::motion {
namespace {

using CalcFn = int (*)(int, const cv::Mat*, const cv::Mat*, cv::Mat*, char*, size_t);
constexpr const char* kModule = "libhedcut-optflow.so";

struct Loaded {
  CalcFn calc = nullptr;
  std::string why;
};

// Beside the program (the build tree: build/hedcut), one folder up (build/tests/...), where
// an install puts it (PREFIX/bin/hedcut and PREFIX/HEDCUT_MODULE_DIR), then the loader's own
// search path.
std::vector<std::string> candidates() {
  std::vector<std::string> out;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path dir = exe.parent_path();
    for (const auto& p : {dir / kModule, dir.parent_path() / kModule, dir.parent_path() / HEDCUT_MODULE_DIR / kModule})
      out.push_back(p.string());
  }
  out.emplace_back(kModule);
  return out;
}

const Loaded& module() {
  static Loaded loaded;
  static std::once_flag once;
  std::call_once(once, [] {
    std::string errors;
    for (const std::string& path : candidates()) {
      if (path.find('/') != std::string::npos && !std::filesystem::exists(path)) continue;
      void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!h) {
        errors += std::string(errors.empty() ? "" : "; ") + dlerror();
        continue;
      }
      loaded.calc = reinterpret_cast<CalcFn>(dlsym(h, "hedcut_optflow_calc"));
      if (loaded.calc) return;
      errors += std::string(errors.empty() ? "" : "; ") + path + " has no hedcut_optflow_calc";
    }
    loaded.why = std::string(kModule) + " could not be loaded (it is built where OpenCV's contrib optflow module, " +
                 "Debian's libopencv-contrib-dev, is installed)" + (errors.empty() ? "" : ": " + errors);
  });
  return loaded;
}

}  // namespace

bool contribFlowAvailable(std::string* why) {
  const Loaded& m = module();
  if (why) *why = m.why;
  return m.calc != nullptr;
}

void contribFlow(ContribFlow method, const cv::Mat& from, const cv::Mat& to, cv::Mat& flow) {
  const Loaded& m = module();
  if (!m.calc) throw ContribFlowError(m.why);
  char why[512] = {0};
  if (m.calc(static_cast<int>(method), &from, &to, &flow, why, sizeof why) != 0)
    throw ContribFlowError(std::string(method == ContribFlow::DeepFlow ? "DeepFlow" : "TV-L1") + ": " + why);
}

}  // namespace hedcut::motion
