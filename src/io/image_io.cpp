#include "io/image_io.h"
#include "io/sequence_name.h"
#include "io/temp_name.h"

#include "video/av.h"

extern "C" {
#include <libavutil/dict.h>
#include <libavutil/opt.h>
#include <libavutil/pixdesc.h>
}

#include <opencv2/core.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace hedcut::io {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

namespace {

uint32_t be32(const unsigned char* p) { return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | p[3]; }
uint16_t be16(const unsigned char* p) { return static_cast<uint16_t>((p[0] << 8) | p[1]); }

// Walks the JPEG markers to the first start-of-frame segment.
bool jpegSize(std::ifstream& f, int& w, int& h) {
  f.seekg(2);
  unsigned char m[4];
  while (f.read(reinterpret_cast<char*>(m), 2)) {
    if (m[0] != 0xFF) return false;
    while (m[1] == 0xFF) {  // fill bytes
      if (!f.read(reinterpret_cast<char*>(&m[1]), 1)) return false;
    }
    const unsigned char marker = m[1];
    if (marker == 0xD8 || (marker >= 0xD0 && marker <= 0xD7) || marker == 0x01) continue;
    if (!f.read(reinterpret_cast<char*>(m), 2)) return false;
    const int len = be16(m);
    if (len < 2) return false;
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      unsigned char s[5];
      if (!f.read(reinterpret_cast<char*>(s), 5)) return false;
      h = be16(s + 1);
      w = be16(s + 3);
      return true;
    }
    f.seekg(len - 2, std::ios::cur);
  }
  return false;
}

uint32_t le32(const unsigned char* p) { return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24); }
uint16_t le16(const unsigned char* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }

// TIFF: the first IFD's ImageWidth (256) and ImageLength (257), SHORT or LONG.
bool tiffSize(std::ifstream& f, const unsigned char* head, int& w, int& h) {
  const bool le = head[0] == 'I';
  auto u16 = [&](const unsigned char* p) { return le ? le16(p) : be16(p); };
  auto u32 = [&](const unsigned char* p) { return le ? le32(p) : be32(p); };
  f.seekg(u32(head + 4));
  unsigned char n[2];
  if (!f.read(reinterpret_cast<char*>(n), 2)) return false;
  const int entries = u16(n);
  for (int i = 0; i < entries && i < 4096; ++i) {
    unsigned char e[12];
    if (!f.read(reinterpret_cast<char*>(e), 12)) return false;
    const int tag = u16(e), type = u16(e + 2);
    const uint32_t v = type == 3 ? u16(e + 8) : type == 4 ? u32(e + 8) : 0;
    if (tag == 256) w = static_cast<int>(std::min<uint32_t>(v, 1u << 30));
    if (tag == 257) h = static_cast<int>(std::min<uint32_t>(v, 1u << 30));
  }
  return w > 0 && h > 0;
}

// PNM (P1 to P6): the ASCII width and height after the magic, comments skipped.
bool pnmSize(std::ifstream& f, int& w, int& h) {
  f.seekg(2);
  long v[2] = {0, 0};
  for (long& x : v) {
    int c = f.get();
    while (c != EOF && (std::isspace(c) || c == '#')) {
      if (c == '#')
        while (c != EOF && c != '\n') c = f.get();
      c = f.get();
    }
    if (c == EOF || !std::isdigit(c)) return false;
    while (c != EOF && std::isdigit(c) && x < (1L << 30)) {
      x = x * 10 + (c - '0');
      c = f.get();
    }
  }
  w = static_cast<int>(v[0]);
  h = static_cast<int>(v[1]);
  return true;
}

// A JPEG's end-of-image marker (FF D9) within its last bytes: a truncated file lacks it.
bool jpegHasEnd(const std::string& path) {
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = f.tellg();
  const std::streamoff n = std::min<std::streamoff>(size, 4096);
  std::vector<char> tail(static_cast<size_t>(n));
  f.seekg(size - n);
  if (!f.read(tail.data(), n)) return true;  // unreadable: the decoder will say
  for (std::streamoff i = n - 2; i >= 0; --i)
    if (static_cast<unsigned char>(tail[static_cast<size_t>(i)]) == 0xFF &&
        static_cast<unsigned char>(tail[static_cast<size_t>(i + 1)]) == 0xD9)
      return true;
  return false;
}

