#version 450
#include "common.glsl"
// --background paper, first step: the local mean and mean square of the luminance, a
// separable Gaussian at sigma = d (HALF = ceil(3 d)). FIRST: the x pass, from the
// luminance itself; else the y pass, from the x pass's (mean, mean square).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;
layout(rg32f, binding = 0) uniform writeonly image2D uDst;
uniform ivec2 uDir;
// HALF = ceil(3 d): a define (pipeline.cpp: programVariants), so the loop unrolls.
#ifndef HALF
#define HALF 18
#endif
uniform float uWeights[HALF + 1];   // normalised, by |offset|
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 sum = vec2(0.0);
  for (int i = -HALF; i <= HALF; ++i) {
    ivec2 q = clamp(p + i * uDir, ivec2(0), size - 1);
#ifdef FIRST
    float l = texel(uSrc, q).r;
    vec2 v = vec2(l, l * l);
#else
    vec2 v = texel(uSrc, q).rg;
#endif
    sum += uWeights[abs(i)] * v;
  }
  imageStore(uDst, p, vec4(sum, 0.0, 0.0));
}
