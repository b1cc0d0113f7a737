#version 450
#include "common.glsl"
// Primitive rendering (§6.1-6.3) and feature lines on top (§3). Per pixel, with tone
// b = T(p): dot radius s from §6.1 / Appendix B; where s > s_max, hatching of width
// h = d (1 - sqrt b) on the grid lines (§6.3 style mixing). Distances: d_s = |(t0, t1)|
// to the nearest dot centre, d_h = min(t0, t1) to the nearest grid line; a line of width
// h covers d_h < h / 2. Antialiasing band delta centred on each edge.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uTone;
layout(binding = 1) uniform sampler2D uGrid;
layout(binding = 2) uniform sampler2D uLines;
layout(r32f, binding = 0) uniform writeonly image2D uOut;
uniform float uSpacing;
uniform float uSMax;
uniform float uDelta;
uniform int uDotModel;   // 0 Appendix B, 1 exact clipped-disc area
uniform int uDrawLines;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uOut);
  if (p.x >= size.x || p.y >= size.y) return;
  float b = clamp(texel(uTone, p).r, 0.0, 1.0);
  vec2 g = texel(uGrid, p).xy;
  float s = dotRadius(b, uSpacing, uDotModel);
  float ink;
  if (s > uSMax) ink = lineCoverage(min(g.x, g.y), 0.5 * hatchWidth(b, uSpacing), uDelta);
  else ink = inkCoverage(length(g), s, uDelta);
  float v = 1.0 - ink;
  if (uDrawLines != 0) v = min(v, texel(uLines, p).r);
  imageStore(uOut, p, vec4(v));
}
