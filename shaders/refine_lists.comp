#version 450
#include "common.glsl"
// Video warm frames: the REFINE_BLOCK x REFINE_BLOCK blocks the masked stripe passes must
// run, as two lists with their indirect-dispatch group counts: blocks within REFINE_ROWS
// blocks of a flagged one (the row averages) and within REFINE_MARGIN (the match). A work
// group of the masked passes takes REFINE_GROUP_BLOCKS consecutive entries
// (refine_common.glsl), so the group count is the list's length over that, rounded up,
// and the length itself goes to the fourth word, which the dispatch does not read. The
// host resets both headers to (0, 1, 1, 0) first. The lists' order follows the atomics
// and changes from run to run; every pixel's result does not depend on it.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uRefine;  // nearest: block distances (refine_dist.comp)
layout(std430, binding = 0) buffer RowBlocks { uint rowHeader[4]; uvec2 rowBlocks[]; };
layout(std430, binding = 1) buffer MatchBlocks { uint matchHeader[4]; uvec2 matchBlocks[]; };
void main() {
  ivec2 b = ivec2(gl_GlobalInvocationID.xy);
  ivec2 bsize = textureSize(uRefine, 0);
  if (b.x >= bsize.x || b.y >= bsize.y) return;
  float dist = texel(uRefine, b).r;
  if (dist <= float(REFINE_ROWS)) {
    uint i = atomicAdd(rowHeader[3], 1u);
    rowBlocks[i] = uvec2(b);
    if (i % uint(REFINE_GROUP_BLOCKS) == 0u) atomicAdd(rowHeader[0], 1u);
  }
  if (dist <= float(REFINE_MARGIN)) {
    uint i = atomicAdd(matchHeader[3], 1u);
    matchBlocks[i] = uvec2(b);
    if (i % uint(REFINE_GROUP_BLOCKS) == 0u) atomicAdd(matchHeader[0], 1u);
  }
}