// Points file descriptor 2 at /dev/null for its lifetime.
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, 2);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// Magic numbers of image formats hedcut does not read, so that the user is told which of
// the two it is: not an image at all, or an image in another format.
bool otherImageFormat(const unsigned char* head, size_t got, std::ifstream& f) {
  auto starts = [&](const char* magic, size_t n, size_t at = 0) {
    return got >= at + n && std::memcmp(head + at, magic, n) == 0;
  };
  if (starts("GIF87a", 6) || starts("GIF89a", 6) || starts("8BPS", 4) || starts("#?RADIANCE", 10) ||
      starts("#?RGBE", 6) || starts("\x76\x2f\x31\x01", 4) || starts("\x59\xa6\x6a\x95", 4) ||  // EXR, Sun raster
      starts("\x00\x00\x00\x0cjP  ", 8) || starts("\xff\x4f\xff\x51", 4) ||                      // JPEG 2000
      starts("\xff\x0a", 2) || starts("\x00\x00\x00\x0cJXL ", 8) ||                               // JPEG XL
      starts("\x00\x00\x01\x00", 4) || starts("qoif", 4) || starts("ftypheic", 8, 4) ||           // ICO, QOI, HEIF
      starts("ftypavif", 8, 4) || starts("ftypmif1", 8, 4) || starts("SIMPLE  =", 9))             // AVIF, FITS
    return true;
  char dicm[4] = {};  // DICOM: "DICM" after a 128-byte preamble
  f.clear();
  f.seekg(128);
  return f.read(dicm, 4) && std::memcmp(dicm, "DICM", 4) == 0;
}

AVCodecID decoderFor(const ImageHeader& h, const std::vector<uint8_t>& bytes) {
  if (h.format == "png") return AV_CODEC_ID_PNG;
  if (h.format == "jpeg") return AV_CODEC_ID_MJPEG;
  if (h.format == "bmp") return AV_CODEC_ID_BMP;
  if (h.format == "webp") return AV_CODEC_ID_WEBP;
  if (h.format == "tiff") return AV_CODEC_ID_TIFF;
  switch (bytes.size() > 1 ? bytes[1] : 0) {  // PNM: P1/P4 bitmap, P2/P5 grey, P3/P6 colour
    case '1': case '4': return AV_CODEC_ID_PBM;
    case '2': case '5': return AV_CODEC_ID_PGM;
    default: return AV_CODEC_ID_PPM;
  }
}

// A JPEG decoder's frames start mid grey, as libjpeg fills the part of a truncated file
// that is missing (libav's own buffers start zeroed, which is dark green in YCbCr).
int greyFilledBuffer(AVCodecContext* c, AVFrame* frame, int flags) {
  const int r = avcodec_default_get_buffer2(c, frame, flags);
  if (r < 0) return r;
  const AVPixFmtDescriptor* d = av_pix_fmt_desc_get(static_cast<AVPixelFormat>(frame->format));
  if (!d || (d->flags & (AV_PIX_FMT_FLAG_RGB | AV_PIX_FMT_FLAG_PAL | AV_PIX_FMT_FLAG_BE))) return r;
  for (int i = 0; i < 4 && frame->data[i]; ++i) {
    const int rows = i == 1 || i == 2 ? AV_CEIL_RSHIFT(frame->height, d->log2_chroma_h) : frame->height;
    if (frame->linesize[i] > 0) std::memset(frame->data[i], 128, size_t(frame->linesize[i]) * size_t(rows));
  }
  return r;
}

