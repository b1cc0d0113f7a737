#version 450
#include "common.glsl"
// After the stripe passes: the grid error (phase_common.glsl) of every pixel that
// synthesis touched this frame (all of them on cold frames; on warm frames those the
// masked passes updated), as the reference refine_flags.comp measures later warps
// against. Kept pixels keep the reference warm_merge.comp warped to them.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;    // nearest: (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;   // nearest: unit tangent
layout(binding = 2) uniform sampler2D uRefine;  // nearest: block distances (refine_dist.comp)
layout(r32f, binding = 0) uniform image2D uRefErr;
uniform float uSpacing;
uniform int uMasked;
// Masked: only the match's tiles (refine_tiles.comp), a group a tile.
layout(std430, binding = 2) readonly buffer RefineTiles { uint tileGroups[4]; uvec2 tiles[]; };
#include "phase_common.glsl"
void main() {
  ivec2 p = uMasked == 0 ? ivec2(gl_GlobalInvocationID.xy)
                         : ivec2(tiles[gl_WorkGroupID.x] * uvec2(REFINE_TILE)) + ivec2(gl_LocalInvocationID.xy);
  ivec2 size = imageSize(uRefErr);
  if (p.x >= size.x || p.y >= size.y) return;
  if (uMasked != 0 && texel(uRefine, p / REFINE_BLOCK).r > float(REFINE_MARGIN)) return;
  imageStore(uRefErr, p, vec4(gridError(p, size)));
}
