#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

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
  EXPECT_THROW(hedcut::io::checkWritable((d / "a.tiff").string()), IoError);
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
}