// The full-range pixel formats libav's JPEG decoder still gives, as their plain forms and
// a full-range flag (swscale warns about the deprecated ones).
AVPixelFormat plainFormat(AVPixelFormat f, int& fullRange) {
  fullRange = 1;
  switch (f) {
    case AV_PIX_FMT_YUVJ420P: return AV_PIX_FMT_YUV420P;
    case AV_PIX_FMT_YUVJ422P: return AV_PIX_FMT_YUV422P;
    case AV_PIX_FMT_YUVJ444P: return AV_PIX_FMT_YUV444P;
    case AV_PIX_FMT_YUVJ440P: return AV_PIX_FMT_YUV440P;
    case AV_PIX_FMT_YUVJ411P: return AV_PIX_FMT_YUV411P;
    default: fullRange = 0; return f;
  }
}

// EXIF orientation (tag 0x0112) as the transform that shows the picture upright, as
// OpenCV's imread applied it: 2 mirrored, 3 turned half round, 4 flipped, 5 to 8 with
// rows and columns exchanged.
cv::Mat applyOrientation(const cv::Mat& img, int orientation) {
  cv::Mat out;
  switch (orientation) {
    case 2: cv::flip(img, out, 1); return out;
    case 3: cv::flip(img, out, -1); return out;
    case 4: cv::flip(img, out, 0); return out;
    case 5: cv::transpose(img, out); return out;
    case 6: cv::transpose(img, out); cv::flip(out, out, 1); return out;
    case 7: cv::transpose(img, out); cv::flip(out, out, -1); return out;
    case 8: cv::transpose(img, out); cv::flip(out, out, 0); return out;
    default: return img;
  }
}

// Decodes a still, whose header readImageHeader has read, with libav's decoder for its
// format, to 8-bit BGR (16-bit samples rounded to 8). A picture with alpha is flattened
// onto white, the tone of paper: a transparent pixel's colour is whatever the file left
// there (often black), and was drawn as ink. `flattened`: some pixel was not opaque.
cv::Mat decodeStill(const std::string& path, const ImageHeader& h, std::uint64_t maxPixels, bool& flattened) {
  using namespace hedcut::video;
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  const std::streamoff size = f.tellg();
  if (size <= 0 || size > std::streamoff(INT_MAX - AV_INPUT_BUFFER_PADDING_SIZE))
    throw IoError(path, "cannot decode: file too large");
  std::vector<uint8_t> bytes(size_t(size) + AV_INPUT_BUFFER_PADDING_SIZE, 0);  // libav reads past the end
  f.seekg(0);
  if (!f.read(reinterpret_cast<char*>(bytes.data()), size)) throw IoError(path, "cannot read the file");
  bytes.resize(size_t(size));

  const AVCodecID id = decoderFor(h, bytes);
  const AVCodec* codec = avcodec_find_decoder(id);
  if (!codec) throw IoError(path, std::string("this libav has no ") + avcodec_get_name(id) + " decoder");
  CodecContextPtr ctx(avcodec_alloc_context3(codec));
  if (!ctx) throw std::bad_alloc();
  ctx->thread_count = 1;  // one picture, and the same bytes out every time
  // libav's own limit is a backstop for a header that lies (ours is checked on the header
  // before and on the picture after the decode). It counts the frame's buffer, whose rows
  // are padded to the decoder's alignment, so a picture at our limit would be called
  // corrupt under the same number: it gets room for the padding.
  const std::uint64_t room = maxPixels > (INT64_MAX - (1u << 20)) / 2 ? INT64_MAX : 2 * maxPixels + (1u << 20);
  ctx->max_pixels = static_cast<int64_t>(room);
  if (id == AV_CODEC_ID_MJPEG) ctx->get_buffer2 = greyFilledBuffer;
  int r = avcodec_open2(ctx.get(), codec, nullptr);
  if (r < 0) throw IoError(path, "cannot decode: " + averr(r));
  bytes.resize(size_t(size) + AV_INPUT_BUFFER_PADDING_SIZE, 0);
  PacketPtr pkt = makePacket();
  pkt->data = bytes.data();
  pkt->size = static_cast<int>(size);
  FramePtr frame = makeFrame();
  r = avcodec_send_packet(ctx.get(), pkt.get());
  if (r >= 0) r = avcodec_receive_frame(ctx.get(), frame.get());
  if (r == AVERROR(EAGAIN)) {  // a decoder that holds its picture until the end
    avcodec_send_packet(ctx.get(), nullptr);
    r = avcodec_receive_frame(ctx.get(), frame.get());
  }
  if (r < 0) throw IoError(path, "cannot decode (corrupt or unsupported image): " + averr(r));
  if (frame->width <= 0 || frame->height <= 0) throw IoError(path, "cannot decode: the picture has no pixels");

  int fullRange = 0;
  const AVPixelFormat src = plainFormat(static_cast<AVPixelFormat>(frame->format), fullRange);
  const AVPixFmtDescriptor* desc = av_pix_fmt_desc_get(src);
  const bool alpha = desc && (desc->flags & AV_PIX_FMT_FLAG_ALPHA) != 0;
  flattened = false;
  SwsPtr sws(sws_getContext(frame->width, frame->height, src, frame->width, frame->height,
                            alpha ? AV_PIX_FMT_BGRA : AV_PIX_FMT_BGR24,
                            video::kSwsFlags, nullptr, nullptr, nullptr));
  if (!sws) throw IoError(path, std::string("cannot convert its pixels (") + av_get_pix_fmt_name(src) + ")");
  if (fullRange) {
    const int* coeffs = sws_getCoefficients(SWS_CS_ITU601);  // JFIF: BT.601, full range
    sws_setColorspaceDetails(sws.get(), coeffs, 1, coeffs, 1, 0, 1 << 16, 1 << 16);
  }
  cv::Mat scratch;  // swscale writes past a tight row's end (scaleToPacked, video/av.h)
  cv::Mat img = scaleToPacked(sws.get(), *frame, frame->width, frame->height, alpha ? 4 : 3, scratch).clone();
  if (alpha) img = flattenOntoWhite(img, flattened);

  if (const AVDictionaryEntry* e = av_dict_get(frame->metadata, "Orientation", nullptr, 0))
    img = applyOrientation(img, std::atoi(e->value));
  return img;
}

