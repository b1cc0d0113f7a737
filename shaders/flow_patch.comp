#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_flow.h), DIS's patch search (Kroeger et al. 2016, §2.1):
// one invocation per patch of PATCH x PATCH pixels on a grid of stride uStride, finding the
// translation u that minimises sum (I1(x + u) - I0(x))^2 over the patch, both sides with
// their patch means removed (robust to a change of brightness), by inverse-compositional
// Gauss-Newton: the template's Hessian H = sum (g - mean g)(g - mean g)^T is computed once,
// and each step is u <- u - H^-1 sum (g - mean g) r, with r the mean-free residual.
// The start is the coarser level's dense flow at the patch's centre (zero at the coarsest).
// Propagation passes (uJump > 0) stand in for DIS's sequential spatial propagation: each
// patch compares its own result with those of the patches uJump patches away along x and
// y, starts from the best of them, and runs its Gauss-Newton steps again, so that a patch
// the coarse start put on the wrong object takes its neighbour's match (jumps of 4, 2, 1
// patches carry a match across a region in three passes, as jump flooding does).
// The patch keeps the best u it evaluated, and falls back to its start when that lies more
// than a patch's side from it (a match lost on a flat or repetitive patch, as DIS does).
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uI0;      // nearest: (I, Ix, Iy) of the reference
layout(binding = 1) uniform sampler2D uI1;      // nearest: the other frame (.r)
layout(binding = 2) uniform sampler2D uCoarse;  // bilinear: the coarser level's flow
layout(binding = 3) uniform sampler2D uPrevPatches;  // nearest: the last pass's results
layout(rg32f, binding = 0) uniform writeonly image2D uPatches;
#ifndef PATCH
#define PATCH 8
#endif
#define N (PATCH * PATCH)
uniform int uStride;
uniform int uIterations;
uniform int uHasCoarse;  // 0 at the coarsest level
uniform int uJump;       // 0: from the coarse start; > 0: a propagation pass
uniform float uDamping;  // added to H's diagonal per pixel: steps on a flat patch stay small
ivec2 patchOrigin(ivec2 k, ivec2 size) { return min(k * uStride, size - PATCH); }
// The moved patch's sums, in one pass with no copy of it: with the template T and its
// gradients G mean-free, the mean-free residual r = W - mean W - T has
//   sum r^2 = sum W^2 - N mean(W)^2 - 2 sum W T + sum T^2,   sum G r = sum G W - sum G T.
// Returns sum r^2 (less the constant sum T^2); b gets sum G W.
// Every pixel of the patch moves by the same u, so the bilinear weights are the same for
// all: the (PATCH + 1)^2 texels under the moved patch are read once each (nearest) and
// blended here in full float precision, instead of PATCH^2 filtered lookups (a GPU's
// filtering weights have 8 fractional bits; on llvmpipe a filtered lookup costs several
// nearest ones).
float movedSums(ivec2 o, vec2 u, float T[N], vec2 G[N], out vec2 b) {
  vec2 fl = floor(u);
  vec2 f = u - fl;
  ivec2 base = o + ivec2(fl);
  ivec2 last = textureSize(uI1, 0) - 1;
  float sw = 0.0, sww = 0.0, swt = 0.0;
  b = vec2(0.0);
  float above[PATCH];
  for (int j = 0; j <= PATCH; ++j) {
    int y = clamp(base.y + j, 0, last.y);
    float left = texel(uI1, ivec2(clamp(base.x, 0, last.x), y)).r;
    for (int i = 0; i < PATCH; ++i) {
      float right = texel(uI1, ivec2(clamp(base.x + i + 1, 0, last.x), y)).r;
      float h = mix(left, right, f.x);
      left = right;
      if (j > 0) {
        int n = (j - 1) * PATCH + i;
        float w = mix(above[i], h, f.y);
        sw += w;
        sww += w * w;
        swt += w * T[n];
        b += G[n] * w;
      }
      above[i] = h;
    }
  }
  return sww - sw * sw / float(N) - 2.0 * swt;
}

void main() {
  ivec2 k = ivec2(gl_GlobalInvocationID.xy);
  ivec2 count = imageSize(uPatches);
  if (k.x >= count.x || k.y >= count.y) return;
  ivec2 size = textureSize(uI0, 0);
  ivec2 o = patchOrigin(k, size);
  vec2 centre = vec2(o) + 0.5 * float(PATCH);
  float T[N];
  vec2 G[N];
  float meanT = 0.0;
  vec2 meanG = vec2(0.0);
  for (int j = 0; j < PATCH; ++j)
    for (int i = 0; i < PATCH; ++i) {
      vec4 t = texel(uI0, o + ivec2(i, j));
      T[j * PATCH + i] = t.r;
      G[j * PATCH + i] = t.gb;
      meanT += t.r;
      meanG += t.gb;
    }
  meanT /= float(N);
  meanG /= float(N);
  float hxx = uDamping * float(N), hxy = 0.0, hyy = uDamping * float(N);
  for (int n = 0; n < N; ++n) {
    G[n] -= meanG;
    T[n] -= meanT;
    hxx += G[n].x * G[n].x;
    hxy += G[n].x * G[n].y;
    hyy += G[n].y * G[n].y;
  }
  float det = hxx * hyy - hxy * hxy;
  vec2 inv1 = vec2(hyy, -hxy) / det, inv2 = vec2(-hxy, hxx) / det;
  vec2 u0 = vec2(0.0);
  if (uHasCoarse != 0) u0 = 2.0 * texture(uCoarse, centre * 0.5 / vec2(textureSize(uCoarse, 0))).xy;
  vec2 start = u0;
  if (uJump > 0) {
    start = texelFetch(uPrevPatches, k, 0).xy;
    vec2 unused;
    float startErr = movedSums(o, start, T, G, unused);
    const ivec2 nb[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
    for (int i = 0; i < 4; ++i) {
      ivec2 q = k + uJump * nb[i];
      if (q.x < 0 || q.y < 0 || q.x >= count.x || q.y >= count.y) continue;
      vec2 c = texelFetch(uPrevPatches, q, 0).xy;
      vec2 unused;
      float e = movedSums(o, c, T, G, unused);
      if (e < startErr) {
        startErr = e;
        start = c;
      }
    }
  }
  vec2 u = start, best = start;
  float bestErr = 1e30;
  vec2 gt = vec2(0.0);
  for (int n = 0; n < N; ++n) gt += G[n] * T[n];
  for (int it = 0; it <= uIterations; ++it) {
    vec2 b;
    float err = movedSums(o, u, T, G, b);
    b -= gt;
    if (err < bestErr) {
      bestErr = err;
      best = u;
    }
    if (it == uIterations) break;
    u -= vec2(dot(inv1, b), dot(inv2, b));
  }
  if (distance(best, start) > float(PATCH)) best = start;
  imageStore(uPatches, k, vec4(best, 0.0, 0.0));
}
