#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h), the image pyramid: one level down, each pixel
// the mean of the 2 x 2 pixels above it (an area average, as cv::resize's INTER_AREA at
// one half), the last row or column repeated where the finer side is odd.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;  // nearest
layout(r32f, binding = 0) uniform writeonly image2D uDst;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  ivec2 last = textureSize(uSrc, 0) - 1;
  ivec2 q = 2 * p;
  float s = texel(uSrc, min(q, last)).r + texel(uSrc, min(q + ivec2(1, 0), last)).r +
            texel(uSrc, min(q + ivec2(0, 1), last)).r + texel(uSrc, min(q + ivec2(1, 1), last)).r;
  imageStore(uDst, p, vec4(0.25 * s));
}
