#version 450
#include "common.glsl"
// After the stripe passes: the grid error (phase_common.glsl) of every pixel that
// synthesis touched this frame (all of them on cold frames; on warm frames those the
// masked passes updated), as the reference refine_flags.comp measures later warps
// against. Kept pixels keep the reference warm_merge.comp warped to them.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;    // nearest: (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;   // nearest: unit tangent
layout(r32f, binding = 0) uniform image2D uRefErr;
uniform float uSpacing;
#include "scale_common.glsl"
#include "phase_common.glsl"
// Masked: the match's blocks only (refine_lists.comp), 16 blocks a group.
#include "refine_common.glsl"
void main() {
  ivec2 p = invocationPixel();
  ivec2 size = imageSize(uRefErr);
  if (p.x >= size.x || p.y >= size.y) return;
  if (blockDistance(p) > float(REFINE_MARGIN)) return;
  imageStore(uRefErr, p, vec4(gridError(p, size)));
}
