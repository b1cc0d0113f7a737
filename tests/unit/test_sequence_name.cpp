// The one parser of image-sequence names (src/io/sequence_name.h).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/image_io.h"
#include "io/sequence_name.h"

using namespace hedcut::io;

TEST(SequenceName, OnlyOneFrameNumberInAnImagesNameIsAPattern) {
  for (const char* yes : {"frames/%04d.png", "%d.jpg", "x%05d.svg", "out/f%02d.pdf", "a%%b%03d.png"})
    EXPECT_TRUE(isSequencePattern(yes)) << yes;
  for (const char* no : {"50%done.mp4", "%03d.mkv", "50% off.png", "a%%d.png", "%d_%d.png", "%4d.png", "100%.png",
                         "plain.png", "%0d.png"})
    EXPECT_FALSE(isSequencePattern(no)) << no;
}

TEST(SequenceName, FrameNamesAndLiteralPercents) {
  EXPECT_EQ(sequenceFrame("f/%04d.png", 7), "f/0007.png");
  EXPECT_EQ(sequenceFrame("f/%d.png", 12), "f/12.png");
  EXPECT_EQ(sequenceFrame("a%%b%03d.png", 2), "a%b002.png");
  EXPECT_EQ(sequenceFrame("50% off.png", 1), "50% off.png");
  EXPECT_EQ(sequenceFrame("50%done.mp4", 1), "50%done.mp4");
}

TEST(SequenceName, StillsAreNamedByTheSameRule) {
  EXPECT_TRUE(isStillImagePath("50% off.png"));
  EXPECT_FALSE(isStillImagePath("frames/%04d.png"));
  EXPECT_TRUE(isStillImagePath("100%.png"));
}

TEST(SequenceName, ExistingFramesAreThoseThePatternNames) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "sequence-name";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* f : {"0001.png", "0003.png", "07.png", "x.png", "00012.png", "0010.jpg"}) std::ofstream(dir / f) << "x";
  const auto frames = existingFrames((dir / "%04d.png").string());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].first, 1);
  EXPECT_EQ(frames[1].first, 3);
  EXPECT_EQ(frames[1].second, (dir / "0003.png").string());
  EXPECT_TRUE(existingFrames((dir / "plain.png").string()).empty());
}
