// Video warm frames carry the line passes' results (ETF, FDoG, feature map) in the 16 x 16
// blocks where the tone map T did not change since they were last computed
// (carry_detect.comp, pipeline/carry_stage.cpp): each such pass then runs one work group
// (16 x 16, a block) for each block of a list, those within its margin of a changed block,
// and the others keep what they hold. Listing them rather than returning early in the
// others: on llvmpipe a group that returns at once still costs a good part of a working
// one's time (docs/video.md, item 12).
// uCarryListed 0: the groups cover the frame as gl_GlobalInvocationID does.
layout(std430, binding = 6) readonly buffer CarryList { uint carryBlocks[]; };  // x | y << 16
uniform int uCarryListed;
ivec2 carryBlock() {
  if (uCarryListed == 0) return ivec2(gl_WorkGroupID.xy);
  uint b = carryBlocks[gl_WorkGroupID.x];
  return ivec2(int(b & 0xFFFFu), int(b >> 16));
}
// This invocation's pixel (the first of its run, common.glsl).
ivec2 carryPixel() { return carryBlock() * 16 + ivec2(gl_LocalInvocationID.xy) * kRunExtent; }
