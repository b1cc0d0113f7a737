#version 450
#include "common.glsl"
// One jump-flooding step of size k: keep the nearest of the seeds known at the 9 cells
// c + {-k, 0, k}^2. Seeds are pixel coordinates; distances are measured from the cell's
// centre in pixels (the pixel itself when a cell is one pixel, uScale 1).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;
layout(rg32f, binding = 0) uniform writeonly image2D uDst;
uniform int uStep;
uniform int uScale;
uniform ivec2 uOrigin;  // the seeds' coordinates are the whole picture's (jfa_init.comp)
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 best = texel(uSrc, p).xy;
  vec2 pf = (vec2(p) + 0.5) * float(uScale) - 0.5 + vec2(uOrigin);
  float bestD = best.x < 0.0 ? 1e30 : dot(best - pf, best - pf);
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      if (i == 0 && j == 0) continue;
      ivec2 q = p + ivec2(i, j) * uStep;
      if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) continue;
      vec2 s = texel(uSrc, q).xy;
      if (s.x < 0.0) continue;
      float d2 = dot(s - pf, s - pf);
      // Ties go to the smaller seed index so the result does not depend on visit order.
      if (d2 < bestD || (d2 == bestD && (s.y < best.y || (s.y == best.y && s.x < best.x)))) {
        bestD = d2;
        best = s;
      }
    }
  imageStore(uDst, p, vec4(best, 0.0, 0.0));
}
