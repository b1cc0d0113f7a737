// libFuzzer harness: the video-reader path (libav's probing and demuxing of any bytes,
// and our reader around it: stream choice, timestamps, skipped packets, conversion),
// reading up to 8 frames of at most 1 MP. VideoError is the expected outcome for bad
// bytes; anything else escaping, or a sanitizer report, is a finding.
#include "fuzz_common.h"
#include "video/reader.h"

extern "C" {
#include <libavutil/log.h>
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  av_log_set_level(AV_LOG_QUIET);
  const std::string& path = hedcut::fuzz::scratchFile(".bin");
  if (!hedcut::fuzz::writeFile(path, data, size)) return 0;
  try {
    hedcut::video::VideoReader reader(path);
    const auto& info = reader.info();
    if (static_cast<uint64_t>(info.width) * static_cast<uint64_t>(info.height) > 1'000'000) return 0;
    hedcut::video::DecodedFrame f;
    for (int i = 0; i < 8 && reader.read(f); ++i)
      if (f.bgr.cols != info.width || f.bgr.rows != info.height || f.bgr.type() != CV_8UC3) __builtin_trap();
  } catch (const hedcut::video::VideoError&) {
  }
  return 0;
}
