#pragma once
// The scene for a pen plotter: dots drawn by a pen that cannot fill (--dot-style,
// --pen-width), and each group's shapes ordered to cut the pen-up travel between them
// (--plot-order).
#include <functional>
#include <string>
#include <vector>

#include "vector/svg.h"

namespace hedcut::vector {

enum class DotStyle {
  Circle,  // a filled circle; with a pen width, concentric rings a pen width apart
  Spiral,  // one Archimedean spiral from the centre out, a pen width a turn, closed by its outline
  Hatch,   // one zigzag of chords a pen width apart, filling the disc
};

// Replaces the scene's filled dots by strokes of a pen `penWidth` px wide (in the scene's
// pixels) that cover the same discs: each dot one pen-down (Spiral, Hatch) or one per
// ring (Circle). A dot smaller than the pen is one touch of the pen, a dot of the pen's
// width. Each hatching run and each centreline becomes penStrokes' strokes of the pen.
// penWidth <= 0 leaves the scene as it is.
void applyPen(Scene& scene, DotStyle style, float penWidth);

// A run of some width as ceil(width / pen) strokes of the pen side by side, covering its
// width, drawn alternately forwards and backwards (a zigzag). A run whose width varies
// along it is first cut where that count changes.
std::vector<Polyline> penStrokes(const std::vector<Polyline>& runs, float penWidth);

// Pen-up travel, px: from the page's origin to each group's first shape and between the
// end of each shape and the start of the next, summed over the groups (each group is
// its own pen, starting at the origin).
struct TravelReport {
  std::string group;
  size_t shapes = 0;
  double before = 0.0, after = 0.0;
};
double penUpTravel(const Scene& scene);

// Orders each group's shapes: a nearest-neighbour tour from the origin (a polyline may
// be drawn from either end), then 2-opt moves over each shape's nearest neighbours until
// none shortens the travel. Never longer than the order given (a tour that came out
// longer is not taken). Deterministic.
std::vector<TravelReport> orderForPlotter(Scene& scene);

// Joins strokes whose ends meet within `tolerance` px into one, as vpype's linemerge does:
// a stroke's end to another's start, or to its end with that one reversed, for strokes of
// one width only (a pen's), both ways from each stroke, until no two ends meet. Runs whose
// width varies along them (Polyline::widths) join one another where their widths at the
// meeting ends agree within 0.25 px, their widths joined with them. Returns the joins
// made. Deterministic.
size_t mergeStrokes(std::vector<Polyline>& strokes, float tolerance);

// Starts every closed stroke (its ends within 1e-3 px) and every feature-line loop at its
// point nearest where the pen left the shape before it, in each group's order, as vpype's
// reloop does: the same drawing, less pen-up travel.
void reloop(Scene& scene);

// What a plot of the scene costs, px: one pen-down a shape (a filled circle, a stroke, a
// loop), the pen-down length drawn, and the pen-up travel (penUpTravel).
struct PenStats {
  size_t penDowns = 0;
  double downLength = 0.0, upTravel = 0.0;
};
PenStats penStats(const Scene& scene);

// StippleGen's single-line style: the dots as one stroke of `width` px through their
// centres in a nearest-neighbour then 2-opt order from the origin (as orderForPlotter
// orders them), each dot wider than the stroke drawn on the way as a loop round its
// centre at its radius less half the stroke (its size kept), or left out (loops false).
// Replaces the scene's dots; hatching and lines stay as they are.
void singleLineDots(Scene& scene, float width, bool loops = true);

// The ink budget. The share of the dark areas (tone below `darkBelow`) a scene inks, as
// cairo draws it (rasterise), and the dark areas' share of the picture.
struct InkShare {
  double dark = 0.0;   // of the dark areas' pixels, the mean ink
  double area = 0.0;   // the dark areas' share of the picture
};
InkShare inkShare(const Scene& scene, const cv::Mat& tone, float darkBelow = 0.25f);

// Trims the scene, drawn by `draw` (which turns a scene of filled shapes into what the pen
// draws, as applyPen does), until its dark areas' ink is at most `maxInk`: the dots whose
// centre and the hatching runs' points that lie in the dark areas shrink by one factor,
// found by bisection (their area for dots, their width for runs). Returns the factor (1:
// nothing trimmed). The scene is left as drawn.
double capInk(Scene& scene, const cv::Mat& tone, double maxInk, const std::function<void(Scene&)>& draw,
              float darkBelow = 0.25f);

}  // namespace hedcut::vector
