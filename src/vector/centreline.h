#pragma once
// Feature lines for a pen: the ridge of the line map (the medial axis of its ink, by
// Zhang and Suen's thinning) traced into polylines and smoothed, each stroked at the
// width of the line it runs along (twice the ink's distance to paper along the ridge),
// in place of the filled outlines a pen would draw as a hollow double contour.
#include <opencv2/core.hpp>

#include <vector>

#include "vector/svg.h"

namespace hedcut::vector {

// The centrelines of `lines` (CV_32FC1, 1 = paper, ink below 0.5), in its pixels (pixel
// (x, y) at (x + 0.5, y + 0.5)). A ridge's branches end at its junctions; a closed line
// comes back to its first point. Spurs shorter than `minLength` px that hang off a
// junction are dropped. Deterministic.
std::vector<Polyline> centrelines(const cv::Mat& lines, float minLength = 2.0f);

// Replaces the scene's line outlines by the centrelines of `lines` (SceneInputs::lines).
void useCentrelines(Scene& scene, const cv::Mat& lines);

}  // namespace hedcut::vector
