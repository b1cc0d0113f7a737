#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h), the variational refinement after each level's
// densification (Kroeger et al. 2016, §2.3, after Brox et al. 2004): an increment dU to the
// dense flow U minimising, per pixel,
//   delta Psi((Iz + Ix du + Iy dv)^2)                                  brightness constancy
// + gamma Psi((Ixz + Ixx du + Ixy dv)^2 + (Iyz + Ixy du + Iyy dv)^2)   gradient constancy
// + alpha Psi(|grad(U + dU)|^2)                                        smoothness,
// Psi(s^2) = sqrt(s^2 + eps^2), linearised about U (the other frame sampled at x + U once a
// level). Each constancy term is normalised by its gradient's square plus zeta^2 (Zimmer et
// al. 2011, as EpicFlow's refinement does): the residual then reads as a displacement in
// pixels, so the weights mean the same at any contrast, and a flat patch, whose gradient
// is the image noise, counts little. This pass is one fixed-point step: it evaluates the robust weights Psi' at the
// current dU and writes the normal equations' coefficients that flow_vr_sor.comp solves.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uI0;    // nearest: (I, Ix, Iy) of the reference
layout(binding = 1) uniform sampler2D uI1;    // bilinear: (I, Ix, Iy) of the other frame
layout(binding = 2) uniform sampler2D uFlow;  // nearest: U
layout(binding = 3) uniform sampler2D uDelta; // nearest: dU
layout(rgba32f, binding = 0) uniform writeonly image2D uCoefA;  // (a11, a12, a22, Psi'_S)
layout(rg32f, binding = 1) uniform writeonly image2D uCoefB;    // (b1, b2)
uniform float uDeltaW, uGammaW;
uniform float uZeta2;  // zeta^2, (intensity / px)^2
const float kEps2 = 1e-6;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uCoefA);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 invSize = 1.0 / vec2(size);
  vec4 i0 = texel(uI0, p);
  vec2 U = texel(uFlow, p).xy;
  vec2 d = texel(uDelta, p).xy;
  vec2 x = (vec2(p) + 0.5 + U) * invSize;
  vec3 w = texture(uI1, x).rgb;
  vec2 gxp = texture(uI1, x + vec2(invSize.x, 0.0)).gb, gxm = texture(uI1, x - vec2(invSize.x, 0.0)).gb;
  vec2 gyp = texture(uI1, x + vec2(0.0, invSize.y)).gb, gym = texture(uI1, x - vec2(0.0, invSize.y)).gb;
  float Iz = w.r - i0.r;
  float Ix = 0.5 * (w.g + i0.g), Iy = 0.5 * (w.b + i0.b);
  float Ixz = w.g - i0.g, Iyz = w.b - i0.b;
  float Ixx = 0.5 * (gxp.x - gxm.x), Iyy = 0.5 * (gyp.y - gym.y);
  float Ixy = 0.25 * ((gyp.x - gym.x) + (gxp.y - gxm.y));
  float nI = 1.0 / (Ix * Ix + Iy * Iy + uZeta2);
  float nGx = 1.0 / (Ixx * Ixx + Ixy * Ixy + uZeta2), nGy = 1.0 / (Ixy * Ixy + Iyy * Iyy + uZeta2);
  float eI = Iz + Ix * d.x + Iy * d.y;
  float eGx = Ixz + Ixx * d.x + Ixy * d.y, eGy = Iyz + Ixy * d.x + Iyy * d.y;
  float pI = uDeltaW * nI * inversesqrt(eI * eI * nI + kEps2);
  float pG = uGammaW * inversesqrt(eGx * eGx * nGx + eGy * eGy * nGy + kEps2);
  // Smoothness of the total flow, by forward differences (zero past the last pixel).
  ivec2 last = size - 1;
  vec2 F = U + d;
  ivec2 px = min(p + ivec2(1, 0), last), py = min(p + ivec2(0, 1), last);
  vec2 Fx = texel(uFlow, px).xy + texel(uDelta, px).xy - F;
  vec2 Fy = texel(uFlow, py).xy + texel(uDelta, py).xy - F;
  float pS = inversesqrt(dot(Fx, Fx) + dot(Fy, Fy) + kEps2);
  float gx = pG * nGx, gy = pG * nGy;
  float a11 = pI * Ix * Ix + gx * Ixx * Ixx + gy * Ixy * Ixy;
  float a12 = pI * Ix * Iy + gx * Ixx * Ixy + gy * Ixy * Iyy;
  float a22 = pI * Iy * Iy + gx * Ixy * Ixy + gy * Iyy * Iyy;
  float b1 = -(pI * Ix * Iz + gx * Ixx * Ixz + gy * Ixy * Iyz);
  float b2 = -(pI * Iy * Iz + gx * Ixy * Ixz + gy * Iyy * Iyz);
  imageStore(uCoefA, p, vec4(a11, a12, a22, pS));
  imageStore(uCoefB, p, vec4(b1, b2, 0.0, 0.0));
}
