#version 450
#include "common.glsl"
// Video warm frames: which parts of the warped grid to refine (docs/video.md). The stripe
// update does not leave a good warped grid where it is (the warped grid is not one of its
// fixed points, so every iteration re-phases it a little, frame after frame: jitter), so
// the warped grid is kept wherever the warp has not spoilt it, and only the rest is
// synthesised again. A synthesised grid is not perfect either (its dislocations, bent
// stripes), and those are kept, moving with the picture: what counts is how much worse
// each pixel's grid is now than when it was last synthesised. refine_ref.comp stores
// that error (phase_common.glsl's gridError) for every pixel synthesis touched, and
// warm_merge.comp warps it with the grid. A block is flagged where any of its pixels has
// no valid flow (its grid is the cold start), or where the warp has stretched, sheared,
// turned or folded its stripes: the block's mean rise of the error over that reference
// exceeds uThreshold (phase per pixel). A block where any pixel's source lies past the
// frame's edge (content entering; warm_merge.comp carried the grid's phases on past the
// edge) is refined like a rise, damped: the continued lattice is a good start, not a
// grid the match has seen, and at full weight the match re-phased it from scratch
// every frame (on a static camera, flow noise points a frame's edge pixels outside half
// the time; kept undamped there, the edge's grid crept along the noise and lost tone:
// docs/coherence.md). One invocation per REFINE_BLOCK x REFINE_BLOCK block.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uGrid;    // nearest: (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;   // nearest: unit tangent
layout(binding = 2) uniform sampler2D uValid;   // nearest: 1 where the flow is consistent
layout(binding = 3) uniform sampler2D uRefErr;  // nearest: the error when last synthesised
layout(binding = 4) uniform sampler2D uFlow;    // nearest: backward flow, pixels
layout(r32f, binding = 0) uniform writeonly image2D uFlags;
uniform float uSpacing;
uniform float uThreshold;
// Blocks flagged only because their error rose (their flow is valid, the warped grid
// roughly right) may be synthesised damped, at this weight of the match per iteration,
// to ease back into a good grid over a few frames instead of popping in one
// (docs/coherence.md has what it trades). Disocclusions and the refresh take the full match.
uniform float uRiseWeight;
// A slow refresh: every warm frame also refines one tile of blocks in uRefreshPeriod, a different
// one each frame (none when 0), so that each block is synthesised again, pulled into phase
// by the kept grid around it, once a period: the resampling of many warps otherwise wears
// a kept lattice's regularity down over hundreds of frames.
uniform int uRefreshPeriod;
uniform int uRefreshPhase;
#include "scale_common.glsl"
#include "phase_common.glsl"

void main() {
  ivec2 blk = ivec2(gl_GlobalInvocationID.xy);
  ivec2 bsize = imageSize(uFlags);
  if (blk.x >= bsize.x || blk.y >= bsize.y) return;
  ivec2 size = textureSize(uGrid, 0);
  bool invalid = false, past = false;
  float rise = 0.0;
  int n = 0;
  for (int j = 0; j < REFINE_BLOCK; ++j)
    for (int i = 0; i < REFINE_BLOCK; ++i) {
      ivec2 p = blk * REFINE_BLOCK + ivec2(i, j);
      if (p.x >= size.x || p.y >= size.y) continue;
      if (texel(uValid, p).r < 0.5) invalid = true;
      vec2 q = vec2(p) + texel(uFlow, p).xy;
      if (any(lessThan(q, vec2(0.0))) || any(greaterThan(q, vec2(size - 1)))) past = true;
      rise += max(gridError(p, size) - texel(uRefErr, p).r, 0.0);
      ++n;
    }
  // The refresh takes kRefreshTile x kRefreshTile blocks at a time: isolated blocks would
  // each pull their dilated rows region (7 x 7 blocks) into the masked passes, and so
  // nearly every block.
  const int kRefreshTile = 4;
  ivec2 tile = blk / kRefreshTile;
  bool refresh = uRefreshPeriod > 0 && (tile.x + 7 * tile.y + uRefreshPhase) % uRefreshPeriod == 0;
  float flag = invalid || refresh ? 1.0 : past || rise > uThreshold * float(max(n, 1)) ? uRiseWeight : 0.0;
  imageStore(uFlags, blk, vec4(flag));
}
