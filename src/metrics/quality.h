#pragma once
// Quality metrics for a hedcut rendering (the figures issue 2 asks for):
//  - grid alignment: dots are detected in a pure-stippling rendering; for each dot the
//    angles to its four nearest neighbours split the circle into four gaps, and the dot's
//    deviation is the mean |gap - 90 deg|. A structure grid gives small deviations; blue
//    noise or Lloyd stippling about 30 deg.
//  - spacing: coefficient of variation of each dot's nearest-neighbour distance.
//  - tone: PSNR of the Gaussian-blurred output against the blurred input luminance.
#include <opencv2/core.hpp>

#include <vector>

namespace hedcut::metrics {

struct DotSample {
  double x, y;          // centroid, pixels
  double deviationDeg;  // mean |gap - 90| over its four neighbour gaps
  double nearestPx;     // distance to its nearest neighbour
};

struct DotStats {
  size_t dots = 0;              // dots detected
  size_t measured = 0;          // dots with a complete neighbourhood (analyzeGrid below)
  double medianDeviationDeg = 0.0;
  double spacingMean = 0.0;
  double spacingCv = 0.0;
  double medianDeviationAllDeg = 0.0;  // the same over every dot with four neighbours
  std::vector<DotSample> samples;      // the measured dots
};

// The dots of a rendering (CV_32FC1, ink dark): centroids of the connected ink cores
// (ink >= 0.9) no larger than 0.8 d^2.
std::vector<cv::Point2d> detectDots(const cv::Mat& render, double spacing);

// `render` is CV_32FC1 in [0, 1] (ink dark). `spacing` is d.
// Dots are the connected cores of the ink (ink >= 0.9, so antialiased edges of touching
// dots do not join them) no larger than 0.8 d^2. A dot is measured when its four nearest
// neighbours all lie within 1.25 d (a complete neighbourhood: between the first ring at d
// and the diagonals at 1.41 d); a dot without one borders merged dark ink or blank paper,
// where its nearest four would include diagonals. medianDeviationAllDeg keeps them in.
DotStats measureDots(const cv::Mat& render, double spacing);

// The singular points of a line field (CV_32FC2 unit tangents, their sign free, as the
// structure tensor leaves it): the centres of the 2 x 2 pixel loops around which the
// doubled angle turns by a whole turn, so the field by half a turn (index +-1/2, where
// the flow's lines fork or end: the places §6.4 says deform the grid most).
std::vector<cv::Point2d> fieldSingularities(const cv::Mat& tangents);

// `stats` restricted to its measured dots within `radius` of any of `points`: measured,
// medianDeviationDeg, spacingMean and spacingCv over those, the rest left zero.
DotStats dotsNear(const DotStats& stats, const std::vector<cv::Point2d>& points, double radius);

// The measured dots drawn over the rendering: green under 8 deg, orange under 20 deg,
// red above.
cv::Mat drawDotMap(const cv::Mat& render, const DotStats& stats);

// Luminance of an 8-bit BGR image, CV_32FC1 in [0, 1], with the pipeline's weights.
cv::Mat luminance(const cv::Mat& bgr);

// PSNR in dB between a and b (CV_32FC1 in [0, 1]) after a Gaussian blur of sigma on each.
double blurredPsnr(const cv::Mat& a, const cv::Mat& b, double sigma);

}  // namespace hedcut::metrics
