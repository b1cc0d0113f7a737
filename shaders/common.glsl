// Shared helpers, included by the passes (expanded at build time by EmbedShaders.cmake).
// The CPU mirror of every formula here is src/core/grid_math.cpp; keep the two in step.

// Texel q of a texture bound with nearest filtering; q must lie inside it. The value is
// texelFetch(s, q, 0)'s, but on llvmpipe a lookup at normalised coordinates can cost
// far less (docs/benchmarks.md, "texture paths on llvmpipe"; in the jump-flooding step
// the two cost the same), and on a GPU both are one texture read.
// The reciprocal of the size is the same for every lookup of a texture, so the compiler
// computes it once instead of dividing per lookup.
vec4 texel(sampler2D s, ivec2 q) { return textureLod(s, (vec2(q) + 0.5) * (1.0 / vec2(textureSize(s, 0))), 0.0); }

// A separable pass's run (pipeline.cpp: programVariants): each invocation writes RUN
// consecutive pixels along the pass's axis (ALONG_Y: y, else x) and reads its window once
// for all of them; its work group stays a 16 x 16 block of pixels (carry_common.glsl's
// blocks), 16 / RUN invocations along the axis. The host's dispatch divides the frame's
// extent by the same run (ComputeProgram). RUN 1 without a define: a pixel an invocation.
#ifndef RUN
#define RUN 1
#endif
#ifdef ALONG_Y
#define RUN_LAYOUT layout(local_size_x = 16, local_size_y = 16 / RUN) in
const ivec2 kRunAxis = ivec2(0, 1);
#else
#define RUN_LAYOUT layout(local_size_x = 16 / RUN, local_size_y = 16) in
const ivec2 kRunAxis = ivec2(1, 0);
#endif
// An invocation's extent in pixels: RUN along the axis, 1 across it.
const ivec2 kRunExtent = ivec2(1) + (RUN - 1) * kRunAxis;
// The first pixel of this invocation's run, in a frame covered as gl_GlobalInvocationID
// covers it.
ivec2 runStart() { return ivec2(gl_GlobalInvocationID.xy) * kRunExtent; }

// Video warm frames refine the warped grid in blocks of REFINE_BLOCK x REFINE_BLOCK
// pixels (refine_flags.comp; pipeline/pass_util.h holds the same three numbers for the
// host, and a unit test checks they agree): flagged blocks are synthesised again, blocks
// up to REFINE_MARGIN blocks from them move part of the way, and rows are averaged up to
// REFINE_ROWS blocks away (as far as those pixels' windows reach: r = d px along a
// direction, at most 2 blocks of 4 px past the margin).
#define REFINE_BLOCK 4
#define REFINE_MARGIN 1
#define REFINE_ROWS 3
// The masked stripe passes run only the blocks that refine_lists.comp listed, packed
// REFINE_GROUP_BLOCKS to a 16 x 16 work group: on llvmpipe an invocation that returns
// early costs nearly as much as one that works, so skipping must happen a whole group at
// a time, and whole tiles of 16 x 16 pixels ran 1.4 (rows) to 2.4 (match) times the
// pixels the blocks need on a typical clip (docs/benchmarks.md).
#define REFINE_GROUP_BLOCKS 16

// Periodic reflection function, §5.2 Eq. (1): S(x) = S(x + d) = min(x, d - x), 0 <= x < d.
float periodicS(float x, float d) {
  float m = x - d * floor(x / d);
  return min(m, d - m);
}

// v wrapped into [-d/2, d/2): a phase difference the shorter way round the period.
float wrapHalf(float v, float d) { return v - d * floor(v / d + 0.5); }