enum class StillFormat { Png, Jpeg, Tiff };

// Encodes 8-bit grey, BGR or BGRA (not JPEG) as PNG (zlib level 3, each row's filter chosen as libpng
// does: on a hedcut much faster than level 6 for files hardly larger, docs/benchmarks.md),
// JPEG (quantiser 2, about
// libjpeg's quality 95; 4:4:4, so thin coloured lines keep their colour) or TIFF (deflate,
// what print and layout workflows take).
// With dpi > 0 the file says the resolution it prints at (PNG's pHYs, JPEG's JFIF
// density, TIFF's resolution tags, which without it say 72), so that a layout program or
// a print dialogue places a --print-size raster at its size instead of at 72 or 96 dpi.
std::vector<uchar> encodeStill(const std::string& path, const cv::Mat& image, StillFormat format, double dpi) {
  using namespace hedcut::video;
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw IoError(path, "cannot encode image: not 8-bit grey or colour");
  const bool jpeg = format == StillFormat::Jpeg;
  if (jpeg && image.channels() == 4) throw IoError(path, "JPEG holds no transparency (--paper none needs PNG or TIFF)");
  const AVCodecID id = jpeg ? AV_CODEC_ID_MJPEG : format == StillFormat::Tiff ? AV_CODEC_ID_TIFF : AV_CODEC_ID_PNG;
  const AVCodec* codec = avcodec_find_encoder(id);
  if (!codec) throw IoError(path, std::string("this libav has no ") + avcodec_get_name(id) + " encoder");
  const AVPixelFormat in = image.channels() == 1 ? AV_PIX_FMT_GRAY8 : image.channels() == 4 ? AV_PIX_FMT_BGRA : AV_PIX_FMT_BGR24;
  const AVPixelFormat out = jpeg                    ? AV_PIX_FMT_YUVJ444P
                            : image.channels() == 1 ? AV_PIX_FMT_GRAY8
                            : image.channels() == 4 ? AV_PIX_FMT_RGBA
                                                    : AV_PIX_FMT_RGB24;
  CodecContextPtr ctx(avcodec_alloc_context3(codec));
  if (!ctx) throw std::bad_alloc();
  ctx->width = image.cols;
  ctx->height = image.rows;
  ctx->pix_fmt = out;
  ctx->time_base = AVRational{1, 25};
  ctx->thread_count = 1;
  if (jpeg) {
    ctx->flags |= AV_CODEC_FLAG_QSCALE;
    ctx->global_quality = FF_QP2LAMBDA * 2;
    ctx->color_range = AVCOL_RANGE_JPEG;
    ctx->sample_aspect_ratio = AVRational{1, 1};  // which makes the encoder write a JFIF header
  } else if (format == StillFormat::Tiff) {
    av_opt_set(ctx->priv_data, "compression_algo", "deflate", 0);
    if (dpi > 0) av_opt_set_int(ctx->priv_data, "dpi", std::clamp<long>(std::lround(dpi), 1, 65536), 0);
  } else {
    ctx->compression_level = 3;
    av_opt_set(ctx->priv_data, "pred", "mixed", 0);
    if (dpi > 0) av_opt_set_int(ctx->priv_data, "dpm", std::lround(dpi / 0.0254), 0);  // pixels a metre
  }
  int r = avcodec_open2(ctx.get(), codec, nullptr);
  if (r < 0) throw IoError(path, "cannot encode image: " + averr(r));

  FramePtr frame = makeFrame();
  frame->format = out;
  frame->width = image.cols;
  frame->height = image.rows;
  if ((r = av_frame_get_buffer(frame.get(), 0)) < 0) throw IoError(path, "cannot encode image: " + averr(r));
  frame->pts = 0;
  if (jpeg) frame->color_range = AVCOL_RANGE_JPEG;
  SwsPtr sws(sws_getContext(image.cols, image.rows, in, image.cols, image.rows, jpeg ? AV_PIX_FMT_YUV444P : out,
                            SWS_POINT | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
  if (!sws) throw IoError(path, "cannot encode image: no pixel conversion");
  if (jpeg) {
    const int* coeffs = sws_getCoefficients(SWS_CS_ITU601);
    sws_setColorspaceDetails(sws.get(), coeffs, 1, coeffs, 1, 0, 1 << 16, 1 << 16);  // grey in is full range too
  }
  cv::Mat scratch;  // swscale reads past a tight row's end (scaleFromPacked, video/av.h)
  scaleFromPacked(sws.get(), image, scratch, frame->data, frame->linesize);

  std::vector<uchar> bytes;
  PacketPtr pkt = makePacket();
  r = avcodec_send_frame(ctx.get(), frame.get());
  if (r >= 0) r = avcodec_send_frame(ctx.get(), nullptr);
  while (r >= 0) {
    r = avcodec_receive_packet(ctx.get(), pkt.get());
    if (r < 0) break;
    bytes.insert(bytes.end(), pkt->data, pkt->data + pkt->size);
    av_packet_unref(pkt.get());
  }
  if (r != AVERROR_EOF) throw IoError(path, "cannot encode image: " + averr(r));
  if (bytes.empty()) throw IoError(path, "cannot encode image");
  // libav's JPEG encoder writes the JFIF header with the pixels' aspect as its density and
  // no unit: set the unit to inches and both densities (offsets 13 to 17 of the file).
  // (Its PNG encoder has the option, above.)
  static constexpr unsigned char jfif[] = {0xFF, 0xD8, 0xFF, 0xE0, 0, 0, 'J', 'F', 'I', 'F', 0};
  if (jpeg && dpi > 0) {
    if (bytes.size() < 18 || !std::equal(jfif, jfif + 4, bytes.begin()) || !std::equal(jfif + 6, jfif + 11, bytes.begin() + 6))
      throw IoError(path, "cannot encode image: the JPEG encoder wrote no JFIF header to hold the resolution");
    const int d = static_cast<int>(std::clamp<long>(std::lround(dpi), 1, 65535));
    bytes[13] = 1;
    bytes[14] = bytes[16] = static_cast<uchar>(d >> 8);
    bytes[15] = bytes[17] = static_cast<uchar>(d & 0xFF);
  }
  return bytes;
}

}  // namespace

cv::Mat flattenOntoWhite(const cv::Mat& bgra, bool& flattened) {
  CV_Assert(bgra.type() == CV_8UC4);
  cv::Mat bgr(bgra.rows, bgra.cols, CV_8UC3);
  flattened = false;
  for (int y = 0; y < bgra.rows; ++y) {
    const cv::Vec4b* in = bgra.ptr<cv::Vec4b>(y);
    cv::Vec3b* out = bgr.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgra.cols; ++x) {
      const int a = in[x][3];
      flattened = flattened || a < 255;
      for (int c = 0; c < 3; ++c) out[x][c] = static_cast<uchar>((in[x][c] * a + 255 * (255 - a) + 127) / 255);
    }
  }
  return bgr;
}

