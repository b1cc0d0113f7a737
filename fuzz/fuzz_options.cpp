// libFuzzer harness: the command line, parsed by the same options the program has
// (app/run_options.h). The bytes are split at NUL into up to 24 arguments. A parse
// error is the expected outcome; a parse that succeeds must leave every value in its
// documented range, every float finite (NaN passes range checks unless refused).
#include <cmath>

#include "app/run_options.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> args = hedcut::fuzz::commandLine(data, size);
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  hedcut::app::RunOptions o;
  CLI::App app{"fuzz", "hedcut"};
  hedcut::app::addRunOptions(app, o);
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::Error&) {
    return 0;  // a usage error (or --help / --version): what bad arguments should give
  }
  const auto& p = o.params;
  if (!(p.tone.gamma > 0.0f) || !std::isfinite(p.tone.gamma)) __builtin_trap();
  for (float v : {p.tone.contrast, p.sMaxRelative, p.lineScale, p.delta, p.toneSigma, p.fdog.tau, p.styleHysteresis, p.fdog.hysteresis,
                  p.fieldBlend, p.refineThreshold})
    if (!std::isfinite(v) || v < 0.0f) __builtin_trap();
  // s_max: unset (-1, the relative form applies) or a finite absolute size.
  if (!std::isfinite(p.sMax) || (p.sMax < 0.0f && p.sMax != -1.0f) || !(p.effectiveSMax() >= 0.0f)) __builtin_trap();
  if (o.dotsAcross < 0 || o.dotsAcross == 1) __builtin_trap();
  if (!std::isfinite(o.video.startSeconds) || o.video.startSeconds < 0.0) __builtin_trap();
  if (p.spacing < 2 || p.spacing > 64 || p.iterations < 0 || p.iterations > 100 || p.isophoteLevels < 0 ||
      p.isophoteLevels > 4 || o.video.crf < 0 || o.video.crf > 51 || o.video.maxFrames == 0 || o.maxPixels == 0)
    __builtin_trap();
  return 0;
}
