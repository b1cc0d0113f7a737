#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <fstream>
#include <map>

#include "io/image_io.h"

namespace fs = std::filesystem;
using hedcut::io::IoError;

namespace {
fs::path outDir() {
  fs::path p = fs::path(HEDCUT_TEST_OUT_DIR) / "io";
  fs::create_directories(p);
  return p;
}
void writeBytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}
std::string reasonFor(const std::string& path, std::uint64_t maxPixels = 1u << 30) {
  try {
    hedcut::io::loadImage(path, maxPixels);
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ImageIo, ReadsPngHeaderWithoutDecoding) {
  const auto h = hedcut::io::readImageHeader(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png");
  EXPECT_EQ(h.format, "png");
  EXPECT_EQ(h.width, 451);
  EXPECT_EQ(h.height, 300);
}

TEST(ImageIo, ReadsJpegHeader) {
  cv::Mat img(37, 53, CV_8UC3, cv::Scalar(10, 200, 30));
  const auto p = outDir() / "small.jpg";
  cv::imwrite(p.string(), img);
  const auto h = hedcut::io::readImageHeader(p.string());
  EXPECT_EQ(h.format, "jpeg");
  EXPECT_EQ(h.width, 53);
  EXPECT_EQ(h.height, 37);
}

TEST(ImageIo, BadInputsGiveReasons) {
  const auto d = outDir();
  EXPECT_NE(reasonFor((d / "missing.png").string()).find("no such file"), std::string::npos);
  writeBytes(d / "empty.png", "");
  EXPECT_NE(reasonFor((d / "empty.png").string()).find("empty"), std::string::npos);
  writeBytes(d / "text.png", "this is not an image at all\n");
  EXPECT_NE(reasonFor((d / "text.png").string()).find("not an image"), std::string::npos);
  // A PNG cut after its header: the header reads, the decoding fails.
  std::ifstream in(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", std::ios::binary);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  writeBytes(d / "truncated.png", all.substr(0, 2000));
  EXPECT_NE(reasonFor((d / "truncated.png").string()).find("cannot decode"), std::string::npos);
  // Over the pixel limit: refused from the header.
  EXPECT_NE(reasonFor(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", 1000).find("exceeds the limit"),
            std::string::npos);
}

TEST(ImageIo, AtomicWriteLeavesNoTemporary) {
  const auto d = outDir() / "atomic";
  fs::remove_all(d);
  fs::create_directories(d);
  cv::Mat img(8, 8, CV_8UC1, cv::Scalar(128));
  hedcut::io::writeImageAtomic((d / "a.png").string(), img);
  size_t files = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1u);
  EXPECT_EQ(cv::imread((d / "a.png").string(), cv::IMREAD_GRAYSCALE).at<uchar>(3, 3), 128);
  EXPECT_THROW(hedcut::io::writeImageAtomic((d / "nope" / "a.png").string(), img), IoError);
  EXPECT_THROW(hedcut::io::checkWritable((d / "a.webp").string()), IoError);
}

// Output colours: black on white is exactly the 8-bit gray rendering; other colours mix
// between ink (rendering 0) and paper (1) per channel, in BGR.
TEST(ImageIo, OutputColoursMixInkAndPaper) {
  cv::Mat f(1, 3, CV_32FC1);
  f.at<float>(0, 0) = 0.0f;
  f.at<float>(0, 1) = 0.5f;
  f.at<float>(0, 2) = 1.0f;
  const cv::Mat gray = hedcut::io::toOutput(f, hedcut::PipelineParams{});
  ASSERT_EQ(gray.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(gray, hedcut::io::toU8(f), cv::NORM_INF), 0.0);
  const cv::Mat c = hedcut::io::toOutput(f, hedcut::PipelineParams{.ink = {31, 42, 68}, .paper = {245, 236, 215}});  // navy on cream, RGB
  ASSERT_EQ(c.type(), CV_8UC3);
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(68, 42, 31));     // BGR
  EXPECT_EQ(c.at<cv::Vec3b>(0, 2), cv::Vec3b(215, 236, 245));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), cv::Vec3b(142, 139, 138));  // half way, rounded
  // No paper: the ink's colour everywhere, its cover as the alpha.
  const cv::Mat a = hedcut::io::toOutput(f, hedcut::PipelineParams{.ink = {31, 42, 68}, .paperNone = true});
  ASSERT_EQ(a.type(), CV_8UC4);
  EXPECT_EQ(a.at<cv::Vec4b>(0, 0), cv::Vec4b(68, 42, 31, 255));
  EXPECT_EQ(a.at<cv::Vec4b>(0, 1), cv::Vec4b(68, 42, 31, 128));
  EXPECT_EQ(a.at<cv::Vec4b>(0, 2), cv::Vec4b(68, 42, 31, 0));
  // It encodes as an RGBA PNG that reads back with its alpha, and a JPEG refuses it.
  const std::vector<uchar> png = hedcut::io::encodeImage("t.png", a);
  const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC4);
  EXPECT_EQ(cv::norm(back, a, cv::NORM_INF), 0.0);
  EXPECT_THROW(hedcut::io::encodeImage("t.jpg", a), hedcut::PathError);
}