// The pixel of the previous frame that p came from, nearest, along the backward flow
// (video warm frames), clamped to the frame.
ivec2 sourcePixel(sampler2D flow, ivec2 p, ivec2 size) {
  return clamp(ivec2(floor(vec2(p) + texel(flow, p).xy + 0.5)), ivec2(0), size - 1);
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
// The hashed grid start (§5.2's t1 start, and t0's where there is no distance): the
// grid texel (t0, t1, x0, x1) with both folds in [0, d/2] and the phases equal to them
// (grid_init.comp; warm_merge.comp's disoccluded pixels).
vec4 hashedGridStart(ivec2 p, uint seed, float d) {
  float t0 = 0.5 * d * hash01(p, seed * 2u + 1u), t1 = 0.5 * d * hash01(p, seed * 2u);
  return vec4(t0, t1, t0, t1);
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

// Exact pixel coverage (render.comp): the share of a pixel's footprint, a square of side
// `delta` about its centre (delta 0: the centre alone), that a primitive covers.
//
// Area of the disc of radius s about the origin within [0, x] x [0, y], x, y >= 0:
// y a + P(x) - P(a), with a = min(x, sqrt(s^2 - y^2)) and P(u) the integral of
// sqrt(s^2 - X^2) from 0 to u.
float quadrantArea(float x, float y, float s) {
  x = min(x, s);
  y = min(y, s);
  float a = min(x, sqrt(max(s * s - y * y, 0.0)));
  float px = 0.5 * (x * sqrt(max(s * s - x * x, 0.0)) + s * s * asin(clamp(x / s, -1.0, 1.0)));
  float pa = 0.5 * (a * sqrt(max(s * s - a * a, 0.0)) + s * s * asin(clamp(a / s, -1.0, 1.0)));
  return y * a + px - pa;
}
float signedQuadrant(float x, float y, float s) { return sign(x) * sign(y) * quadrantArea(abs(x), abs(y), s); }

// Covered share of the footprint by the disc of radius s centred at c (relative to the
// pixel centre): the signed quadrant areas at the square's four corners.
float discCoverage(vec2 c, float s, float delta) {
  if (s <= 0.0) return 0.0;
  if (delta <= 0.0) return length(c) < s ? 1.0 : 0.0;
  vec2 lo = vec2(-0.5 * delta) - c, hi = vec2(0.5 * delta) - c;
  float a = signedQuadrant(hi.x, hi.y, s) - signedQuadrant(lo.x, hi.y, s) - signedQuadrant(hi.x, lo.y, s) +
            signedQuadrant(lo.x, lo.y, s);
  return clamp(a / (delta * delta), 0.0, 1.0);
}

// P(z . n <= v) for z uniform on the footprint and n a unit vector: the CDF of the sum of
// two uniforms of widths A >= B, whose density is a trapezoid.
float squareCdf(float v, vec2 n, float delta) {
  float A = delta * max(abs(n.x), abs(n.y)), B = delta * min(abs(n.x), abs(n.y));
  if (A <= 1e-6) return v >= 0.0 ? 1.0 : 0.0;
  float av = abs(v), r;
  if (B < 1e-4) r = clamp(av / A + 0.5, 0.0, 1.0);
  else if (av <= 0.5 * (A - B)) r = av / A + 0.5;
  else if (av >= 0.5 * (A + B)) r = 1.0;
  else { float q = 0.5 * (A + B) - av; r = 1.0 - q * q / (2.0 * A * B); }
  return v >= 0.0 ? r : 1.0 - r;
}

// Covered share of the footprint by the lines of half-width e (at most d/2) with unit
// normal n that lie at m + k d along n: the nearest (m) and the next on the pixel's side.
float stripCoverage(float m, float e, vec2 n, float d, float delta) {
  if (e <= 0.0) return 0.0;
  float m2 = m == 0.0 ? d : m - sign(m) * d;
  float c = squareCdf(m + e, n, delta) - squareCdf(m - e, n, delta) + squareCdf(m2 + e, n, delta) -
            squareCdf(m2 - e, n, delta);
  return clamp(c, 0.0, 1.0);
}

// The feature map holds kind * tangent (features.comp): kind 0 none, 1 line, 2 isophote.
bool isFeature(vec2 v) { return dot(v, v) > 0.25; }
