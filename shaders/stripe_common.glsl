// Stripe pattern synthesis, the match of §5.2: find x minimising
//   E(w, s_x) = sum_{i=-r..r} (S(i + x) - w[i])^2,  0 <= x < d,
// analytically. On each half-pixel subrange [m/2, m/2 + 1/2], m = 0..2d-1, every
// S(i + x) is linear in x (a_i + sigma_i x, sigma_i = +-1), so E = n x^2 - 2 x A + C with
// A = sum sigma_i (w_i - a_i) and C = sum (w_i - a_i)^2, minimised at x = A / n clamped to
// the subrange. Returns the best x itself, the pixel's *phase*: t = s_x[0] = S(x), and
// the phase keeps what the fold loses, on which side of the nearest grid line the pixel
// lies along the window's direction (the normal for t0, the tangent for t1). The grid
// stores both (t0, t1, x0, x1): synthesis reads t, the video warp and the renderer the
// phases. CPU mirror: core::analyticMatch in src/core/grid_math.cpp (which returns S(x)).
// RADIUS (r) and SPACING (d) are compile-time defines, always given with the generated
// match (pipeline.cpp: programVariants), so every loop unrolls and every tap's branch of S
// and offset a_i is a constant: the match costs two multiply-adds a tap and subrange.
const int kTaps = 2 * RADIUS + 1;
const float kSpacing = float(SPACING);

// The match itself is generated for the spacing and radius, with every tap's branch a
// constant (src/pipeline/stripe_source.cpp, mirrored on the CPU by core::analyticMatch):
// the loop form it replaced cost about a third more on llvmpipe and never ran since.
// hedcut: needs generated code (validated as variants by hedcut-shader-variants)
float matchPhase(float w[kTaps]) { return bestShiftUnrolled(w); }

// A window whose row averages are all but equal carries no stripe: the update would
// pick the flattest template (t = d/4) and, its neighbours doing the same, a uniform
// region is a fixed point that never grows stripes (it forms where the jump-flooding
// start crosses the field at a steep angle). Such pixels restart from the seeded hash
// while uReseed is set, and then organise like the hashed t1 start.
uniform uint uReseed;   // 0: never; else the hash salt of this iteration
// This frame's top-left pixel in the whole picture (tiles, pipeline/tiled.h): the hash is
// taken in picture coordinates, so that a tile restarts a pixel as the whole picture would.
uniform ivec2 uOrigin;
bool flatWindow(float w[kTaps]) {
  float lo = w[0], hi = w[0];
  for (int k = 1; k < kTaps; ++k) { lo = min(lo, w[k]); hi = max(hi, w[k]); }
  return hi - lo < 0.02 * kSpacing;
}
// The new phase of pixel p (in [0, d]), with the iteration's hash salt (0: no restart).
float updatePhaseSalted(float w[kTaps], ivec2 p, uint salt) {
  if (salt != 0u && flatWindow(w)) return 0.5 * kSpacing * hash01(p + uOrigin, salt);
  return matchPhase(w);
}
float updatePhase(float w[kTaps], ivec2 p) { return updatePhaseSalted(w, p, uReseed); }

// The grid texel (t0, t1, x0, x1) after pattern `pattern` moves from `old` towards the
// matched phase by `alpha`, along the shorter way round the period.
vec4 updatedTexel(vec4 old, int pattern, float phase, float alpha) {
  float xo = pattern == 0 ? old.z : old.w;
  float x = xo + alpha * wrapHalf(phase - xo, kSpacing);
  x -= kSpacing * floor(x / kSpacing);
  float t = periodicS(x, kSpacing);
  return pattern == 0 ? vec4(t, old.y, x, old.w) : vec4(old.x, t, old.z, x);
}
