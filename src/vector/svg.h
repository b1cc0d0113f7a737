#pragma once
// Vector output (SVG): the hedcut's primitives as shapes instead of pixels, for pen
// plotters, laser engravers and print layouts. The shapes are read from the same grid,
// tone and line map the raster renderer (render.comp) draws from, so the two agree:
//  - dots: a circle at each grid intersection, the local minimum of sqrt(t0^2 + t1^2),
//    placed at the sub-pixel dot centre its phases give, with the radius its tone gives
//    (§6.1, Appendix B), where the style is dots;
//  - hatching: the grid lines (x0 = 0 along the tangent, x1 = 0 along the normal) traced
//    by marching squares where the style is hatching, each a run whose width follows
//    h = d (1 - sqrt b) point by point (§6.2), drawn as its filled outline;
//  - feature lines: the outlines of the line map at half its ink, traced by marching
//    squares (sub-pixel, so not a staircase), filled even-odd, on top (§3).
// Each kind in its own Inkscape layer (<g id="dots" inkscape:groupmode="layer"
// inkscape:label="1-dots">, then "2-hatching", "3-lines": the labels give the pen order),
// so that a plotter can give each its own pen, and the paper in a layer of its own
// ("%paper": AxiDraw plots no layer whose name begins with %) that can be left out; the
// viewBox is in input pixels.
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/params.h"

namespace hedcut {
class Pipeline;
}

namespace hedcut::vector {

// What the scene is read from, all CV_32F of one size, as Pipeline::download gives them.
struct SceneInputs {
  // The raster renderer's output in [0, 1] (Stage::Output): the tone the shapes are
  // fitted to (extractScene). Empty: no fit, the shapes as the grid sizes them.
  cv::Mat render;
  cv::Mat grid;       // 4 channels: t0, t1, x0, x1 (the grid the renderer draws from)
  cv::Mat field;      // 2 channels: unit tangents
  cv::Mat tone;       // T, after the tone controls and --background
  cv::Mat lineShade;  // the lines' local white share (1 where no lines); empty: no lines
  cv::Mat lines;      // the line map, 1 = paper; empty: no lines
  cv::Mat style;      // 1 where the renderer hatched
  cv::Mat scaleTone;  // --adaptive-spacing: T blurred at sigma = d; empty otherwise
  cv::Mat toneFix;    // the tone feedback's correction (Stage::ToneFix), at any size; empty: none
};

struct Polyline {
  std::vector<cv::Point2f> points;
  float width = 0.0f;  // stroke width, px; with `widths`, their mean
  // A width at each point (a hatching run, whose strip widens and narrows with the tone
  // along it): drawn as its filled outline (outlineOf), not stroked. Empty: one width.
  std::vector<float> widths = {};

  bool variesInWidth() const { return !widths.empty() && widths.size() == points.size(); }
  // `width` set to the mean of `widths`, after they changed (none: left as it is).
  void meanOfWidths() {
    if (widths.empty()) return;
    float sum = 0.0f;
    for (const float w : widths) sum += w;
    width = sum / static_cast<float>(widths.size());
  }
};

// The filled outline of a run whose width varies along it (Polyline::widths): each side
// offset by half the point's width along the bisector of its segments, with butt ends, as
// one closed polygon (its last point not repeating its first).
std::vector<cv::Point2f> outlineOf(const Polyline& run);

struct Scene {
  int width = 0, height = 0;
  std::vector<cv::Vec3f> dots;                       // (x, y, r), px: filled circles
  // Dots drawn by a pen instead of filled (--dot-style, --pen-width; vector/plot.h):
  // strokes of the pen's width with round caps, in place of `dots`.
  std::vector<Polyline> dotStrokes;
  std::vector<Polyline> hatching;                    // open polylines with a width at each point
  std::vector<std::vector<cv::Point2f>> lineLoops;   // closed outlines of the lines
  // Or the lines as strokes along their centres, of their widths (vector/centreline.h):
  // what a pen draws.
  std::vector<Polyline> lineStrokes;
};

// The physical size a vector output declares: its page. Zero: the output's pixels, as
// CSS pixels (SVG) or at 96 per inch (PDF).
struct Page {
  int widthPx = 0, heightPx = 0;     // the output size in pixels (the scene's, scaled)
  double widthMm = 0, heightMm = 0;  // the picture's print size, or 0
  // A sheet the picture sits on (--page), mm: its size, and the picture's top-left corner
  // on it. Zero: the sheet is the picture.
  double sheetWidthMm = 0, sheetHeightMm = 0, offsetXMm = 0, offsetYMm = 0;
  bool onSheet() const { return sheetWidthMm > 0 && sheetHeightMm > 0 && widthMm > 0; }
};

// Which layers a vector output holds (--layers; the paper also leaves with --paper none).
struct Layers {
  bool paper = true, dots = true, hatching = true, lines = true;
};

// The level set f = level of a CV_32FC1 field by marching squares over its pixel centres
// (pixel (x, y) at (x + 0.5, y + 0.5)), chained into polylines; a closed one ends where
// it began. Saddles are split by the cell's mean.
std::vector<std::vector<cv::Point2f>> isolines(const cv::Mat& f, float level);

// Taubin's smoothing of a traced outline or centreline: a step towards the neighbours'
// mean (lambda 0.5), then one back past it (mu -0.53), twice, so that the corners a trace
// leaves at each pixel are rounded off without the shape shrinking, as a plain mean would
// shrink a thin line's outline and thin the line. A closed one (its last point its first,
// isClosedPolyline) all round; an open one keeps its ends.
bool isClosedPolyline(const std::vector<cv::Point2f>& p);
void smoothPolyline(std::vector<cv::Point2f>& p);

Scene extractScene(const SceneInputs& in, const PipelineParams& params);

// The scene of a working copy (a picture drawn at fewer pixels, docs/method.md "The working
// size") in the picture's own pixels, width x height: every point scaled by the two sides'
// ratios, radii and widths by their mean.
void scaleScene(Scene& scene, int width, int height);

// The inputs read back from a pipeline that has just run a frame with `params`.
SceneInputs sceneInputs(const Pipeline& pipeline, const PipelineParams& params);

// The scene as an SVG document in the ink and paper colours of `params`; the viewBox is
// the scene's pixels, the size the page's (default: the scene's size in px).
std::string toSvg(const Scene& scene, const PipelineParams& params, const Page& page = {}, const Layers& layers = {});

}  // namespace hedcut::vector
