#pragma once
// Pictures of the intermediate stages (the paper's Figs. 3 and 5), for --debug-dir and
// the docs. Each returns an 8-bit image ready to write.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "pipeline/pipeline.h"

namespace hedcut {

struct DebugView {
  std::string name;  // file name, e.g. "03-features.png"
  cv::Mat image;     // CV_8UC1 or CV_8UC3
};

// Reads the stages back from `pipeline` after a run and draws them: tone map, line map,
// feature map (FDoG lines black, isophotes blue), the feature vector field by line
// integral convolution, both stripe patterns, the grid (min(t0, t1)) and the output.
std::vector<DebugView> debugViews(const Pipeline& pipeline);

// Line integral convolution of a unit tangent field (CV_32FC2) over seeded noise.
cv::Mat lineIntegralConvolution(const cv::Mat& field, int halfLength);

}  // namespace hedcut
