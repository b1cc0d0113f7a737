#pragma once
// Quality metrics for a hedcut rendering (the figures issue 2 asks for):
//  - grid alignment: dots are detected in a pure-stippling rendering; for each dot the
//    angles to its four nearest neighbours split the circle into four gaps, and the dot's
//    deviation is the mean |gap - 90 deg|. A structure grid gives small deviations; blue
//    noise or Lloyd stippling about 30 deg.
//  - spacing: coefficient of variation of each dot's nearest-neighbour distance.
//  - tone: PSNR of the Gaussian-blurred output against the blurred input luminance.
#include <opencv2/core.hpp>

namespace hedcut::metrics {

struct DotStats {
  size_t dots = 0;              // dots detected
  size_t measured = 0;          // dots whose four neighbours all lie within 1.5 d
  double medianDeviationDeg = 0.0;
  double spacingMean = 0.0;
  double spacingCv = 0.0;
};

// `render` is CV_32FC1 in [0, 1] (ink dark). `spacing` is d.
DotStats measureDots(const cv::Mat& render, double spacing);

// Luminance of an 8-bit BGR image, CV_32FC1 in [0, 1], with the pipeline's weights.
cv::Mat luminance(const cv::Mat& bgr);

// PSNR in dB between a and b (CV_32FC1 in [0, 1]) after a Gaussian blur of sigma on each.
double blurredPsnr(const cv::Mat& a, const cv::Mat& b, double sigma);

}  // namespace hedcut::metrics
