#version 450
#include "common.glsl"
// Coarse-to-fine stripe synthesis on stills, second step: the full-resolution grid from the
// half-resolution one (grid_coarse.comp), as the start of the full-resolution iterations.
// Each phase counts pixels along its pattern's direction (the normal n for x0, the tangent
// t for x1; stripe_match.comp), so full pixel p takes its coarse pixel's phase doubled and
// carried on along that direction from the coarse pixel's centre: exact for a regular
// grid, with no phase unwrapping between neighbours.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uCoarseGrid;   // nearest
layout(binding = 1) uniform sampler2D uCoarseField;  // nearest: the tangent the phases counted along
layout(rgba32f, binding = 0) uniform writeonly image2D uGrid;
uniform float uSpacing;  // d, the full resolution's
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= imageSize(uGrid).x || p.y >= imageSize(uGrid).y) return;
  ivec2 c = min(p / 2, textureSize(uCoarseGrid, 0) - 1);
  vec4 g = texel(uCoarseGrid, c);
  vec2 t = texel(uCoarseField, c).xy;
  vec2 n = vec2(-t.y, t.x);
  vec2 off = vec2(p) + 0.5 - (2.0 * vec2(c) + 1.0);  // from the coarse pixel's centre, full pixels
  float x0 = 2.0 * g.z + dot(off, n), x1 = 2.0 * g.w + dot(off, t);
  x0 -= uSpacing * floor(x0 / uSpacing);
  x1 -= uSpacing * floor(x1 / uSpacing);
  imageStore(uGrid, p, vec4(periodicS(x0, uSpacing), periodicS(x1, uSpacing), x0, x1));
}
