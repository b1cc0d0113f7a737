#version 450
#include "common.glsl"
// One direction of a separable Gaussian blur (tone map T of §6). The weights come from
// the CPU (Pipeline::gaussianHalf): computing an exponential per tap and pixel cost more
// than the lookups on llvmpipe. Along x, or along y with ALONG_Y; each invocation blurs
// a run of RUN pixels from one read of their 2 HALF + RUN texels (common.glsl).
RUN_LAYOUT;
layout(binding = 0) uniform sampler2D uSrc;
// DST_FORMAT: the x half writes a 32-bit scratch, the y half of the tone map and the line
// shade 16-bit unorm (docs/benchmarks.md, memory).
#ifndef DST_FORMAT
#define DST_FORMAT r32f
#endif
layout(DST_FORMAT, binding = 0) uniform writeonly image2D uDst;
// HALF = ceil(3 sigma), 0 copies: a define (Pipeline::Pipeline), so the loop unrolls.
#ifndef HALF
#define HALF 5
#endif
uniform float uWeights[HALF + 1];   // normalised, by |offset|
void main() {
  ivec2 p0 = runStart();
  ivec2 size = imageSize(uDst);
  if (p0.x >= size.x || p0.y >= size.y) return;
  float v[2 * HALF + RUN];  // v[k]: the texel at offset k - HALF from p0, clamped to the frame
  for (int k = 0; k < 2 * HALF + RUN; ++k) v[k] = texel(uSrc, clamp(p0 + (k - HALF) * kRunAxis, ivec2(0), size - 1)).r;
  for (int j = 0; j < RUN; ++j) {
    ivec2 p = p0 + j * kRunAxis;
    if (p.x >= size.x || p.y >= size.y) return;
    float sum = 0.0;
    for (int i = -HALF; i <= HALF; ++i) sum += uWeights[abs(i)] * v[j + HALF + i];
    imageStore(uDst, p, vec4(sum));
  }
}
