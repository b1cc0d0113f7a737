#version 450
#include "common.glsl"
// Warm start (video): the previous frame's structure grid and field tensors, warped into
// this frame along the backward optical flow (p in this frame came from p + B(p)).
//
// t0 and t1 are folded distances, t = S(phase), so plain bilinear blending of the four
// taps goes wrong next to a fold: two taps 0.3 and 0.7 on either side of a grid line
// blend to 0.5 where the true value is about 0.2. Each pattern varies along a known
// direction with slope 1 (t0 along the previous normal, t1 along the previous tangent),
// so the four taps are first unfolded onto one linear branch of S, relative to the tap
// nearest the sample point: for each tap, of its three unfoldings t, -t and d - t, the
// one closest to t_ref +- (direction . offset) is taken, under whichever slope sign fits
// the four taps better. The unfolded values are blended and folded back with S.
// Occluded pixels (mask 0) are left to the cold start.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uPrevGrid;    // nearest
layout(binding = 1) uniform sampler2D uPrevTensor;  // bilinear
layout(binding = 2) uniform sampler2D uFlow;        // nearest: backward flow, pixels
layout(binding = 3) uniform sampler2D uValid;       // nearest: 1 where the flow is consistent
layout(rg32f, binding = 0) uniform writeonly image2D uWarpedGrid;
layout(rgba32f, binding = 1) uniform writeonly image2D uWarpedTensor;
uniform float uSpacing;

float unfoldedBlend(vec4 taps, vec2 f, vec2 dir, int ref) {
  // Tap order: (0,0), (1,0), (0,1), (1,1) around the sample; f = fractional position.
  vec2 offs[4] = vec2[4](vec2(0, 0), vec2(1, 0), vec2(0, 1), vec2(1, 1));
  float d = uSpacing;
  float bestErr = 1e30;
  vec4 bestU = taps;
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    vec4 u;
    float err = 0.0;
    for (int k = 0; k < 4; ++k) {
      float predicted = taps[ref] + float(sgn) * dot(dir, offs[k] - offs[ref]);
      float c0 = taps[k], c1 = -taps[k], c2 = d - taps[k];
      float e0 = abs(c0 - predicted), e1 = abs(c1 - predicted), e2 = abs(c2 - predicted);
      float c = c0, e = e0;
      if (e1 < e) { c = c1; e = e1; }
      if (e2 < e) { c = c2; e = e2; }
      u[k] = c;
      err += e * e;
    }
    if (err < bestErr) { bestErr = err; bestU = u; }
  }
  float top = mix(bestU[0], bestU[1], f.x), bottom = mix(bestU[2], bestU[3], f.x);
  return periodicS(mix(top, bottom, f.y), d);
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uWarpedGrid);
  if (p.x >= size.x || p.y >= size.y) return;
  if (texel(uValid, p).r < 0.5) {
    imageStore(uWarpedGrid, p, vec4(0.0));
    imageStore(uWarpedTensor, p, vec4(0.0));
    return;
  }
  vec2 q = vec2(p) + texel(uFlow, p).xy;  // source position, pixel-centre units
  vec2 base = floor(q);
  vec2 f = q - base;
  ivec2 b = ivec2(base);
  ivec2 taps[4] = ivec2[4](b, b + ivec2(1, 0), b + ivec2(0, 1), b + ivec2(1, 1));
  vec4 t0, t1;
  for (int k = 0; k < 4; ++k) {
    vec2 g = texel(uPrevGrid, clamp(taps[k], ivec2(0), size - 1)).xy;
    t0[k] = g.x;
    t1[k] = g.y;
  }
  int ref = (f.x < 0.5 ? 0 : 1) + (f.y < 0.5 ? 0 : 2);
  vec2 uv = (q + 0.5) / vec2(size);
  vec4 tensor = texture(uPrevTensor, uv);
  vec2 tang = majorEigenvector(tensor.x, tensor.y, tensor.z);
  vec2 norm = vec2(-tang.y, tang.x);
  float w0 = unfoldedBlend(t0, f, norm, ref);
  float w1 = unfoldedBlend(t1, f, tang, ref);
  imageStore(uWarpedGrid, p, vec4(w0, w1, 0.0, 0.0));
  imageStore(uWarpedTensor, p, tensor);
}
