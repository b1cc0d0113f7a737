#include "core/grid_math.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hedcut::core {

float periodicS(float x, float d) {
  const float m = x - d * std::floor(x / d);
  return std::min(m, d - m);
}

float stripeCost(std::span<const float> w, float d, float x) {
  const int r = static_cast<int>(w.size() / 2);
  float e = 0.0f;
  for (int k = 0; k < static_cast<int>(w.size()); ++k) {
    const float diff = periodicS(static_cast<float>(k - r) + x, d) - w[static_cast<size_t>(k)];
    e += diff * diff;
  }
  return e;
}

StripeBranch stripeBranch(float i, float xm, float d) {
  const float wrap = std::floor((i + xm) / d);
  const float fm = i + xm - wrap * d;
  if (fm < 0.5f * d) return {1.0f, i - wrap * d};
  return {-1.0f, (wrap + 1.0f) * d - i};
}

StripeMatch analyticMatch(std::span<const float> w, float d) {
  const int taps = static_cast<int>(w.size());
  const int r = taps / 2;
  const int subranges = static_cast<int>(2.0f * d + 0.5f);
  const float n = static_cast<float>(taps);
  StripeMatch best{0.0f, 1e30f, 0.0f};
  for (int m = 0; m < subranges; ++m) {
    const float lo = 0.5f * static_cast<float>(m);
    const float xm = lo + 0.25f;  // inside the subrange, away from the folds of S
    float A = 0.0f, C = 0.0f;
    for (int k = 0; k < taps; ++k) {
      const StripeBranch b = stripeBranch(static_cast<float>(k - r), xm, d);
      const float e = w[static_cast<size_t>(k)] - b.a;
      A += b.sigma * e;
      C += e * e;
    }
    const float x = std::clamp(A / n, lo, lo + 0.5f);
    const float cost = n * x * x - 2.0f * x * A + C;
    if (cost < best.cost) best = {x, cost, 0.0f};
  }
  best.t = periodicS(best.x, d);
  return best;
}

float clippedDiscArea(float s, float d) {
  const float pi = std::numbers::pi_v<float>;
  const float a = 0.5f * d;
  if (s <= a) return pi * s * s;
  if (s >= a * std::numbers::sqrt2_v<float>) return d * d;
  const float seg = s * s * std::acos(a / s) - a * std::sqrt(s * s - a * a);
  return pi * s * s - 4.0f * seg;
}

float dotRadius(float b, float d, DotModel model) {
  const float pi = std::numbers::pi_v<float>;
  const float ink = std::clamp(1.0f - b, 0.0f, 1.0f);
  const float s = d * std::sqrt(ink / pi);
  if (s <= 0.5f * d) return s;
  if (model == DotModel::AppendixB) {
    // Appendix B with the root read as k^2 + (d/2)^2: the circle of radius s meets the
    // window's edge at +-k. The scan's "d^2/2" would give s = d/sqrt2 at k = 0, breaking
    // continuity with §6.1 at s = d/2 (docs/method.md).
    const float k = 0.5f * d - d * std::sqrt(std::clamp(b, 0.0f, 1.0f) / (4.0f - pi));
    return std::sqrt(k * k + 0.25f * d * d);
  }
  if (ink >= 1.0f) return d / std::numbers::sqrt2_v<float>;  // the area is flat there
  float lo = 0.5f * d, hi = d / std::numbers::sqrt2_v<float>;
  for (int i = 0; i < 24; ++i) {
    const float mid = 0.5f * (lo + hi);
    if (clippedDiscArea(mid, d) < ink * d * d) lo = mid; else hi = mid;
  }
  return 0.5f * (lo + hi);
}

float hatchWidth(float b, float d) { return d * (1.0f - std::sqrt(std::clamp(b, 0.0f, 1.0f))); }

float inkCoverage(float dist, float edge, float delta) {
  if (delta <= 0.0f) return dist < edge ? 1.0f : 0.0f;
  return std::clamp((edge + 0.5f * delta - dist) / delta, 0.0f, 1.0f);
}

float lineCoverage(float dist, float e, float delta) {
  if (delta <= 0.0f || e >= 0.5f * delta) return inkCoverage(dist, e, delta);
  return (2.0f * e / delta) * std::clamp((delta - dist) / delta, 0.0f, 1.0f);
}

}  // namespace hedcut::core
