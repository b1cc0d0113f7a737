#version 450
#include "common.glsl"
// Tile mosaics (§7.3): every pixel adds itself and its input colour to its Voronoi cell,
// the cell of its nearest grid intersection (the jump flooding's seed), so that each cell
// knows its pixel count N and its mean colour. And where a pixel borders another cell, the
// edge between the two, in the cell's tile frame (its seed, the field there), bounds how
// large a square about the seed stays inside the cell: the smallest such L-infinity
// distance is the cell's inscribed half-side, so that a deformed cell's tile does not
// reach into its neighbour's, where sqrt(N) alone would.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSeeds;  // nearest intersection, pixel coordinates
layout(binding = 1) uniform sampler2D uRgb;
layout(binding = 2) uniform sampler2D uField;  // unit tangents
layout(std430, binding = 0) buffer Cells { uvec4 cells[]; };  // (N, sum r, sum g, sum b) per seed pixel
layout(std430, binding = 1) buffer Inscribed { uint inscribed[]; };  // float bits, per seed pixel
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = textureSize(uSeeds, 0);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 s = texel(uSeeds, p).xy;
  if (s.x < 0.0) return;
  uint idx = uint(s.y) * uint(size.x) + uint(s.x);
  uvec3 c = uvec3(round(texel(uRgb, p).rgb * 255.0));
  atomicAdd(cells[idx].x, 1u);
  atomicAdd(cells[idx].y, c.r);
  atomicAdd(cells[idx].z, c.g);
  atomicAdd(cells[idx].w, c.b);
  vec2 t = texel(uField, ivec2(s)).xy, n = vec2(-t.y, t.x);
  const ivec2 steps[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  for (int k = 0; k < 4; ++k) {
    ivec2 q = p + steps[k];
    if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
    if (texel(uSeeds, q).xy == s) continue;
    vec2 edge = 0.5 * vec2(p + q) - s;  // the edge's midpoint from the seed (both pixel centres)
    float linf = max(abs(dot(edge, t)), abs(dot(edge, n)));
    atomicMin(inscribed[idx], floatBitsToUint(linf));  // positive floats order as their bits
  }
}
