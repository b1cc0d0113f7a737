#pragma once
// The audio policy of every file hedcut writes with the input's audio (the conversion's
// writer, and join's remux): a stream whose codec the container holds is copied; one it
// does not is converted to AAC (AacConverter); one neither way fits is left out, said.
extern "C" {
#include <libavformat/avformat.h>
}

#include <memory>
#include <string>

namespace hedcut::video {

enum class AudioPlan { Copy, ToAac, LeaveOut };

// What `container` does with an audio stream of `codec`.
AudioPlan audioPlan(const AVOutputFormat* container, AVCodecID codec);

// One input audio stream decoded, resampled and encoded as AAC into an output stream of
// its own, which the constructor adds to `out` (before its header is written). `path`
// names the output in errors (VideoError).
class AacConverter {
 public:
  AacConverter(AVFormatContext* out, const AVStream& in, const std::string& path);
  ~AacConverter();
  AacConverter(const AacConverter&) = delete;
  AacConverter& operator=(const AacConverter&) = delete;
  int outputIndex() const;
  // One of the input stream's packets (in its time base), whose times count from
  // `originInInput` in the output; a damaged packet is skipped. Encoded packets are
  // written to `out` as they come (interleaved by the muxer).
  void write(const AVPacket& packet, int64_t originInInput);
  // What the decoder, the resampler and the encoder still hold, written.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hedcut::video
