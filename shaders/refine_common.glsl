// Video warm frames update only the pixels near those whose warped grid the refine pass
// flagged (shaders/refine_flags.comp): uRefine holds, per REFINE_BLOCK x REFINE_BLOCK
// block, the Chebyshev distance in blocks to the nearest flagged block. Flagged blocks
// take the match; the blocks around them (distance <= REFINE_MARGIN) move only part of
// the way, so the kept grid around them pulls the new part into phase; the rest is kept.
uniform int uMasked;
layout(binding = 3) uniform sampler2D uRefine;
// The blocks of a masked pass (refine_lists.comp), dispatched indirectly, 16 blocks a
// work group of 16 x 16: invocation i of a group takes pixel i % 16 of the group's block
// i / 16, so each SIMD row of invocations reads neighbouring pixels. Invocations past the
// list's end (the last group's) get a pixel outside every image, which every pass's bounds
// test turns away.
#if REFINE_GROUP_BLOCKS * REFINE_BLOCK * REFINE_BLOCK != 256
#error "a masked pass's 16 x 16 work group must hold REFINE_GROUP_BLOCKS blocks exactly"
#endif
layout(std430, binding = 2) readonly buffer RefineBlocks { uint blockHeader[4]; uvec2 blocks[]; };
ivec2 invocationPixel() {
  if (uMasked == 0) return ivec2(gl_GlobalInvocationID.xy);
  const uint perBlock = uint(REFINE_BLOCK * REFINE_BLOCK);
  uint i = gl_WorkGroupID.x * uint(REFINE_GROUP_BLOCKS) + gl_LocalInvocationIndex / perBlock;
  if (i >= blockHeader[3]) return ivec2(1 << 30);
  uint k = gl_LocalInvocationIndex % perBlock;
  return ivec2(blocks[i]) * REFINE_BLOCK + ivec2(k % uint(REFINE_BLOCK), k / uint(REFINE_BLOCK));
}
float blockDistance(ivec2 p) { return uMasked != 0 ? texel(uRefine, p / REFINE_BLOCK).r : 0.0; }
// Per block, the match's weight (refine_dist.comp): 1 where a disocclusion or the refresh
// is near, less where only a rise of the error is.
layout(binding = 4) uniform sampler2D uRefineStrength;
float blockStrength(ivec2 p) { return uMasked != 0 ? texel(uRefineStrength, p / REFINE_BLOCK).r : 1.0; }
// Weight of the match at a pixel whose block lies `dist` blocks from a flagged one: 1 in
// flagged blocks, falling linearly to 0 past the margin.
float refineWeight(float dist) { return clamp(1.0 - dist / float(REFINE_MARGIN + 1), 0.0, 1.0); }
