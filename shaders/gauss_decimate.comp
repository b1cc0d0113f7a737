#version 450
#include "common.glsl"
// One direction of a separable Gaussian blur that also halves the frame along it: output
// pixel i is the blur at source position 2i + 1 (the centre of source pixels 2i, 2i + 1).
// The tone feedback (tone_fit.comp) works at half size, and must see the render blurred
// before it is sampled there: a 2 x 2 box mean first folds the dot lattice's harmonics
// into patterns that do not move with the dots, which the feedback then chased from frame
// to frame (docs/method.md §7 has the measurement).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;
layout(r32f, binding = 0) uniform writeonly image2D uDst;
uniform ivec2 uDir;                  // (1,0) or (0,1)
#ifndef HALF
#define HALF 9
#endif
uniform float uWeights[2 * HALF];    // normalised; tap k at source offset k - HALF + 1 from 2i
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  ivec2 last = textureSize(uSrc, 0) - 1;
  ivec2 base = p + p * uDir;  // doubled along the pass's direction
  float sum = 0.0;
  for (int k = 0; k < 2 * HALF; ++k) sum += uWeights[k] * texel(uSrc, clamp(base + (k - HALF + 1) * uDir, ivec2(0), last)).r;
  imageStore(uDst, p, vec4(sum));
}
