#include "core/grid_math.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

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

namespace {

float quadrantArea(float x, float y, float s) {
  x = std::min(x, s);
  y = std::min(y, s);
  const float a = std::min(x, std::sqrt(std::max(s * s - y * y, 0.0f)));
  auto P = [s](float u) { return 0.5f * (u * std::sqrt(std::max(s * s - u * u, 0.0f)) + s * s * std::asin(std::clamp(u / s, -1.0f, 1.0f))); };
  return y * a + P(x) - P(a);
}
float sgn(float v) { return static_cast<float>((v > 0.0f) - (v < 0.0f)); }
float signedQuadrant(float x, float y, float s) { return sgn(x) * sgn(y) * quadrantArea(std::abs(x), std::abs(y), s); }

float squareCdf(float v, glm::vec2 n, float delta) {
  const glm::vec2 an = glm::abs(n);
  const float A = delta * std::max(an.x, an.y), B = delta * std::min(an.x, an.y);
  if (A <= 1e-6f) return v >= 0.0f ? 1.0f : 0.0f;
  const float av = std::abs(v);
  float r;
  if (B < 1e-4f) r = std::clamp(av / A + 0.5f, 0.0f, 1.0f);
  else if (av <= 0.5f * (A - B)) r = av / A + 0.5f;
  else if (av >= 0.5f * (A + B)) r = 1.0f;
  else {
    const float q = 0.5f * (A + B) - av;
    r = 1.0f - q * q / (2.0f * A * B);
  }
  return v >= 0.0f ? r : 1.0f - r;
}

}  // namespace

float discCoverage(glm::vec2 c, float s, float delta) {
  if (s <= 0.0f) return 0.0f;
  if (delta <= 0.0f) return glm::length(c) < s ? 1.0f : 0.0f;
  const glm::vec2 lo = glm::vec2(-0.5f * delta) - c, hi = glm::vec2(0.5f * delta) - c;
  const float a = signedQuadrant(hi.x, hi.y, s) - signedQuadrant(lo.x, hi.y, s) - signedQuadrant(hi.x, lo.y, s) +
                  signedQuadrant(lo.x, lo.y, s);
  return std::clamp(a / (delta * delta), 0.0f, 1.0f);
}

float stripCoverage(float m, float e, glm::vec2 n, float d, float delta) {
  if (e <= 0.0f) return 0.0f;
  const float m2 = m == 0.0f ? d : m - sgn(m) * d;
  const float c = squareCdf(m + e, n, delta) - squareCdf(m - e, n, delta) + squareCdf(m2 + e, n, delta) -
                  squareCdf(m2 - e, n, delta);
  return std::clamp(c, 0.0f, 1.0f);
}

}  // namespace hedcut::core
