#version 450
#include "common.glsl"
// Video warm frames: per block, the Chebyshev distance in blocks to the nearest block
// refine_flags.comp flagged, up to REFINE_ROWS + 1 (far). The stripe passes read it
// (refine_common.glsl): flagged blocks are synthesised again, the margin around them
// moves part of the way, and rows are averaged only as far as those pixels' windows read.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uFlags;  // nearest, 1 = flagged
layout(r32f, binding = 0) uniform writeonly image2D uDist;
// The match's weight there: the strongest flag within REFINE_MARGIN blocks.
layout(r32f, binding = 1) uniform writeonly image2D uStrength;
void main() {
  ivec2 b = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDist);
  if (b.x >= size.x || b.y >= size.y) return;
  const int reach = REFINE_ROWS + 1;
  int best = reach;
  float strength = 0.0;
  for (int j = -REFINE_ROWS; j <= REFINE_ROWS; ++j)
    for (int i = -REFINE_ROWS; i <= REFINE_ROWS; ++i) {
      ivec2 c = b + ivec2(i, j);
      if (c.x < 0 || c.y < 0 || c.x >= size.x || c.y >= size.y) continue;
      float f = texel(uFlags, c).r;
      if (f <= 0.0) continue;
      int dist = max(abs(i), abs(j));
      best = min(best, dist);
      if (dist <= REFINE_MARGIN) strength = max(strength, f);
    }
  imageStore(uDist, b, vec4(float(best)));
  imageStore(uStrength, b, vec4(strength));
}
