#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h), the variational refinement's solver: one
// red-black successive over-relaxation half-sweep of the normal equations that
// flow_vr_coeff.comp wrote,
//   (a11 + alpha sum w) du + a12 dv = b1 + alpha sum w (U_n + du_n - U),   (dv likewise)
// over the 4 neighbours n, w the mean of the two pixels' smoothness weights. Only the
// pixels of one colour ((x + y) % 2 == uColour) move, reading the other colour's, so the
// update in place has no race. The dispatch is half the frame's width: invocation i of a
// row takes that row's i-th pixel of the colour.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uFlow;  // nearest: U
layout(binding = 1) uniform sampler2D uCoefA; // nearest
layout(binding = 2) uniform sampler2D uCoefB; // nearest
layout(rg32f, binding = 0) uniform image2D uDelta;
uniform int uColour;
uniform float uAlpha;
uniform float uOmega;
void main() {
  ivec2 g = ivec2(gl_GlobalInvocationID.xy);
  ivec2 p = ivec2(2 * g.x + ((g.y + uColour) & 1), g.y);
  ivec2 size = imageSize(uDelta);
  if (p.x >= size.x || p.y >= size.y) return;
  vec4 A = texel(uCoefA, p);
  vec2 B = texel(uCoefB, p).xy;
  vec2 U = texel(uFlow, p).xy;
  vec2 d = imageLoad(uDelta, p).xy;
  vec2 s = vec2(0.0);
  float wsum = 0.0;
  const ivec2 nb[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  for (int i = 0; i < 4; ++i) {
    ivec2 q = p + nb[i];
    if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) continue;
    float w = uAlpha * 0.5 * (A.w + texel(uCoefA, q).w);
    s += w * (texel(uFlow, q).xy + imageLoad(uDelta, q).xy - U);
    wsum += w;
  }
  float du = (B.x - A.y * d.y + s.x) / (A.x + wsum);
  d.x = mix(d.x, du, uOmega);
  float dv = (B.y - A.y * d.x + s.y) / (A.z + wsum);
  d.y = mix(d.y, dv, uOmega);
  imageStore(uDelta, p, vec4(d, 0.0, 0.0));
}
