#pragma once
// The scene drawn by cairo (Debian's libcairo2): rasterised, for fitting the shapes'
// tone to the raster renderer's (svg.cpp) and for the tests, and as a PDF page. The
// same shapes, groups and order as the SVG (toSvg), so a PDF and an SVG of one scene
// print alike: cairo is also what librsvg draws an SVG with.
#include <opencv2/core.hpp>

#include <string>

#include "core/params.h"
#include "vector/svg.h"

namespace hedcut::vector {

// The scene in gray, CV_32FC1 in [0, 1] (1 = paper), at `scale` times its size,
// rendered at 2 x that and area-averaged (so small circles keep their area: cairo
// flattens a circle into a polygon inside it, which at 1 x loses a few percent of a
// 2 px dot). Ink black on white, whatever --ink and --paper say.
cv::Mat rasterise(const Scene& scene, double scale = 1.0);

// The scene as a one-page PDF document in the colours of `params`, the page the
// `page`'s physical size (default: its pixels at 96 per inch). Throws std::runtime_error
// with cairo's reason if cairo fails.
std::string toPdf(const Scene& scene, const PipelineParams& params, const Page& page = {}, const Layers& layers = {});

}  // namespace hedcut::vector
