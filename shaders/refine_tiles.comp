#version 450
#include "common.glsl"
// Video warm frames: the REFINE_TILE x REFINE_TILE tiles the masked stripe passes must
// run, as two lists with their indirect-dispatch group counts: tiles holding a block
// within REFINE_ROWS blocks of a flagged one (the row averages) and within REFINE_MARGIN
// (the match). The host resets both counts to (0, 1, 1) first.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uRefine;  // nearest: block distances (refine_dist.comp)
layout(std430, binding = 0) buffer RowTiles { uint rowGroups[4]; uvec2 rowTiles[]; };
layout(std430, binding = 1) buffer MatchTiles { uint matchGroups[4]; uvec2 matchTiles[]; };
uniform ivec2 uTiles;  // tiles across and down
void main() {
  ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (t.x >= uTiles.x || t.y >= uTiles.y) return;
  const int per = REFINE_TILE / REFINE_BLOCK;
  ivec2 bsize = textureSize(uRefine, 0);
  float best = 1e9;
  for (int j = 0; j < per; ++j)
    for (int i = 0; i < per; ++i) {
      ivec2 b = t * per + ivec2(i, j);
      if (b.x < bsize.x && b.y < bsize.y) best = min(best, texel(uRefine, b).r);
    }
  if (best <= float(REFINE_ROWS)) rowTiles[atomicAdd(rowGroups[0], 1u)] = uvec2(t);
  if (best <= float(REFINE_MARGIN)) matchTiles[atomicAdd(matchGroups[0], 1u)] = uvec2(t);
}