ImageHeader readImageHeader(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder, not an image");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(path, std::string("cannot open: ") + std::strerror(errno));
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size == 0) throw IoError(path, "empty file (0 bytes)");
  unsigned char head[32] = {};
  f.read(reinterpret_cast<char*>(head), sizeof head);
  const auto got = f.gcount();
  f.clear();
  ImageHeader h;
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
  if (got >= 8 && std::memcmp(head, kPng, 8) == 0) {
    if (got < 24 || std::memcmp(head + 12, "IHDR", 4) != 0) throw IoError(path, "truncated or corrupt PNG header");
    h.format = "png";
    h.width = static_cast<int>(be32(head + 16));
    h.height = static_cast<int>(be32(head + 20));
  } else if (got >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) {
    h.format = "jpeg";
    if (!jpegSize(f, h.width, h.height)) throw IoError(path, "truncated or corrupt JPEG header");
  } else if (got >= 26 && head[0] == 'B' && head[1] == 'M') {
    h.format = "bmp";
    const uint32_t dib = le32(head + 14);
    if (dib == 12) {
      h.width = le16(head + 18);
      h.height = le16(head + 20);
    } else if (dib >= 40) {
      h.width = static_cast<int32_t>(le32(head + 18));
      const int32_t height = static_cast<int32_t>(le32(head + 22));  // negative: top-down rows
      h.height = height == INT32_MIN ? 0 : std::abs(height);
    } else {
      throw IoError(path, "truncated or corrupt BMP header");
    }
  } else if (got >= 30 && std::memcmp(head, "RIFF", 4) == 0 && std::memcmp(head + 8, "WEBP", 4) == 0) {
    h.format = "webp";
    if (std::memcmp(head + 12, "VP8 ", 4) == 0) {
      h.width = le16(head + 26) & 0x3FFF;
      h.height = le16(head + 28) & 0x3FFF;
    } else if (std::memcmp(head + 12, "VP8L", 4) == 0) {
      const uint32_t b = le32(head + 21);
      h.width = static_cast<int>((b & 0x3FFF) + 1);
      h.height = static_cast<int>(((b >> 14) & 0x3FFF) + 1);
    } else if (std::memcmp(head + 12, "VP8X", 4) == 0) {
      h.width = static_cast<int>((head[24] | (head[25] << 8) | (head[26] << 16)) + 1);
      h.height = static_cast<int>((head[27] | (head[28] << 8) | (head[29] << 16)) + 1);
    } else {
      throw IoError(path, "truncated or corrupt WebP header");
    }
  } else if (got >= 8 && ((head[0] == 'I' && head[1] == 'I' && head[2] == 42 && head[3] == 0) ||
                          (head[0] == 'M' && head[1] == 'M' && head[2] == 0 && head[3] == 42))) {
    h.format = "tiff";
    if (!tiffSize(f, head, h.width, h.height)) throw IoError(path, "truncated or corrupt TIFF header");
  } else if (got >= 3 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6' && std::isspace(head[2])) {
    h.format = "pnm";
    if (!pnmSize(f, h.width, h.height)) throw IoError(path, "truncated or corrupt PNM header");
  } else {
    // Only formats whose header we read go to a decoder, so the pixel limit holds before
    // any decoding, and no bytes reach other readers: the fuzzer found that OpenCV, which
    // decoded stills before libav did, handed a file with "DICM" at offset 128 to GDCM,
    // which aborted the process on a damaged one (fuzz/regressions/image/).
    if (!otherImageFormat(head, static_cast<size_t>(got), f)) throw IoError(path, "not an image (unrecognised format)");
    throw IoError(path, "an image format hedcut does not read (it reads PNG, JPEG, BMP, TIFF, WebP and PNM)");
  }
  if (h.width <= 0 || h.height <= 0) throw IoError(path, "image header gives a zero size");
  return h;
}

