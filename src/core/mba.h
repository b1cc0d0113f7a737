#pragma once
// Multilevel B-spline approximation (Lee, Wolberg, Shin 1997), used in §4.2 to
// interpolate the structure-tensor components of the feature pixels over the image.
//
// The levels are merged by B-spline refinement into one control lattice, so the whole
// approximation is evaluated with one 4 x 4 lookup per pixel (on the GPU, by
// shaders/mba_eval.comp; on the CPU by MbaLattice::evaluate).
#include <array>
#include <vector>

namespace hedcut::core {

constexpr int kMbaChannels = 3;

struct MbaPoint {
  float x, y;                           // pixel coordinates
  std::array<float, kMbaChannels> z;    // values to approximate
};

struct MbaLattice {
  int cols = 0, rows = 0;  // (m + 3) x (n + 3) control points
  float cell = 1.0f;       // lattice spacing in pixels
  std::vector<std::array<float, kMbaChannels>> phi;  // row-major, cols * rows

  // f(x, y) at pixel coordinates, from the 4 x 4 control points around it.
  std::array<float, kMbaChannels> evaluate(float x, float y) const;
};

// Approximates the points over a width x height domain. The coarsest level has one cell
// covering the longer side; each further level halves the spacing, down to the first
// spacing at or below finestCell pixels. With no points the lattice is all zero.
MbaLattice mbaApproximate(const std::vector<MbaPoint>& points, int width, int height, int finestCell);

}  // namespace hedcut::core
