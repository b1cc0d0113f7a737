#version 450
#include "common.glsl"
// One direction of a separable Gaussian blur (tone map T of §6). The weights come from
// the CPU (Pipeline::gaussianHalf): computing an exponential per tap and pixel cost more
// than the lookups on llvmpipe.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;
// DST_FORMAT: the x half writes a 32-bit scratch, the y half of the tone map and the line
// shade 16-bit unorm (docs/benchmarks.md, memory).
#ifndef DST_FORMAT
#define DST_FORMAT r32f
#endif
layout(DST_FORMAT, binding = 0) uniform writeonly image2D uDst;
uniform ivec2 uDir;                     // (1,0) or (0,1)
// HALF = ceil(3 sigma), 0 copies: a define (Pipeline::Pipeline), so the loop unrolls.
#ifndef HALF
#define HALF 5
#endif
uniform float uWeights[HALF + 1];   // normalised, by |offset|
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  float sum = 0.0;
  for (int i = -HALF; i <= HALF; ++i) {
    ivec2 q = clamp(p + i * uDir, ivec2(0), size - 1);
    sum += uWeights[abs(i)] * texel(uSrc, q).r;
  }
  imageStore(uDst, p, vec4(sum));
}
