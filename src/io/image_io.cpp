#include "io/image_io.h"
#include "io/temp_name.h"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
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

}  // namespace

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
    // Only formats whose header we read go to OpenCV, so the pixel limit holds before any
    // decoding, and no bytes reach its other readers: the fuzzer found that OpenCV hands a
    // file with "DICM" at offset 128 to GDCM, which aborts the process on a damaged one
    // (fuzz/regressions/image/).
    if (!cv::haveImageReader(path)) throw IoError(path, "not an image (unrecognised format)");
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
                            std::to_string(maxPixels) + " pixels (--max-pixels)");
  cv::Mat img;
  {
    // libpng and libjpeg print their own complaints on stderr before OpenCV returns an
    // empty image; the user gets our one line instead.
    QuietStderr quiet;
    try {
      img = cv::imread(path, cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
      throw IoError(path, "cannot decode: " + std::string(e.err));
    }
  }
  if (img.empty()) throw IoError(path, "cannot decode (corrupt or unsupported image)");
  if (h.format == "jpeg" && warn && !jpegHasEnd(path))
    warn(path + ": the JPEG ends early (truncated?); its missing part is filled with grey");
  if (std::uint64_t(img.cols) * std::uint64_t(img.rows) > maxPixels)
    throw IoError(path, std::to_string(img.cols) + "x" + std::to_string(img.rows) + " exceeds the limit of " +
                            std::to_string(maxPixels) + " pixels (--max-pixels)");
  return img;
}


void checkWritable(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".jpg" && ext != ".jpeg" && ext != ".svg" && ext != ".pdf")
    throw IoError(path, "unsupported output type '" + ext + "' (use .png, .jpg, .jpeg, .svg or .pdf)");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a folder");
  const std::string tmp = temporarySibling(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) throw IoError(path, std::string("cannot write here: ") + std::strerror(errno));
  ::close(fd);
  std::filesystem::remove(tmp, ec);
}

std::vector<uchar> encodeImage(const std::string& path, const cv::Mat& image) {
  const std::string ext = path == "-" ? ".png" : lowerExtension(path);
  std::vector<uchar> bytes;
  std::vector<int> opts;
  if (ext == ".jpg" || ext == ".jpeg") opts = {cv::IMWRITE_JPEG_QUALITY, 95};
  else if (ext == ".png") opts = {cv::IMWRITE_PNG_COMPRESSION, 6};
  else throw IoError(path, "unsupported output type '" + ext + "' (use .png, .jpg or .jpeg)");
  try {
    if (!cv::imencode(ext, image, bytes, opts)) throw IoError(path, "cannot encode image");
  } catch (const cv::Exception& e) {
    throw IoError(path, "cannot encode image: " + std::string(e.err));
  }
  return bytes;
}

void writeImageAtomic(const std::string& path, const cv::Mat& image) {
  const std::vector<uchar> bytes = encodeImage(path, image);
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

bool isStillImagePath(const std::string& path) {
  if (path.find('%') != std::string::npos) return false;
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
