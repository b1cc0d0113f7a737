#version 450
#include "common.glsl"
// Warm start (video), after this frame's own field and cold grid start are in place:
//  - the field tensor is blended with its warped predecessor where the flow is valid,
//    so orientations do not flicker, and the field recomputed from the blend;
//  - the grid takes the warped previous grid where the flow is valid, and keeps the cold
//    start (S(distance), hash) at disoccluded pixels;
//  - t0 is re-anchored at this frame's FDoG line pixels: there it keeps the cold start,
//    S(distance to a feature pixel) = 0, so a grid line runs under every feature line as
//    in a cold start. Without it, lines that appear or move (a flickering line map) fall
//    beside the primitives instead of over them and add ink: on clips/city.mp4 the warm
//    output drifted to 80 of 255 against 86 cold (input 106); anchored, 87, with a lower
//    warping error too (docs/video.md).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uWarpedGrid;
layout(binding = 1) uniform sampler2D uWarpedTensor;
layout(binding = 2) uniform sampler2D uValid;
layout(rgba32f, binding = 0) uniform image2D uTensor;  // read-write: this frame's
layout(rg32f, binding = 1) uniform writeonly image2D uField;
layout(rg32f, binding = 2) uniform image2D uGrid;      // read-write: the cold start
layout(binding = 3) uniform sampler2D uFeatures;  // .z: kind, 1 = FDoG line pixel
uniform float uFieldBlend;  // weight of the previous frame's tensor
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uGrid);
  if (p.x >= size.x || p.y >= size.y) return;
  if (texel(uValid, p).r < 0.5) return;
  vec4 tensor = mix(imageLoad(uTensor, p), texel(uWarpedTensor, p), uFieldBlend);
  imageStore(uTensor, p, tensor);
  imageStore(uField, p, vec4(majorEigenvector(tensor.x, tensor.y, tensor.z), 0.0, 0.0));
  vec2 g = texel(uWarpedGrid, p).xy;
  float kind = texel(uFeatures, p).z;
  if (kind > 0.5 && kind < 1.5) g.x = imageLoad(uGrid, p).x;
  imageStore(uGrid, p, vec4(g, 0.0, 0.0));
}