namespace {
cv::Mat chelsea() { return cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR); }
double maxDiff(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return 1e9;
  cv::Mat d;
  cv::absdiff(a, b, d);
  double mx = 0;
  cv::minMaxLoc(d.reshape(1), nullptr, &mx);
  return mx;
}
double meanGreyDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a.reshape(1), b.reshape(1), d);
  return cv::mean(d)[0];
}
}  // namespace

// Stills decode through libav's image codecs (OpenCV's imgcodecs is the tests' reference
// only): every lossless format gives exactly the pixels OpenCV's readers give.
TEST(ImageIo, LosslessFormatsDecodeExactly) {
  const cv::Mat ref = chelsea();
  ASSERT_FALSE(ref.empty());
  cv::Mat grey, bgra, wide;
  cv::cvtColor(ref, grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(ref, bgra, cv::COLOR_BGR2BGRA);
  const auto d = outDir();
  struct Case {
    const char* name;
    cv::Mat image;
    std::vector<int> opts;
  };
  const Case cases[] = {
      {"lossless.png", ref, {}},           {"grey.png", grey, {}},  {"alpha.png", bgra, {}},
      {"lossless.bmp", ref, {}},           {"lossless.tif", ref, {}},
      {"lossless.webp", ref, {cv::IMWRITE_WEBP_QUALITY, 101}},
      {"colour.ppm", ref, {}},             {"grey.pgm", grey, {}},
      {"ascii.ppm", ref, {cv::IMWRITE_PXM_BINARY, 0}},
  };
  for (const Case& c : cases) {
    const std::string p = (d / c.name).string();
    ASSERT_TRUE(cv::imwrite(p, c.image, c.opts)) << p;
    const cv::Mat got = hedcut::io::loadImage(p, 1u << 30);
    EXPECT_EQ(maxDiff(got, cv::imread(p, cv::IMREAD_COLOR)), 0.0) << c.name;
  }
}

// JPEG: libav's IDCT and chroma upsampling differ from libjpeg's by rounding; the
// luminance, which the pipeline reads, by a few hundredths of a level.
TEST(ImageIo, JpegDecodesCloseToLibjpegAndHonoursExifOrientation) {
  const cv::Mat ref = chelsea();
  const auto p = (outDir() / "photo.jpg").string();
  ASSERT_TRUE(cv::imwrite(p, ref, {cv::IMWRITE_JPEG_QUALITY, 90}));
  const cv::Mat got = hedcut::io::loadImage(p, 1u << 30), lib = cv::imread(p, cv::IMREAD_COLOR);
  ASSERT_EQ(got.size(), lib.size());
  cv::Mat ga, gb;
  cv::cvtColor(got, ga, cv::COLOR_BGR2GRAY);
  cv::cvtColor(lib, gb, cv::COLOR_BGR2GRAY);
  EXPECT_LT(meanGreyDiff(ga, gb), 0.1);
  EXPECT_LT(meanGreyDiff(got, lib), 1.5);

  // The same file with an EXIF block saying "turn 90° clockwise to view" (orientation 6).
  std::ifstream in(p, std::ios::binary);
  const std::string jpg((std::istreambuf_iterator<char>(in)), {});
  const std::string tiff = std::string("II*\0\x08\0\0\0\x01\0\x12\x01\x03\0\x01\0\0\0\x06\0\0\0\0\0\0\0", 26);
  const std::string app1 = std::string("Exif\0\0", 6) + tiff;
  const size_t len = app1.size() + 2;
  const std::string seg = std::string("\xff\xe1", 2) + char(len >> 8) + char(len & 0xff) + app1;
  const auto turned = (outDir() / "turned.jpg").string();
  writeBytes(turned, jpg.substr(0, 2) + seg + jpg.substr(2));
  const cv::Mat upright = hedcut::io::loadImage(turned, 1u << 30);
  cv::Mat expect;
  cv::rotate(got, expect, cv::ROTATE_90_CLOCKWISE);
  EXPECT_EQ(maxDiff(upright, expect), 0.0);
  EXPECT_EQ(upright.size(), cv::imread(turned, cv::IMREAD_COLOR).size());  // as OpenCV turns it

  // Cut in half: it decodes, with a warning, and the missing rows are mid grey as
  // libjpeg fills them (not libav's zeroed buffer, which is dark green).
  const auto cut = (outDir() / "cut.jpg").string();
  writeBytes(cut, jpg.substr(0, jpg.size() / 2));
  std::string warned;
  const cv::Mat half = hedcut::io::loadImage(cut, 1u << 30, [&](const std::string& w) { warned = w; });
  EXPECT_NE(warned.find("ends early"), std::string::npos);
  const cv::Scalar bottom = cv::mean(half.rowRange(half.rows - 20, half.rows));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(bottom[c], 128.0, 2.0);
}

TEST(ImageIo, EncodedStillsRoundTrip) {
  const cv::Mat ref = chelsea();
  cv::Mat grey;
  cv::cvtColor(ref, grey, cv::COLOR_BGR2GRAY);
  for (const cv::Mat& m : {ref, grey}) {
    const auto png = hedcut::io::encodeImage("x.png", m);
    const cv::Mat back = cv::imdecode(png, m.channels() == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    EXPECT_EQ(maxDiff(back, m), 0.0) << m.channels() << " channel(s), PNG";
    EXPECT_EQ(hedcut::io::encodeImage("x.png", m), png) << "the same bytes every time";
    const auto jpg = hedcut::io::encodeImage("x.jpg", m);
    const cv::Mat j = cv::imdecode(jpg, m.channels() == 1 ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
    ASSERT_EQ(j.size(), m.size());
    EXPECT_LT(meanGreyDiff(j, m), 2.0) << m.channels() << " channel(s), JPEG";
  }
  EXPECT_THROW(hedcut::io::encodeImage("x.png", cv::Mat(4, 4, CV_32F)), IoError);
}

// A resolution asked for is in the file: PNG's pHYs (pixels a metre, unit 1), JPEG's JFIF
// density (unit 1, inches); none asked, the pixels' aspect alone (unit 0); the picture
// itself is the same.
TEST(ImageIo, PrintResolutionIsRecorded) {
  const cv::Mat ref = chelsea();
  const auto be32 = [](const std::vector<uchar>& b, size_t i) {
    return (uint32_t{b[i]} << 24) | (uint32_t{b[i + 1]} << 16) | (uint32_t{b[i + 2]} << 8) | b[i + 3];
  };
  const auto phys = [](const std::vector<uchar>& b) {
    const std::string s(b.begin(), b.end());
    return s.find("pHYs");
  };
  const auto plain = hedcut::io::encodeImage("x.png", ref);  // square pixels, no unit
  ASSERT_NE(phys(plain), std::string::npos);
  EXPECT_EQ(plain[phys(plain) + 12], 0);
  const auto png = hedcut::io::encodeImage("x.png", ref, 300.0);
  const size_t at = phys(png);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(be32(png, at - 4), 9u);        // the chunk's length
  EXPECT_EQ(be32(png, at + 4), 11811u);    // 300 dpi = 11811 px/m
  EXPECT_EQ(be32(png, at + 8), 11811u);
  EXPECT_EQ(png[at + 12], 1);              // metres
  EXPECT_EQ(maxDiff(cv::imdecode(png, cv::IMREAD_COLOR), ref), 0.0);
  const auto jpg = hedcut::io::encodeImage("x.jpg", ref, 150.0);
  ASSERT_GT(jpg.size(), 18u);
  EXPECT_EQ(std::string(jpg.begin() + 6, jpg.begin() + 10), "JFIF");
  EXPECT_EQ(jpg[13], 1);  // inches
  EXPECT_EQ(jpg[14] * 256 + jpg[15], 150);
  EXPECT_EQ(jpg[16] * 256 + jpg[17], 150);
  const auto jpgPlain = hedcut::io::encodeImage("x.jpg", ref);
  EXPECT_EQ(jpgPlain[13], 0);
  EXPECT_EQ(cv::norm(cv::imdecode(jpg, cv::IMREAD_COLOR), cv::imdecode(jpgPlain, cv::IMREAD_COLOR), cv::NORM_INF), 0.0);
}

// TIFF, for print: lossless in grey, colour and with transparency, and its resolution
// tags (XResolution, YResolution, ResolutionUnit = inches) say the dpi given.
TEST(ImageIo, TiffIsLosslessAndRecordsItsResolution) {
  const cv::Mat ref = chelsea();
  // A little-endian TIFF's first directory: each entry's tag -> its value (for a RATIONAL,
  // numerator / denominator read at the value's offset).
  const auto tags = [](const std::vector<uchar>& b) {
    const auto u16 = [&](size_t i) { return static_cast<uint32_t>(b[i] | (b[i + 1] << 8)); };
    const auto u32 = [&](size_t i) { return u16(i) | (u16(i + 2) << 16); };
    std::map<uint32_t, double> out;
    if (b.size() < 8 || b[0] != 'I' || b[1] != 'I' || u16(2) != 42) return out;
    const size_t ifd = u32(4);
    for (uint32_t e = 0; e < u16(ifd); ++e) {
      const size_t at = ifd + 2 + 12 * e;
      const uint32_t tag = u16(at), type = u16(at + 2);
      if (type == 5) out[tag] = static_cast<double>(u32(u32(at + 8))) / u32(u32(at + 8) + 4);
      else out[tag] = type == 3 ? u16(at + 8) : u32(at + 8);
    }
    return out;
  };
  const auto tif = hedcut::io::encodeImage("x.tif", ref, 300.0);
  auto t = tags(tif);
  ASSERT_FALSE(t.empty()) << "not a little-endian TIFF";
  EXPECT_DOUBLE_EQ(t[282], 300.0);  // XResolution
  EXPECT_DOUBLE_EQ(t[283], 300.0);  // YResolution
  EXPECT_EQ(t[296], 2.0);           // inches
  EXPECT_EQ(t[256], ref.cols);
  EXPECT_EQ(t[257], ref.rows);
  EXPECT_EQ(maxDiff(cv::imdecode(tif, cv::IMREAD_COLOR), ref), 0.0);
  cv::Mat grey;
  cv::cvtColor(ref, grey, cv::COLOR_BGR2GRAY);
  const auto tifGrey = hedcut::io::encodeImage("x.TIFF", grey);
  EXPECT_EQ(cv::norm(cv::imdecode(tifGrey, cv::IMREAD_UNCHANGED), grey, cv::NORM_INF), 0.0);
  EXPECT_EQ(tags(tifGrey)[277], 1.0);  // SamplesPerPixel: grey stays one channel
  cv::Mat bgra;
  cv::cvtColor(ref, bgra, cv::COLOR_BGR2BGRA);
  for (int x = 0; x < bgra.cols; ++x) bgra.at<cv::Vec4b>(0, x)[3] = 0;
  // Straight (unassociated) alpha, as the pixels are: ExtraSamples 2. OpenCV's reader
  // premultiplies, so the colour is compared where the picture is opaque.
  const auto tifAlpha = hedcut::io::encodeImage("x.tif", bgra);
  EXPECT_EQ(tags(tifAlpha)[338], 2.0);
  const cv::Mat back = cv::imdecode(tifAlpha, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC4);
  cv::Mat alphaBack, alpha;
  cv::extractChannel(back, alphaBack, 3);
  cv::extractChannel(bgra, alpha, 3);
  EXPECT_EQ(cv::norm(alphaBack, alpha, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(back.rowRange(1, back.rows), bgra.rowRange(1, bgra.rows), cv::NORM_INF), 0.0);
  // The file's own reader reads it back too (a TIFF input).
  const auto d = outDir();
  hedcut::io::writeImageAtomic((d / "print.tif").string(), ref, 150.0);
  EXPECT_EQ(maxDiff(hedcut::io::loadImage((d / "print.tif").string(), 40'000'000), ref), 0.0);
}

TEST(ImageIo, OtherImageFormatsAreNamedAsSuch) {
  const auto d = outDir();
  writeBytes(d / "anim.png", std::string("GIF89a\x10\0\x10\0\0\0\0", 13) + std::string(32, '\0'));
  EXPECT_NE(reasonFor((d / "anim.png").string()).find("an image format hedcut does not read"), std::string::npos);
  writeBytes(d / "scan.png", std::string(128, '\0') + "DICM" + std::string(64, '\0'));
  EXPECT_NE(reasonFor((d / "scan.png").string()).find("an image format hedcut does not read"), std::string::npos);
}
