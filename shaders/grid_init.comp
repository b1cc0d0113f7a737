#version 450
#include "common.glsl"
#include "scale_common.glsl"
// Structure grid start (§5.2): t0 = S(distance to the nearest feature pixel), by jump
// flooding; t1 from a seeded hash in [0, d/2]. Without any feature pixel, t0 is hashed
// too. The seeds may be per uSeedScale x uSeedScale block (stills: Pipeline::floodCell): the
// distance is still measured exactly, from this pixel to its block's seed, and is 0 at
// every feature pixel itself (which warm_merge.comp relies on at line pixels).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSeeds;
layout(binding = 1) uniform sampler2D uFeatures;   // kind * tangent (features.comp)
layout(rgba32f, binding = 0) uniform writeonly image2D uGrid;  // (t0, t1, x0, x1)
uniform float uSpacing;
uniform uint uSeed;
uniform int uSeedScale;
// This frame's top-left pixel in the whole picture (tiles, pipeline/tiled.h): seeds and the
// hash are in picture coordinates.
uniform ivec2 uOrigin;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uGrid);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 s = texel(uSeeds, p / uSeedScale).xy;
  vec4 g = hashedGridStart(p + uOrigin, uSeed, uSpacing);
  if (s.x >= 0.0) {
    float dist = isFeature(texel(uFeatures, p).xy) ? 0.0 : length(s - vec2(p + uOrigin)) / windowScale(p);  // in phase units
    g.x = g.z = periodicS(dist, uSpacing);
  }
  // Phases: the start has no side of the grid line, so x = t (synthesis sets them).
  imageStore(uGrid, p, g);
}
