#version 450
#include "common.glsl"
// One direction of a separable Gaussian blur that also halves the frame along it: output
// pixel i is the blur at source position 2i + 1 (the centre of source pixels 2i, 2i + 1).
// The tone feedback (tone_fit.comp) works at half size, and must see the render blurred
// before it is sampled there: a 2 x 2 box mean first folds the dot lattice's harmonics
// into patterns that do not move with the dots, which the feedback then chased from frame
// to frame (docs/method.md §7 has the measurement). Along x, or along y with ALONG_Y;
// each invocation writes a run of RUN output pixels from one read of the 2 HALF +
// 2 (RUN - 1) source texels they take (common.glsl).
RUN_LAYOUT;
layout(binding = 0) uniform sampler2D uSrc;
layout(r32f, binding = 0) uniform writeonly image2D uDst;
#ifndef HALF
#define HALF 9
#endif
uniform float uWeights[2 * HALF];    // normalised; tap k at source offset k - HALF + 1 from 2i
void main() {
  ivec2 p0 = runStart();
  ivec2 size = imageSize(uDst);
  if (p0.x >= size.x || p0.y >= size.y) return;
  ivec2 last = textureSize(uSrc, 0) - 1;
  ivec2 base = p0 + p0 * kRunAxis;  // doubled along the pass's direction
  // v[k]: the source texel at offset k - HALF + 1 from base, clamped to the frame.
  float v[2 * HALF + 2 * (RUN - 1)];
  for (int k = 0; k < 2 * HALF + 2 * (RUN - 1); ++k)
    v[k] = texel(uSrc, clamp(base + (k - HALF + 1) * kRunAxis, ivec2(0), last)).r;
  for (int j = 0; j < RUN; ++j) {
    ivec2 p = p0 + j * kRunAxis;
    if (p.x >= size.x || p.y >= size.y) return;
    float sum = 0.0;
    for (int k = 0; k < 2 * HALF; ++k) sum += uWeights[k] * v[2 * j + k];
    imageStore(uDst, p, vec4(sum));
  }
}
