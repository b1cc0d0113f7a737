#version 450
#include "common.glsl"
#include "carry_common.glsl"
// One 1D pass of ETF smoothing (Kang et al. 2007, Eq. 1-4), applied along x then along y
// per iteration (the authors' separable speed-up):
//   t'(x) = normalise( sum_y phi(x,y) t(y) w_s w_m w_d ),
//   w_m = (1 + tanh(eta (g(y) - g(x)))) / 2, w_d = |t(x).t(y)|, phi = sign(t(x).t(y)).
// (1 + tanh(z)) / 2 = 1 / (1 + exp(-2z)), and exp(-2 eta (g(y) - g(x))) =
// exp(-2 eta g(y)) exp(2 eta g(x)): the first pass stores e(x) = exp(-2 eta g(x)) in .w,
// so later passes take one exponential per pixel instead of one per tap. FIRST_PASS:
// the variant that has no .w to read yet.
RUN_LAYOUT;  // along x, or y with ALONG_Y; RUN pixels an invocation (common.glsl)
layout(binding = 0) uniform sampler2D uSrc;   // (tx, ty, |g|, 0)
// DST_FORMAT: the x half writes the shared 32-bit scratch, the y half the half-float ETF
// map (docs/benchmarks.md, memory).
#ifndef DST_FORMAT
#define DST_FORMAT rgba32f
#endif
layout(DST_FORMAT, binding = 0) uniform writeonly image2D uDst;  // (tx, ty, |g|, e)
layout(std430, binding = 0) buffer MaxMag { uint maxMagBits; };
// ETF_RADIUS (mu) is a define (Pipeline::Pipeline), so the loop unrolls.
#ifndef ETF_RADIUS
#define ETF_RADIUS 5
#endif
uniform float uEta;
void main() {
  ivec2 p0 = carryPixel();
  ivec2 size = imageSize(uDst);
  if (p0.x >= size.x || p0.y >= size.y) return;
  float inv = 1.0 / max(uintBitsToFloat(maxMagBits), 1e-6);
  // The run's window, read once: v[k] is the texel at offset k - ETF_RADIUS from p0 along
  // the axis, clamped to the frame (the sum skips the taps past it).
  const int kWindow = 2 * ETF_RADIUS + RUN;
  vec4 v[kWindow];
  for (int k = 0; k < kWindow; ++k) v[k] = texel(uSrc, clamp(p0 + (k - ETF_RADIUS) * kRunAxis, ivec2(0), size - 1));
#ifdef FIRST_PASS
  float e[kWindow];  // e(y) = exp(-2 eta g(y)), as the later passes read it from .w
  for (int k = 0; k < kWindow; ++k) e[k] = exp(-2.0 * uEta * v[k].z * inv);
#endif
  for (int j = 0; j < RUN; ++j) {
    ivec2 p = p0 + j * kRunAxis;
    if (p.x >= size.x || p.y >= size.y) return;
    vec4 c = v[j + ETF_RADIUS];
    float gx = c.z * inv;
    float ex = exp(2.0 * uEta * gx);
    // A pixel with no gradient of its own (the centre line of a symmetric dark or light
    // line, where the two sides' gradients cancel) has no tangent for w_d and phi, and
    // would keep none: every w_d is 0. It takes its strongest neighbour's tangent as the
    // reference instead, so the neighbours' tangents, turned to agree with it, fill it in
    // (without this, FDoG read such a line's centre along the line, found no line there,
    // and drew a thin line as two).
    vec2 ref = c.xy;
    if (dot(ref, ref) < 0.25) {
      float best = 0.0;
      for (int i = -ETF_RADIUS; i <= ETF_RADIUS; ++i) {
        vec4 o = v[j + ETF_RADIUS + i];
        if (o.z > best && dot(o.xy, o.xy) > 0.25) {
          best = o.z;
          ref = o.xy;
        }
      }
    }
    vec2 sum = vec2(0.0);
    for (int i = -ETF_RADIUS; i <= ETF_RADIUS; ++i) {
      ivec2 q = p + i * kRunAxis;
      if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) continue;
      vec4 o = v[j + ETF_RADIUS + i];
      // phi w_d = sign(t(x).t(y)) |t(x).t(y)| = t(x).t(y).
      float dt = dot(ref, o.xy);
#ifdef FIRST_PASS
      float ey = e[j + ETF_RADIUS + i];
#else
      float ey = o.w;
#endif
      float wm = 1.0 / (1.0 + ey * ex);
      sum += o.xy * (dt * wm);
    }
    float n = length(sum);
    vec2 t = n > 1e-9 ? sum / n : c.xy;
#ifdef FIRST_PASS
    imageStore(uDst, p, vec4(t, c.z, 1.0 / ex));
#else
    imageStore(uDst, p, vec4(t, c.z, c.w));
#endif
  }
}
