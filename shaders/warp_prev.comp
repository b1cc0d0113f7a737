#version 450
#include "common.glsl"
// Warm start (video): the previous frame's field tensors, warped into this frame along
// the backward optical flow (p in this frame came from p + B(p)), bilinear. The grid is
// warped in warm_merge.comp, once this frame's field is known. Occluded pixels (mask 0)
// are left to the cold start.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 1) uniform sampler2D uPrevTensor;  // bilinear
layout(binding = 2) uniform sampler2D uFlow;        // nearest: backward flow, pixels
layout(binding = 3) uniform sampler2D uValid;       // nearest: 1 where the flow is consistent
layout(rgba32f, binding = 1) uniform writeonly image2D uWarpedTensor;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uWarpedTensor);
  if (p.x >= size.x || p.y >= size.y) return;
  if (texel(uValid, p).r < 0.5) {
    imageStore(uWarpedTensor, p, vec4(0.0));
    return;
  }
  vec2 q = vec2(p) + texel(uFlow, p).xy;  // source position, pixel-centre units
  imageStore(uWarpedTensor, p, texture(uPrevTensor, (q + 0.5) / vec2(size)));
}
