#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h), DIS's densification (Kroeger et al. 2016, §2.2):
// a pixel's flow is the mean of the flows of the patches that cover it, each weighted by
// 1 / max(1, |I1(x + u_k) - I0(x)|), so that a patch whose match does not fit this pixel
// (across a motion boundary) counts less.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uI0;       // nearest: (I, Ix, Iy) of the reference
layout(binding = 1) uniform sampler2D uI1;       // bilinear: the other frame (.r)
layout(binding = 2) uniform sampler2D uPatches;  // nearest: each patch's flow
layout(rg32f, binding = 0) uniform writeonly image2D uFlow;
#ifndef PATCH
#define PATCH 8
#endif
uniform int uStride;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uFlow);
  if (p.x >= size.x || p.y >= size.y) return;
  ivec2 count = textureSize(uPatches, 0);
  vec2 invSize = 1.0 / vec2(size);
  float i0 = texel(uI0, p).r;
  // Patches k with origin min(k s, size - PATCH) <= p < origin + PATCH.
  ivec2 k0 = max((p - PATCH + uStride) / uStride, ivec2(0));
  ivec2 k1 = min(p / uStride + 1, count - 1);
  vec2 sum = vec2(0.0);
  float wsum = 0.0;
  for (int ky = k0.y; ky <= k1.y; ++ky)
    for (int kx = k0.x; kx <= k1.x; ++kx) {
      ivec2 o = min(ivec2(kx, ky) * uStride, size - PATCH);
      if (any(lessThan(p, o)) || any(greaterThanEqual(p, o + PATCH))) continue;
      vec2 u = texel(uPatches, ivec2(kx, ky)).xy;
      float diff = texture(uI1, (vec2(p) + 0.5 + u) * invSize).r - i0;
      float w = 1.0 / max(1.0, abs(diff));
      sum += w * u;
      wsum += w;
    }
  imageStore(uFlow, p, vec4(wsum > 0.0 ? sum / wsum : vec2(0.0), 0.0, 0.0));
}