cv::Mat loadImage(const std::string& path, std::uint64_t maxPixels, const std::function<void(const std::string&)>& warn) {
  const ImageHeader h = readImageHeader(path);
  const std::uint64_t px = std::uint64_t(h.width) * std::uint64_t(h.height);
  if (px > maxPixels)
    throw IoError(path, std::to_string(h.width) + "x" + std::to_string(h.height) + " exceeds the limit of " +
                            std::to_string(maxPixels) + " pixels", "maxPixels");
  cv::Mat img;
  bool flattened = false;
  {
    // libav's decoders log their complaints; the user gets our one line instead.
    QuietStderr quiet;
    img = decodeStill(path, h, maxPixels, flattened);
  }
  if (flattened && warn) warn(path + ": its transparent pixels are drawn as paper (flattened onto white)");
  if (img.empty()) throw IoError(path, "cannot decode (corrupt or unsupported image)");
  if (h.format == "jpeg" && warn && !jpegHasEnd(path))
    warn(path + ": the JPEG ends early (truncated?); its missing part is filled with grey");
  if (std::uint64_t(img.cols) * std::uint64_t(img.rows) > maxPixels)
    throw IoError(path, std::to_string(img.cols) + "x" + std::to_string(img.rows) + " exceeds the limit of " +
                            std::to_string(maxPixels) + " pixels", "maxPixels");
  return img;
}


