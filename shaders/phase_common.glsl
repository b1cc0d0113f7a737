// How far a pixel's grid is from a good grid (shaders/refine_flags.comp,
// shaders/refine_ref.comp). A good stripe pattern's phase grows by one per pixel along
// its window direction and not at all across it, so its gradient is the unit normal n
// (x0) or the unit tangent t (x1) of the field. Both gradients are taken by central
// differences of the phases (one-sided at the border), each neighbour's turned to this
// pixel's direction (the tensor leaves a tangent's sign open) and unwrapped; the error is
// the larger of |grad x0 - n| and |grad x1 - t|, in phase per pixel, capped at 1.5.
// Needs uGrid (t0, t1, x0, x1) and uField (unit tangents), both nearest, and uSpacing.
// With adaptive spacing the phase grows by 1/scale per pixel: the including shader
// includes scale_common.glsl before this file (includes are one level deep).
vec2 phasesToward(ivec2 c, vec2 tc) {
  vec2 x = texel(uGrid, c).zw;
  return dot(texel(uField, c).xy, tc) < 0.0 ? -x : x;
}

vec2 phaseDerivative(ivec2 p, ivec2 e, vec2 xp, vec2 tc, ivec2 size) {
  ivec2 a = p + e, b = p - e;
  bool ia = all(greaterThanEqual(a, ivec2(0))) && all(lessThan(a, size));
  bool ib = all(greaterThanEqual(b, ivec2(0))) && all(lessThan(b, size));
  float d = uSpacing;
  vec2 da = vec2(0.0), db = vec2(0.0);
  if (ia) { vec2 x = phasesToward(a, tc); da = vec2(wrapHalf(x.x - xp.x, d), wrapHalf(x.y - xp.y, d)); }
  if (ib) { vec2 x = phasesToward(b, tc); db = vec2(wrapHalf(x.x - xp.x, d), wrapHalf(x.y - xp.y, d)); }
  if (ia && ib) return 0.5 * (da - db);
  return ia ? da : -db;
}

float gridError(ivec2 p, ivec2 size) {
  vec2 tc = texel(uField, p).xy;
  vec2 xp = texel(uGrid, p).zw;
  vec2 dx = phaseDerivative(p, ivec2(1, 0), xp, tc, size);  // (dx0/dx, dx1/dx)
  vec2 dy = phaseDerivative(p, ivec2(0, 1), xp, tc, size);
  vec2 n = vec2(-tc.y, tc.x);
  float rate = 1.0 / windowScale(p);
  return min(max(length(vec2(dx.x, dy.x) - rate * n), length(vec2(dx.y, dy.y) - rate * tc)), 1.5);
}
