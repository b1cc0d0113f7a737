// Video warm frames update only the pixels near those whose warped grid the refine pass
// flagged (shaders/refine_flags.comp): uRefine holds, per REFINE_BLOCK x REFINE_BLOCK
// block, the Chebyshev distance in blocks to the nearest flagged block. Flagged blocks
// take the match; the blocks around them (distance <= REFINE_MARGIN) move only part of
// the way, so the kept grid around them pulls the new part into phase; the rest is kept.
uniform int uMasked;
layout(binding = 3) uniform sampler2D uRefine;
// The tiles of a masked pass (refine_tiles.comp), dispatched indirectly, a group a tile.
layout(std430, binding = 2) readonly buffer RefineTiles { uint tileGroups[4]; uvec2 tiles[]; };
ivec2 invocationPixel() {
  if (uMasked == 0) return ivec2(gl_GlobalInvocationID.xy);
  return ivec2(tiles[gl_WorkGroupID.x] * uvec2(REFINE_TILE)) + ivec2(gl_LocalInvocationID.xy);
}
float blockDistance(ivec2 p) { return uMasked != 0 ? texel(uRefine, p / REFINE_BLOCK).r : 0.0; }
// Per block, the match's weight (refine_dist.comp): 1 where a disocclusion or the refresh
// is near, less where only a rise of the error is.
layout(binding = 4) uniform sampler2D uRefineStrength;
float blockStrength(ivec2 p) { return uMasked != 0 ? texel(uRefineStrength, p / REFINE_BLOCK).r : 1.0; }
// Weight of the match at a pixel whose block lies `dist` blocks from a flagged one: 1 in
// flagged blocks, falling linearly to 0 past the margin.
float refineWeight(float dist) { return clamp(1.0 - dist / float(REFINE_MARGIN + 1), 0.0, 1.0); }
