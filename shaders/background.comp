#version 450
#include "common.glsl"
// --background paper: flat or near-white regions are left white paper, as a hedcut
// artist leaves a studio backdrop, instead of fields of dots with wavy seams. A pixel
// whose neighbourhood (sigma = d) varies by less than a standard deviation of about
// 0.02 and is not dark (a flat black coat stays black), or whose tone is near white,
// takes tone 1, with soft ramps so the edge of a region does not make a seam. Only the primitives' tone changes: the feature lines,
// drawn on top, still show what lies inside such a region.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uStats;   // (local mean, local mean square)
layout(r16, binding = 0) uniform image2D uTone; // read-write
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uTone);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 s = texel(uStats, p).rg;
  float sd = sqrt(max(s.y - s.x * s.x, 0.0));
  float b = imageLoad(uTone, p).r;
  float flatness = (1.0 - smoothstep(0.012, 0.03, sd)) * smoothstep(0.3, 0.5, s.x);
  float white = smoothstep(0.88, 0.96, b);
  imageStore(uTone, p, vec4(mix(b, 1.0, max(flatness, white))));
}