namespace {

// The still formats hedcut writes, each extension with its encoder: the one list, for the
// check before the work and the encoder after it, stills and a sequence's frames alike.
struct RasterOutput {
  const char* ext;
  StillFormat format;
};
constexpr RasterOutput rasterOutputs[] = {{".png", StillFormat::Png},
                                          {".jpg", StillFormat::Jpeg},
                                          {".jpeg", StillFormat::Jpeg},
                                          {".tif", StillFormat::Tiff},
                                          {".tiff", StillFormat::Tiff}};
// And the vector ones (src/vector/svg.h writes both).
constexpr const char* vectorOutputs[] = {".svg", ".pdf"};

// The entry of a raster output's extension; null for another.
const RasterOutput* rasterOutput(const std::string& ext) {
  for (const RasterOutput& r : rasterOutputs)
    if (ext == r.ext) return &r;
  return nullptr;
}

bool isRasterOutput(const std::string& ext) { return rasterOutput(ext) != nullptr; }

}  // namespace

bool isRasterOutputPath(const std::string& path) { return isRasterOutput(lowerExtension(path)); }

std::vector<std::string> stillOutputTypes() {
  std::vector<std::string> types;
  for (const RasterOutput& r : rasterOutputs) types.emplace_back(r.ext + 1);
  for (const char* e : vectorOutputs) types.emplace_back(e + 1);
  return types;
}

std::string rasterOutputList() {
  std::string list;
  for (const RasterOutput& r : rasterOutputs) list += std::string(list.empty() ? "" : ", ") + r.ext;
  return list;
}

