#version 450
#include "common.glsl"
#include "carry_common.glsl"
// The line map, antialiased: a pixel's white share is the share of its footprint on the
// non-line side of the contour m = 0 of the FDoG margin (fdog_flow.comp). The contour is
// taken as straight across the pixel, its direction from the central differences of m,
// its crossings of the axes from linear interpolation between the pixel and a neighbour
// of the other sign (which, unlike m / |grad m|, holds at a thin line's ridge, where the
// gradient vanishes). A thresholded map moves a line by whole pixels as the picture moves
// by fractions of one, and the jumps show on video as flicker of the lines; this one
// keeps a line's ink while it moves, like the primitives' exact coverage (render.comp).
// Output: (white share, H).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uMargin;  // (m, H), nearest
layout(rg16f, binding = 0) uniform writeonly image2D uLines;
void main() {
  ivec2 p = carryPixel();
  ivec2 size = imageSize(uLines);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 c = texel(uMargin, p).rg;
  float l = texel(uMargin, clamp(p - ivec2(1, 0), ivec2(0), size - 1)).r;
  float r = texel(uMargin, clamp(p + ivec2(1, 0), ivec2(0), size - 1)).r;
  float d = texel(uMargin, clamp(p - ivec2(0, 1), ivec2(0), size - 1)).r;
  float u = texel(uMargin, clamp(p + ivec2(0, 1), ivec2(0), size - 1)).r;
  bool line = c.r < 0.0;
  // The nearest crossing along x and along y, in pixels (2: none within one pixel).
  float tx = 2.0, ty = 2.0;
  if ((l < 0.0) != line) tx = min(tx, c.r / (c.r - l));
  if ((r < 0.0) != line) tx = min(tx, c.r / (c.r - r));
  if ((d < 0.0) != line) ty = min(ty, c.r / (c.r - d));
  if ((u < 0.0) != line) ty = min(ty, c.r / (c.r - u));
  vec2 g = vec2(r - l, u - d);
  float gl = length(g);
  vec2 n = gl > 1e-9 ? g / gl : vec2(1.0, 0.0);
  // The contour's distance from the centre: through both crossings, or through one along
  // the gradient's direction; none within a pixel leaves the whole footprint on one side.
  float dist;
  if (tx < 2.0 && ty < 2.0) dist = tx * ty / sqrt(tx * tx + ty * ty);
  else if (tx < 2.0) dist = tx * abs(n.x);
  else if (ty < 2.0) dist = ty * abs(n.y);
  else dist = 2.0;
  float white = squareCdf(line ? -dist : dist, n, 1.0);
  imageStore(uLines, p, vec4(white, c.g, 0.0, 0.0));
}
