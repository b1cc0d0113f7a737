#version 450
#include "common.glsl"
// Jump flooding (Rong and Tan 2006), seeds: a cell holding a feature pixel stores that
// pixel's coordinates; other cells start empty (-1). A cell is one pixel (uScale 1) or a
// uScale x uScale block, which then keeps its first feature pixel in raster order
// (stills: Pipeline::floodCell).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uFeatures;   // kind * tangent (features.comp), or marks
layout(rg32f, binding = 0) uniform writeonly image2D uSeeds;
uniform int uScale;
uniform int uMarks;  // 1: the seeds are the grid's intersections, flagged in .z (intersections.comp)
// Seeds are stored in the whole picture's coordinates: this frame's top-left pixel there (tiles,
// pipeline/tiled.h; 0 for a whole picture and for the marks).
uniform ivec2 uOrigin;
bool seedAt(ivec2 p) {
  vec4 v = texel(uFeatures, p);
  return uMarks != 0 ? v.z > 0.5 : isFeature(v.xy);
}
void main() {
  ivec2 c = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uSeeds);
  if (c.x >= size.x || c.y >= size.y) return;
  ivec2 full = textureSize(uFeatures, 0);
  vec4 seed = vec4(-1.0);
  for (int j = uScale - 1; j >= 0; --j)
    for (int i = uScale - 1; i >= 0; --i) {
      ivec2 p = c * uScale + ivec2(i, j);
      if (p.x < full.x && p.y < full.y && seedAt(p)) seed = vec4(vec2(p + uOrigin), 0.0, 0.0);
    }
  imageStore(uSeeds, c, seed);
}
