// libavformat, loaded at its first use instead of at start-up.
//
// Linked, libavformat and the three dozen libraries it brings (TLS, network protocols,
// disc and stream readers) are loaded and relocated before main runs, a cost every start
// pays (docs/benchmarks.md, "Where a still's start-up goes"), and a still, decoded and
// encoded by libavcodec alone, never calls it. So hedcut does
// not link it: these definitions of the few functions video/ calls open the library the
// headers belong to on the first call and forward to it. Nothing else changes: the
// types, the calls and their results are libavformat's own. Where the library cannot be
// loaded each call fails as libavformat's calls do (an error code, a null pointer), and
// the reader and writer name the reason (formatLibraryError, video/av.h).
extern "C" {
#include <libavformat/avformat.h>
#include <libavformat/avio.h>
#include <libavutil/macros.h>
}

#include <dlfcn.h>

#include <cerrno>
#include <cstdlib>
#include <string>

#include "video/av.h"

namespace {

// The soname of the headers compiled against, so that the layout of every struct agrees;
// HEDCUT_AVFORMAT_LIBRARY names another file (the tests use it for the error path).
constexpr const char* kLibrary = "libavformat.so." AV_STRINGIFY(LIBAVFORMAT_VERSION_MAJOR);

struct Library {
  std::string name;
  void* handle = nullptr;
  std::string error;  // why it could not be loaded; empty once loaded
};

const Library& library() {
  static const Library lib = [] {
    Library l;
    const char* env = std::getenv("HEDCUT_AVFORMAT_LIBRARY");
    l.name = env && *env ? env : kLibrary;
    l.handle = dlopen(l.name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!l.handle) {
      const char* why = dlerror();
      l.error = "cannot load " + l.name + (why ? std::string(": ") + why : std::string());
    }
    return l;
  }();
  return lib;
}

template <typename F>
F* resolve(const char* name) {
  const Library& lib = library();
  return lib.handle ? reinterpret_cast<F*>(dlsym(lib.handle, name)) : nullptr;
}

}  // namespace

namespace hedcut::video {
std::string formatLibraryError() {
  const Library& lib = library();
  if (!lib.error.empty()) return lib.error;
  // The entry points of reading and of writing, so that a library that is not
  // libavformat is told as such rather than by a failing call.
  for (const char* f : {"avformat_open_input", "avformat_alloc_output_context2", "av_read_frame", "av_write_trailer"})
    if (!dlsym(lib.handle, f)) return lib.name + " has no " + f;
  return {};
}
}  // namespace hedcut::video

// One forwarding definition: the real function looked up once, on the first call.
#define HEDCUT_FORWARD(ret, name, params, args, fail) \
  extern "C" ret name params {                        \
    static decltype(&name) const real = resolve<decltype(name)>(#name); \
    if (!real) return fail;                           \
    return real args;                                 \
  }

HEDCUT_FORWARD(int, avformat_open_input, (AVFormatContext * *ps, const char* url, const AVInputFormat* fmt, AVDictionary** options),
               (ps, url, fmt, options), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, avformat_find_stream_info, (AVFormatContext * ic, AVDictionary** options), (ic, options), AVERROR(ENOSYS))
HEDCUT_FORWARD(void, avformat_close_input, (AVFormatContext * *s), (s), void())
HEDCUT_FORWARD(int, av_find_best_stream,
               (AVFormatContext * ic, enum AVMediaType type, int wanted, int related, const AVCodec** decoder, int flags),
               (ic, type, wanted, related, decoder, flags), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, av_read_frame, (AVFormatContext * s, AVPacket* pkt), (s, pkt), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, av_seek_frame, (AVFormatContext * s, int stream, int64_t timestamp, int flags),
               (s, stream, timestamp, flags), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, avformat_alloc_output_context2,
               (AVFormatContext * *ctx, const AVOutputFormat* oformat, const char* format, const char* filename),
               (ctx, oformat, format, filename), AVERROR(ENOSYS))
HEDCUT_FORWARD(AVStream*, avformat_new_stream, (AVFormatContext * s, const AVCodec* c), (s, c), nullptr)
HEDCUT_FORWARD(int, avformat_query_codec, (const AVOutputFormat* ofmt, enum AVCodecID id, int compliance),
               (ofmt, id, compliance), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, avformat_write_header, (AVFormatContext * s, AVDictionary** options), (s, options), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, av_interleaved_write_frame, (AVFormatContext * s, AVPacket* pkt), (s, pkt), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, av_write_trailer, (AVFormatContext * s), (s), AVERROR(ENOSYS))
HEDCUT_FORWARD(void, avformat_free_context, (AVFormatContext * s), (s), void())
HEDCUT_FORWARD(AVFormatContext*, avformat_alloc_context, (void), (), nullptr)
HEDCUT_FORWARD(AVIOContext*, avio_alloc_context,
               (unsigned char* buffer, int size, int write, void* opaque, int (*read)(void*, uint8_t*, int),
                int (*writePacket)(void*, uint8_t*, int), int64_t (*seek)(void*, int64_t, int)),
               (buffer, size, write, opaque, read, writePacket, seek), nullptr)
HEDCUT_FORWARD(void, avio_context_free, (AVIOContext * *s), (s), void())
HEDCUT_FORWARD(int, avio_open, (AVIOContext * *s, const char* url, int flags), (s, url, flags), AVERROR(ENOSYS))
HEDCUT_FORWARD(int, avio_closep, (AVIOContext * *s), (s), AVERROR(ENOSYS))
HEDCUT_FORWARD(void, avio_flush, (AVIOContext * s), (s), void())
HEDCUT_FORWARD(int, avio_feof, (AVIOContext * s), (s), AVERROR(ENOSYS))
HEDCUT_FORWARD(AVRational, av_guess_frame_rate, (AVFormatContext * ctx, AVStream* stream, AVFrame* frame),
               (ctx, stream, frame), (AVRational{0, 1}))
HEDCUT_FORWARD(uint8_t*, av_stream_get_side_data, (const AVStream* stream, enum AVPacketSideDataType type, size_t* size),
               (stream, type, size), nullptr)
HEDCUT_FORWARD(uint8_t*, av_stream_new_side_data, (AVStream * stream, enum AVPacketSideDataType type, size_t size),
               (stream, type, size), nullptr)
