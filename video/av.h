#pragma once
// RAII for the libav objects hedcut uses (unique_ptr with deleters, as Chromium's
// ffmpeg_deleters.h does) and the error type of the video layer.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/avutil.h>
#include <libswscale/swscale.h>
}

#include <opencv2/core.hpp>

#include <memory>
#include <stdexcept>

#include "io/path_error.h"
#include <string>

namespace hedcut::video {

// A libav failure: what() is the reason, path() the file it concerns.
using VideoError = PathError;

// av_err2str for C++ (the macro uses a compound literal).
std::string averr(int code);

// Why libavformat, loaded at its first use (video/avformat_lazy.cpp), cannot be used: a
// line naming the library and the reason; empty when it is loaded.
std::string formatLibraryError();

struct InputFormatDeleter {
  void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct OutputFormatDeleter {
  void operator()(AVFormatContext* c) const {
    if (c && c->pb && !(c->oformat->flags & AVFMT_NOFILE)) avio_closep(&c->pb);
    avformat_free_context(c);
  }
};
struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsDeleter {
  void operator()(SwsContext* s) const { sws_freeContext(s); }
};

using InputFormatPtr = std::unique_ptr<AVFormatContext, InputFormatDeleter>;
using OutputFormatPtr = std::unique_ptr<AVFormatContext, OutputFormatDeleter>;
using CodecContextPtr = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using FramePtr = std::unique_ptr<AVFrame, FrameDeleter>;
using PacketPtr = std::unique_ptr<AVPacket, PacketDeleter>;
using SwsPtr = std::unique_ptr<SwsContext, SwsDeleter>;

FramePtr makeFrame();
PacketPtr makePacket();

// swscale's SIMD paths read and write whole vectors past the end of a row: into a tight
// 3-bytes-a-pixel buffer that overran the heap (a 10 px wide clip crashed). So packed
// 8-bit pixels go in and out of swscale through `scratch`, rows padded to 64 bytes with
// a spare row, kept by the caller from one call to the next.
//
// Converts `frame` (all its rows) with `sws` into `width` x `height` packed pixels of
// `channels` bytes; the result is a view of `scratch`.
cv::Mat scaleToPacked(SwsContext* sws, const AVFrame& frame, int width, int height, int channels, cv::Mat& scratch);

// The flags of every swscale context that converts between hedcut's 8-bit BGR or grey and
// a codec's YUV (the stills' decoder, the video reader and writer): bilinear where the size
// changes, and exact rounding with full chroma: swscale's fast paths read a flat grey of
// 128 written by hedcut's writer back as 123, every grey 4 to 5 levels dark.
constexpr int kSwsFlags = SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT | SWS_FULL_CHR_H_INP;
// The YCbCr matrix (SWS_CS_*) of a stream described as `space`: BT.709's, BT.2020's,
// SMPTE 240M's or FCC's as tagged, BT.601's for the 601 tags; untagged, BT.709's above
// 576 rows and BT.601's up to them, as players guess and as the writer tags its own
// output. One choice for the reader and the writer, so that a colour frame read back
// goes through the matrix it was written with.
int swsMatrix(AVColorSpace space, int height);
// Sets `sws`'s YCbCr side to `matrix` and `range` (1 full, 0 studio, -1 as swscale chose
// for the pixel format: full for the yuvj ones); the other side is kept as it is.
void setSwsYuv(SwsContext* sws, int matrix, int range, bool yuvIsSource);
// Converts packed 8-bit `image` (its rows copied into `scratch` first) with `sws` into
// the planes `dst`.
void scaleFromPacked(SwsContext* sws, const cv::Mat& image, cv::Mat& scratch, uint8_t* const dst[], const int dstStride[]);

}  // namespace hedcut::video
