#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h): the refined flow, U + dU.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uFlow;   // nearest
layout(binding = 1) uniform sampler2D uDelta;  // nearest
layout(rg32f, binding = 0) uniform writeonly image2D uDst;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  imageStore(uDst, p, vec4(texel(uFlow, p).xy + texel(uDelta, p).xy, 0.0, 0.0));
}
