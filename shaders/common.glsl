// Shared helpers, included by the passes (expanded at build time by EmbedShaders.cmake).
// The CPU mirror of every formula here is src/core/grid_math.cpp; keep the two in step.

// Texel q of a texture bound with nearest filtering; q must lie inside it. The value is
// texelFetch(s, q, 0)'s, but on llvmpipe a lookup at normalised coordinates can cost
// far less (measured at 720 x 528, 16 r32f lookups a pixel: 3 ms against 6-10 ms for
// texelFetch; in the jump-flooding step the two cost the same), and on a GPU both are
// one texture read.
// The reciprocal of the size is the same for every lookup of a texture, so the compiler
// computes it once instead of dividing per lookup.
vec4 texel(sampler2D s, ivec2 q) { return textureLod(s, (vec2(q) + 0.5) * (1.0 / vec2(textureSize(s, 0))), 0.0); }

// Video warm frames refine the warped grid in blocks of REFINE_BLOCK x REFINE_BLOCK
// pixels (refine_flags.comp; Pipeline's kRefineBlock is the same number): flagged blocks
// are synthesised again, blocks up to REFINE_MARGIN blocks from them move part of the way,
// and rows are averaged up to REFINE_ROWS blocks away (as far as those pixels' windows
// reach: r = d px along a direction, at most 2 blocks of 4 px past the margin).
#define REFINE_BLOCK 4
#define REFINE_MARGIN 1
#define REFINE_ROWS 3
// The masked stripe passes run only the REFINE_TILE x REFINE_TILE tiles (one work group
// each) that refine_tiles.comp listed: on llvmpipe an invocation that returns early costs
// nearly as much as one that works, so skipping must happen a whole group at a time.
#define REFINE_TILE 16

// Periodic reflection function, §5.2 Eq. (1): S(x) = S(x + d) = min(x, d - x), 0 <= x < d.
float periodicS(float x, float d) {
  float m = x - d * floor(x / d);
  return min(m, d - m);
}

// Deterministic "random" value in [0, 1) from the pixel and a seed (PCG-style integer
// hash), so the same input and seed give the same output on every machine.
uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}
float hash01(ivec2 p, uint seed) {
  uint h = pcgHash(uint(p.x) ^ pcgHash(uint(p.y) ^ pcgHash(seed)));
  return float(h >> 8) * (1.0 / 16777216.0);
}

// Unit eigenvector of the larger eigenvalue of the structure tensor [E F; F G] (§4.2),
// from whichever of the two closed forms is better conditioned.
vec2 majorEigenvector(float E, float F, float G) {
  float l1 = 0.5 * (E + G + sqrt((E - G) * (E - G) + 4.0 * F * F));
  vec2 a = vec2(F, l1 - E);
  vec2 b = vec2(l1 - G, F);
  vec2 v = dot(a, a) > dot(b, b) ? a : b;
  float n = length(v);
  return n > 1e-12 ? v / n : vec2(1.0, 0.0);
}

// Covered area of the d x d window by a centred disc of radius s (the exact form the
// Appendix B approximation stands for).
float clippedDiscArea(float s, float d) {
  float a = 0.5 * d;
  if (s <= a) return 3.14159265 * s * s;
  if (s >= a * 1.41421356) return d * d;
  float seg = s * s * acos(a / s) - a * sqrt(s * s - a * a);
  return 3.14159265 * s * s - 4.0 * seg;
}

// Dot radius for tone b (§6.1 and Appendix B). model 0: the paper's Appendix B
// approximation with the root read as (d/2)^2 (see docs/method.md); model 1: exact
// clipped-disc area inverted by bisection.
float dotRadius(float b, float d, int model) {
  float ink = clamp(1.0 - b, 0.0, 1.0);
  float s = d * sqrt(ink / 3.14159265);
  if (s <= 0.5 * d) return s;
  if (model == 0) {
    float k = 0.5 * d - d * sqrt(clamp(b, 0.0, 1.0) / (4.0 - 3.14159265));
    return sqrt(k * k + 0.25 * d * d);
  }
  if (ink >= 1.0) return 0.70710678 * d;  // the area is flat there
  float lo = 0.5 * d, hi = 0.70710678 * d;
  for (int i = 0; i < 24; ++i) {
    float mid = 0.5 * (lo + hi);
    if (clippedDiscArea(mid, d) < ink * d * d) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

// Hatching line width for tone b (§6.2): b = (d - h)^2 / d^2.
float hatchWidth(float b, float d) { return d * (1.0 - sqrt(clamp(b, 0.0, 1.0))); }

// Ink of a pixel at distance dist from a primitive whose edge lies at `edge`, with an
// antialiasing band of width delta centred on the edge (§6.1: the paper's band runs from
// edge - delta to edge, which shrinks every primitive by delta/2).
float inkCoverage(float dist, float edge, float delta) {
  if (delta <= 0.0) return dist < edge ? 1.0 : 0.0;
  return clamp((edge + 0.5 * delta - dist) / delta, 0.0, 1.0);
}

// Ink of a pixel at distance dist from the centre line of a hatching line of half-width
// e. Where e >= delta/2 this is inkCoverage, whose ramp keeps the line's area exactly;
// a thinner line would get e + delta/2 - dist at its centre and twice its ink, so it is
// drawn as a ramp of peak 2e/delta over the band instead, which keeps the area e.
float lineCoverage(float dist, float e, float delta) {
  if (delta <= 0.0 || e >= 0.5 * delta) return inkCoverage(dist, e, delta);
  return (2.0 * e / delta) * clamp((delta - dist) / delta, 0.0, 1.0);
}
