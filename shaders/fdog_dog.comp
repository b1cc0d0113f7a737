#version 450
#include "common.glsl"
#include "carry_common.glsl"
// FDoG, first stage (Kang et al. 2007, Eq. 6-7): a 1D DoG across the flow, sampled on the
// line through x along the gradient direction, f = G_sc - rho G_ss, ss = 1.6 sc. The
// kernel, both Gaussians normalised and combined, comes from the CPU (Pipeline::
// lineMapPass), by |offset|.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uLum;   // bilinear
layout(binding = 1) uniform sampler2D uEtf;   // nearest
layout(r32f, binding = 0) uniform writeonly image2D uDog;
// HALF = ceil(3 ss), a define (Pipeline::Pipeline), so the loop unrolls.
#ifndef HALF
#define HALF 5
#endif
uniform float uKernel[HALF + 1];
void main() {
  ivec2 p = carryPixel();
  ivec2 size = imageSize(uDog);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 t = texel(uEtf, p).xy;
  vec2 g = vec2(t.y, -t.x);  // across the flow
  vec2 inv = 1.0 / vec2(size);
  vec2 pc = vec2(p) + 0.5;
  float f = 0.0;
  for (int s = -HALF; s <= HALF; ++s) f += uKernel[abs(s)] * texture(uLum, (pc + float(s) * g) * inv).r;
  imageStore(uDog, p, vec4(f));
}
