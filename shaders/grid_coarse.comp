#version 450
#include "common.glsl"
// Coarse-to-fine stripe synthesis on stills (issue 12; docs/method.md §6), first step: the
// grid start and the field at half the resolution, for a synthesis at spacing d/2 and
// radius r/2 (stripe_*.comp#coarse). Coarse pixel c takes full pixel 2c, nearest (a
// tangent's sign is arbitrary, so four of them cannot be averaged), and its folds and
// phases are halved: S(x; d) / 2 = S(x / 2; d / 2), so the start keeps its distances.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;   // (t0, t1, x0, x1), nearest
layout(binding = 1) uniform sampler2D uField;  // unit tangent, nearest
layout(rgba32f, binding = 0) uniform writeonly image2D uCoarseGrid;
layout(rg16_snorm, binding = 1) uniform writeonly image2D uCoarseField;
void main() {
  ivec2 c = ivec2(gl_GlobalInvocationID.xy);
  if (c.x >= imageSize(uCoarseGrid).x || c.y >= imageSize(uCoarseGrid).y) return;
  ivec2 q = min(2 * c, textureSize(uGrid, 0) - 1);
  imageStore(uCoarseGrid, c, 0.5 * texel(uGrid, q));
  imageStore(uCoarseField, c, texel(uField, q));
}
