#version 450
#include "common.glsl"
#include "carry_common.glsl"
// FDoG, second stage (Kang et al. 2007, Eq. 8-9): accumulate the DoG response along the
// flow curve through x (unit steps following the ETF both ways, flipping the tangent
// where it reverses), weighted by G_sm, then threshold: a line where H < 0 and
// 1 + tanh(H) < tau.
// The weights G_sm(u) come from the CPU (Pipeline::lineMapPass).
// Video warm frames threshold with hysteresis, so that a line whose response hovers at the
// threshold does not flicker on and off with noise: a pixel that the previous frame's
// line map (warped along the backward flow, nearest) had on a line stays one while H is
// below (1 - uHysteresis) times the threshold's H, and a new line needs (1 + uHysteresis)
// times it.
// Output: the margin m = H - (the pixel's threshold), negative on lines, and H; the line
// map itself is antialiased from m by fdog_aa.comp.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uDog;   // bilinear
layout(binding = 1) uniform sampler2D uEtf;   // nearest
layout(rg32f, binding = 0) uniform writeonly image2D uLines;
// HALF = U = ceil(3 sm), a define (Pipeline::Pipeline).
#ifndef HALF
#define HALF 5
#endif
uniform float uWeights[HALF + 1];  // G_sm(u), u = 0 .. U, unnormalised
uniform float uTau;
layout(binding = 2) uniform sampler2D uPrevLines;  // nearest: the previous frame's map
layout(binding = 3) uniform sampler2D uFlow;       // backward flow, pixels
layout(binding = 4) uniform sampler2D uValid;      // 1 where the flow is consistent
uniform int uWarm;
uniform float uHysteresis;
void main() {
  ivec2 p = carryPixel();
  ivec2 size = imageSize(uLines);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 inv = 1.0 / vec2(size);
  float sum = texelFetch(uDog, p, 0).r;
  float wsum = 1.0;
  for (int dir = -1; dir <= 1; dir += 2) {
    vec2 x = vec2(p) + 0.5;
    vec2 prev = float(dir) * texel(uEtf, p).xy;
    for (int u = 1; u <= HALF; ++u) {
      vec2 t = texel(uEtf, clamp(ivec2(floor(x)), ivec2(0), size - 1)).xy;
      if (dot(t, t) < 1e-12) break;
      if (dot(t, prev) < 0.0) t = -t;
      x += t;
      if (x.x < 0.0 || x.y < 0.0 || x.x >= float(size.x) || x.y >= float(size.y)) break;
      float w = uWeights[u];
      sum += w * texture(uDog, x * inv).r;
      wsum += w;
      prev = t;
    }
  }
  float H = sum / wsum;
  // 1 + tanh(H) < tau, with tau < 1, is H < atanh(tau - 1) (< 0).
  float hOn = atanh(clamp(uTau - 1.0, -0.999999, 0.0));
  if (uWarm != 0 && texel(uValid, p).r > 0.5) {
    ivec2 q = sourcePixel(uFlow, p, size);
    hOn *= texel(uPrevLines, q).r < 0.5 ? 1.0 - uHysteresis : 1.0 + uHysteresis;
  }
  imageStore(uLines, p, vec4(H - hOn, H, 0.0, 0.0));
}
