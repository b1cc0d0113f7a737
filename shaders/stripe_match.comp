#version 450
#include "common.glsl"
#include "stripe_common.glsl"
#include "refine_common.glsl"
#include "scale_common.glsl"
// Split stripe window, second half: w[i] = row average at p + i * (w direction), then the
// analytic match of §5.2.
// BOTH_PATTERNS: both patterns' matches at once, from the rows of both
// (stripe_rowavg.comp), t0 with its salt uReseed and t1 with uReseed1.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uRows;   // bilinear
layout(binding = 1) uniform sampler2D uField;  // nearest
layout(binding = 2) uniform sampler2D uGrid;   // nearest: the other pattern is copied
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
uniform int uPattern;
uniform uint uReseed1;  // BOTH_PATTERNS: t1's salt (t0's is uReseed)
void main() {
  ivec2 p = invocationPixel();
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  float alpha = refineWeight(blockDistance(p)) * blockStrength(p);
  if (alpha <= 0.0) return;  // kept: uDst already holds it (Pipeline::stripePass)
  vec2 t = texel(uField, p).xy;
  vec2 inv = 1.0 / vec2(size);
  vec2 pc = vec2(p) + 0.5;
#ifdef BOTH_PATTERNS
  float scale = windowScale(p);
  vec2 dir0 = vec2(-t.y, t.x) * scale, dir1 = t * scale;
  float w0[kTaps], w1[kTaps];
  for (int k = 0; k < kTaps; ++k) {
    w0[k] = texture(uRows, (pc + float(k - RADIUS) * dir0) * inv).r;
    w1[k] = texture(uRows, (pc + float(k - RADIUS) * dir1) * inv).g;
  }
  vec4 g = updatedTexel(texel(uGrid, p), 0, updatePhaseSalted(w0, p, uReseed), alpha);
  imageStore(uDst, p, updatedTexel(g, 1, updatePhaseSalted(w1, p, uReseed1), alpha));
  return;
#endif
  vec2 wDir = (uPattern == 0 ? vec2(-t.y, t.x) : t) * windowScale(p);
  float w[kTaps];
  for (int k = 0; k < kTaps; ++k) w[k] = texture(uRows, (pc + float(k - RADIUS) * wDir) * inv).r;
  imageStore(uDst, p, updatedTexel(texel(uGrid, p), uPattern, updatePhase(w, p), alpha));
}
