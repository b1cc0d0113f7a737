#version 450
#include "common.glsl"
#include "scale_common.glsl"
// Grid intersections (§6.4, §7.3): the local minima of sqrt(t0^2 + t1^2) over the 3 x 3
// neighbourhood (ties go to the pixel first in raster order, so a flat minimum gives one
// seed), and below d/4, where both patterns cross near the pixel. Written as a feature
// map (.z = 1) for the jump flooding, which gives each pixel its nearest intersection:
// the Voronoi cells of the tile mosaics and of the dot-shape enhancement. .xy holds the
// intersection's sub-pixel place, the dot centre the pixel's own phases put it at
// (render.comp: -(u0 n + u1 t) from the pixel centre), so that the enhancement's cells
// are centred where the dots are and not on the pixel lattice, which would move dots by
// whole pixels as a video's grid moves by fractions of one.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;   // (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;  // unit tangents
layout(rgba32f, binding = 0) uniform writeonly image2D uMarks;
uniform float uSpacing;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uMarks);
  if (p.x >= size.x || p.y >= size.y) return;
  float v = length(texel(uGrid, p).xy);
  bool minimum = v < 0.25 * uSpacing;
  for (int j = -1; j <= 1 && minimum; ++j)
    for (int i = -1; i <= 1; ++i) {
      ivec2 q = p + ivec2(i, j);
      if ((i == 0 && j == 0) || any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
      float w = length(texel(uGrid, q).xy);
      bool before = j < 0 || (j == 0 && i < 0);  // raster order
      if (w < v || (w == v && before)) { minimum = false; break; }
    }
  vec4 g = texel(uGrid, p);
  vec2 t = texel(uField, p).xy, n = vec2(-t.y, t.x);
  vec2 offset = -(wrapHalf(g.z, uSpacing) * n + wrapHalf(g.w, uSpacing) * t) * windowScale(p);
  imageStore(uMarks, p, vec4(minimum ? offset : vec2(0.0), minimum ? 1.0 : 0.0, 0.0));
}
