#version 450
#include "common.glsl"
// Phase smoothing, after the stripe passes. The match of §5.2 picks each pixel's shift on
// its own, so the phases x0, x1 of a synthesised grid carry noise at the pixel scale:
// neighbouring pixels place "their" dot centre (render.comp: -(u0 n + u1 t)) a few
// tenths of a pixel apart, and the dot is ragged. A ragged dot's covered area is not
// Appendix B's, so tone suffers, and on video it is worse: the warm start's bilinear warp
// smooths that noise by an amount that depends on each frame's sub-pixel offset, so a
// kept grid renders a little differently every frame (tone flicker; docs/coherence.md).
//
// Each pixel takes the 3 x 3 binomial mean (1 2 1 x 1 2 1) of its neighbours' phases,
// each turned to this pixel's direction (phase_common.glsl) and unwrapped to the period
// nearest this pixel's phase. For a locally straight grid the phase is linear in the
// position and the symmetric mean is exact, so the smoothing moves no stripe; it removes
// only what is not linear at the pixel scale. Masked (video warm frames): only the pixels
// synthesis touched this frame (refine_common.glsl); the kept grid is left as warped.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;    // nearest: (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;   // nearest: unit tangent
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
uniform float uSpacing;
#include "scale_common.glsl"
#include "phase_common.glsl"
#include "refine_common.glsl"
void main() {
  ivec2 p = invocationPixel();
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  if (blockDistance(p) > float(REFINE_MARGIN)) return;  // kept: uDst already holds it
  vec2 tc = texel(uField, p).xy;
  vec2 xc = texel(uGrid, p).zw;
  float d = uSpacing;
  vec2 sum = vec2(0.0);
  float wsum = 0.0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      ivec2 c = p + ivec2(i, j);
      if (any(lessThan(c, ivec2(0))) || any(greaterThanEqual(c, size))) continue;
      float w = float((2 - abs(i)) * (2 - abs(j)));
      vec2 x = phasesToward(c, tc);
      sum += w * vec2(wrapHalf(x.x - xc.x, d), wrapHalf(x.y - xc.y, d));
      wsum += w;
    }
  vec2 x = xc + sum / wsum;
  x -= d * floor(x / d);
  imageStore(uDst, p, vec4(periodicS(x.x, d), periodicS(x.y, d), x));
}
