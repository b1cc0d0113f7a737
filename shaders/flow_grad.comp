#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h): a pyramid level with its spatial gradient,
// (I, dI/dx, dI/dy), the derivative by the 3 x 3 Sobel operator over 8 (a derivative in
// intensity per pixel), edge pixels repeated. The patch search reads the reference
// frame's; the variational refinement also the other frame's.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;  // nearest, R32F
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  ivec2 last = size - 1;
  float v[9];
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) v[(j + 1) * 3 + i + 1] = texel(uSrc, clamp(p + ivec2(i, j), ivec2(0), last)).r;
  float gx = ((v[2] - v[0]) + 2.0 * (v[5] - v[3]) + (v[8] - v[6])) * 0.125;
  float gy = ((v[6] - v[0]) + 2.0 * (v[7] - v[1]) + (v[8] - v[2])) * 0.125;
  imageStore(uDst, p, vec4(v[4], gx, gy, 0.0));
}