void checkWritable(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (!isRasterOutput(ext) && !isVectorPath(path))
    throw IoError(path, "unsupported output type '" + ext + "' (use " + rasterOutputList() + ", .svg or .pdf)");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder");
  const std::string tmp = temporarySibling(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw IoError(path, std::string("cannot write here: ") + std::strerror(errno));
  ::close(fd);
  std::filesystem::remove(tmp, ec);
}

std::vector<uchar> encodeImage(const std::string& path, const cv::Mat& image, double dpi) {
  const std::string ext = path == "-" ? ".png" : lowerExtension(path);
  const RasterOutput* r = rasterOutput(ext);
  if (!r) throw IoError(path, "unsupported output type '" + ext + "' (use " + rasterOutputList() + ")");
  return encodeStill(path, image, r->format, dpi);
}

void writeImageAtomic(const std::string& path, const cv::Mat& image, double dpi) {
  const std::vector<uchar> bytes = encodeImage(path, image, dpi);
  writeBytesAtomic(path, bytes.data(), bytes.size());
}

void writeBytesAtomic(const std::string& path, const void* data, size_t size) {
  TempFile tmp(path);
  FILE* f = std::fopen(tmp.path().c_str(), "wb");
  if (!f) throw IoError(path, std::string("cannot write: ") + std::strerror(errno));
  const size_t n = std::fwrite(data, 1, size, f);
  const int flushErr = std::fflush(f);
  const int syncErr = ::fsync(fileno(f));
  const int err = errno;
  const int closeErr = std::fclose(f);
  if (n != size || flushErr != 0 || syncErr != 0 || closeErr != 0)
    throw IoError(path, std::string("write failed: ") + std::strerror(err ? err : EIO));
  if (!tmp.commit()) throw IoError(path, std::string("cannot rename into place: ") + std::strerror(errno));
}

bool isStillImagePath(const std::string& path) { return hasStillExtension(path) && !isSequencePattern(path); }

bool isVectorPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return std::any_of(std::begin(vectorOutputs), std::end(vectorOutputs), [&](const char* e) { return ext == e; });
}

bool hasStillExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".webp", ".pgm", ".ppm", ".pnm"})
    if (ext == e) return true;
  return false;
}

cv::Mat toU8(const cv::Mat& f) {
  cv::Mat out;
  f.convertTo(out, CV_8U, 255.0, 0.0);  // saturating, rounds to nearest
  return out;
}

cv::Mat toOutput(const cv::Mat& f, const PipelineParams& params) {
  if (f.type() == CV_32FC3 || params.grayOutput()) return toU8(f);  // the mosaic is colour already
  CV_Assert(f.type() == CV_32FC1);
  const std::array<std::uint8_t, 3>&inkRgb = params.ink, &paperRgb = params.paper;
  if (params.paperNone) {  // the ink's colour everywhere, its cover as the alpha
    cv::Mat out(f.size(), CV_8UC4);
    for (int y = 0; y < f.rows; ++y) {
      const float* v = f.ptr<float>(y);
      cv::Vec4b* o = out.ptr<cv::Vec4b>(y);
      for (int x = 0; x < f.cols; ++x)
        o[x] = cv::Vec4b(inkRgb[2], inkRgb[1], inkRgb[0], cv::saturate_cast<uchar>(255.0f * (1.0f - std::clamp(v[x], 0.0f, 1.0f))));
    }
    return out;
  }
  cv::Mat out(f.size(), CV_8UC3);
  for (int y = 0; y < f.rows; ++y) {
    const float* v = f.ptr<float>(y);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < f.cols; ++x) {
      const float paperShare = std::clamp(v[x], 0.0f, 1.0f);
      for (int c = 0; c < 3; ++c) {  // BGR out of RGB colours
        const float ink = inkRgb[static_cast<size_t>(2 - c)], paper = paperRgb[static_cast<size_t>(2 - c)];
        o[x][c] = cv::saturate_cast<uchar>(ink + (paper - ink) * paperShare);
      }
    }
  }
  return out;
}

}  // namespace hedcut::io
