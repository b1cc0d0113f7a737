// libFuzzer harness: the still-image path, header first (our own PNG, JPEG, BMP, WebP,
// TIFF and PNM parsers), then libav's decoder for the format under the pixel limit. Any IoError is the
// expected outcome for bad bytes; anything else escaping, or a sanitizer report, is a
// finding.
#include "fuzz_common.h"
#include "io/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = hedcut::fuzz::scratchFile(".img");
  if (!hedcut::fuzz::writeFile(path, data, size)) return 0;
  try {
    // 1 MP: the decode of a huge declared size is what --max-pixels exists to stop.
    const cv::Mat img = hedcut::io::loadImage(path, 1'000'000, [](const std::string&) {});
    if (img.empty() || img.type() != CV_8UC3) __builtin_trap();  // loadImage promises 8-bit BGR
  } catch (const hedcut::io::IoError&) {
  }
  return 0;
}
