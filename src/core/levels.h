#pragma once
// Automatic levels (--auto-levels): black and white points and a mid-tone exponent from a
// frame's luminance histogram, for low-key footage (docs/method.md §1).
#include <opencv2/core.hpp>

namespace hedcut::core {

struct Levels {
  float black = 0.0f, white = 1.0f;  // luminance mapped to 0 and to 1
  float exponent = 1.0f;             // then l^exponent
  bool identity() const { return black == 0.0f && white == 1.0f && exponent == 1.0f; }
};

// From an 8-bit BGR picture: the 0.5 % and 99.5 % points of its Rec. 601 luminance (the
// luminance pass's weights), and the exponent that takes the stretched median to 0.45,
// within [0.4, 2.5] (a dark frame's mid-tones are lifted, its shadows kept apart).
Levels autoLevels(const cv::Mat& bgr);
// The share of an 8-bit BGR picture's pixels darker than a quarter of white. Where it is
// over kMostlyDark the hedcut comes out almost all ink, and the programs suggest
// --auto-levels.
double darkShare(const cv::Mat& bgr);
inline constexpr double kMostlyDark = 0.6;

// a + w (b - a), field by field: video smooths the levels over frames with it.
Levels blend(const Levels& a, const Levels& b, float w);

}  // namespace hedcut::core
