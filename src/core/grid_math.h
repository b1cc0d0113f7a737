#pragma once
// CPU forms of the per-pixel formulas of §5.2 and §6 (mirrored in shaders/common.glsl and
// shaders/stripe_common.glsl): the unit tests check these, and the GPU tests check the
// shaders against them. Vectors are GLM's, shaped as in GLSL, so that a formula reads
// the same on both sides.
#include <glm/vec2.hpp>

#include <span>

#include "core/params.h"

namespace hedcut::core {

// §5.2 Eq. (1): S(x) = S(x + d) = min(x, d - x) for 0 <= x < d.
float periodicS(float x, float d);

struct StripeMatch {
  float x;     // the shift minimising E(w, s_x), in [0, d)
  float cost;  // E at that x
  float t;     // the updated value s_x[0] = S(x)
};

// On the half-pixel subrange around xm (§5.2), S(i + x) = a + sigma x for the tap at
// offset i: which linear branch of S it lies on.
struct StripeBranch {
  float sigma;  // +1 or -1
  float a;
};
StripeBranch stripeBranch(float i, float xm, float d);

// The analytic minimiser of E(w, s_x) = sum_i (S(i + x) - w[i])^2 over the 2d half-pixel
// subranges (§5.2). w has 2r + 1 entries, w[0] standing for i = -r.
StripeMatch analyticMatch(std::span<const float> w, float d);
// E(w, s_x) for one x, straight from the definition.
float stripeCost(std::span<const float> w, float d, float x);

// Dot radius for tone b in [0, 1] (§6.1, Appendix B).
float dotRadius(float b, float d, DotModel model);
// Area of the d x d window covered by a centred disc of radius s.
float clippedDiscArea(float s, float d);
// Hatching width (§6.2): h = d (1 - sqrt b).
float hatchWidth(float b, float d);
// Exact pixel coverage (common.glsl, render.comp): the share of a delta x delta square
// about the pixel centre covered by the disc of radius s centred at c relative to it,
// and by the lines of half-width e with unit normal n at m + k d along it.
float discCoverage(glm::vec2 c, float s, float delta);
float stripCoverage(float m, float e, glm::vec2 n, float d, float delta);

}  // namespace hedcut::core
