#version 450
#include "common.glsl"
// Primitive rendering (§6.1-6.3) and feature lines on top (§3). Per pixel, with tone
// b = T(p): dot radius s from §6.1 / Appendix B; where s > s_max, hatching of width
// h = d (1 - sqrt b) on the grid lines (§6.3 style mixing).
//
// Ink is the exact share of the pixel's footprint, a uDelta x uDelta square (1 px by
// default), that the primitive covers, not the paper's ramp on the distance to one
// edge: a ramp is not a pixel's covered area (for a grid near the pixel axes a 0.5 px
// move changed the local tone by up to 0.025 at b = 0.1), so primitives that the video
// warm start moves by sub-pixel amounts shimmered in tone. The grid's phases (x0, x1)
// place the primitives: the pixel lies u0 = x0 (wrapped to (-d/2, d/2]) past the
// nearest t0 grid line along the normal n, and u1 past the nearest t1 line along the
// tangent t, so the nearest dot centre is at -(u0 n + u1 t) and the hatching lines run
// through it along t and n. A disc's area within the square is exact (signed quadrant
// areas); a strip's is the trapezoid CDF of the square projected on the strip's normal
// (common.glsl). uDelta = 0 samples the pixel centre (hard edges).
//
// The feature lines drawn on top add ink of their own. Where a share W of the
// neighbourhood is left white by them (uLineShade, the line map blurred), the primitives
// render tone b / W, so that lines and primitives together keep the tone b where the two
// fall independently of each other, as on the warm-started frames of a video, whose kept
// grid does not follow each frame's lines (without it, the output darkened wherever
// lines appeared: docs/video.md).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uTone;
layout(binding = 1) uniform sampler2D uGrid;    // (t0, t1, x0, x1)
layout(binding = 2) uniform sampler2D uLines;
layout(binding = 3) uniform sampler2D uField;   // unit tangent the phases count along
layout(binding = 4) uniform sampler2D uLineShade;  // the line map blurred: local white share
layout(r16, binding = 0) uniform writeonly image2D uOut;  // ink in [0, 1]: 16-bit unorm
// Video warm frames: the style (dots 0, hatching 1) switches with hysteresis, so that a
// region whose dot radius hovers at s_max does not flip between dots and hatching with
// noise: where the previous frame (warped along the backward flow, nearest) hatched, it
// hatches while s > s_max - uStyleHysteresis, elsewhere once s > s_max. (The band lies
// below s_max, not about it: dots past s_max = d/2 overlap, where Appendix B's tone is
// least exact, and a band about s_max cost the fade clip its tone: docs/video.md.)
layout(r8, binding = 1) uniform writeonly image2D uStyle;  // 0 dots, 1 hatching
layout(binding = 5) uniform sampler2D uPrevStyle;
layout(binding = 6) uniform sampler2D uFlow;
layout(binding = 7) uniform sampler2D uValid;
// Tone feedback (tone_fit.comp): a correction added to the primitives' tone, for their
// sizes only; the style is chosen from the uncorrected tone, so that the loop never
// switches a region between dots and hatching.
layout(binding = 8) uniform sampler2D uToneFix;  // half the input's size, linear
uniform int uToneFit;
uniform int uWarm;
uniform float uStyleHysteresis;
uniform float uSpacing;
uniform float uSMax;
uniform float uDelta;
// DOT_MODEL (0 Appendix B, 1 the exact clipped-disc area) and HATCH_ALONG (1: one family
// of hatching, along the flow; PipelineParams::hatching) are defines, not uniforms: the
// exact model's bisection, inlined at each radius and never run under Appendix B, slowed
// the render on llvmpipe, as the enlarged branch did (see main).
#ifndef DOT_MODEL
#define DOT_MODEL 0
#endif
#ifndef HATCH_ALONG
#define HATCH_ALONG 0
#endif
uniform int uDrawLines;
uniform int uSMaxFollowsSpacing;  // s_max given relative to d: it follows the local spacing
// Output size (--width, --print-size, the working size): the output is uOutScale times
// the input's size. Each output pixel draws the primitives of the input pixel it lies in
// (enlarged by 2 or more, of the four about it: the ENLARGED program), whose phases
// give the lattice about it (the dot centre and the grid lines are where that pixel's
// phases put them, seen from the output pixel's own position), with a footprint of
// uDelta / uOutScale input pixels; the tone and the lines' white share are sampled
// bilinearly (bound with linear filtering), and the line map's antialiased edge is
// sharpened to one output pixel. So a larger output is drawn, not enlarged. 1: the
// input's size (the textures read at their own pixels; no style written otherwise).
uniform float uOutScale;
#include "scale_common.glsl"

// The primitives' ink at a pixel that lies u0 past the nearest t0 grid line along the
// normal n and u1 past the nearest t1 line along the tangent t (pixel distances), where
// the local spacing is d = uSpacing x scale: tone b (the lines' share divided out), its
// tone-fit correction fix (0 without the fit), and the hysteresis' lowering of s_max.
// hatch is set to the style chosen.
float primitiveInk(vec2 u, vec2 t, float scale, float b, float fix, float sMaxDrop, float delta, out bool hatch) {
  vec2 n = vec2(-t.y, t.x);
  float d = uSpacing * scale;
  float u0 = u.x, u1 = u.y;
  float s = dotRadius(b, d, DOT_MODEL), sStyle = s;
  if (uToneFit != 0) {
    b = clamp(b + fix, 0.0, 1.0);
    s = dotRadius(b, d, DOT_MODEL);
  }
  float sMax = (uSMaxFollowsSpacing != 0 ? uSMax * scale : uSMax) - sMaxDrop;
  hatch = sStyle > sMax;
  float ink;
  if (hatch) {
    if (HATCH_ALONG != 0) {
      // One family, along the flow (the lines where x0 = 0), as wide as the tone asks:
      // its strips of width h over the period d ink h / d = 1 - b.
      ink = stripCoverage(-u0, 0.5 * d * (1.0 - b), n, d, delta);
    } else {
      float e = 0.5 * hatchWidth(b, d);
      float a0 = stripCoverage(-u0, e, n, d, delta), a1 = stripCoverage(-u1, e, t, d, delta);
      ink = a0 + a1 - a0 * a1;  // the two families cross; their overlap counted once
    }
  } else {
    vec2 c = -(u0 * n + u1 * t);
    ink = discCoverage(c, s, delta);
    // Past d/2 - (half the footprint's diagonal) the neighbouring dots reach the pixel
    // too: the three on its side of the nearest one.
    // Up to d/2 the discs are disjoint and their shares add; past it they overlap, and
    // the shares combine as if independent (the overlap a product), which undercounts
    // disjoint ones: flat tones of nearly touching dots came out up to 0.006 lighter.
    if (s > 0.5 * d - 0.71 * delta) {
      vec2 sn = (u0 >= 0.0 ? 1.0 : -1.0) * d * n, st = (u1 >= 0.0 ? 1.0 : -1.0) * d * t;
      float a1 = discCoverage(c + sn, s, delta), a2 = discCoverage(c + st, s, delta),
            a3 = discCoverage(c + sn + st, s, delta);
      ink = s <= 0.5 * d ? min(ink + a1 + a2 + a3, 1.0) : 1.0 - (1.0 - ink) * (1.0 - a1) * (1.0 - a2) * (1.0 - a3);
    }
  }
  return ink;
}

// The point `off` from an input pixel's centre as that pixel places it, from its grid
// texel's phases x = (x0, x1), its tangent t and its window scale: (u0, u1) in pixels
// (primitiveInk), with the tangent turned to tRef (the tensor leaves a tangent's sign
// open, and the phases count along it).
vec2 phasesFrom(vec2 x, vec2 t, float scale, vec2 off, vec2 tRef) {
  if (dot(t, tRef) < 0.0) {
    t = -t;
    x = -x;
  }
  return vec2(wrapHalf(x.x, uSpacing) * scale + dot(off, vec2(-t.y, t.x)), wrapHalf(x.y, uSpacing) * scale + dot(off, t));
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uOut);
  ivec2 inSize = textureSize(uGrid, 0);
  if (p.x >= size.x || p.y >= size.y) return;
  bool scaled = uOutScale != 1.0;
  vec2 P = (vec2(p) + 0.5) / uOutScale;  // the output pixel's centre, in input pixels
  ivec2 q = scaled ? clamp(ivec2(floor(P)), ivec2(0), inSize - 1) : p;
  vec2 off = P - (vec2(q) + 0.5);        // from that input pixel's centre
  float delta = uDelta / uOutScale;
  float b = clamp(scaled ? textureLod(uTone, P / vec2(inSize), 0.0).r : texel(uTone, p).r, 0.0, 1.0);
  if (uDrawLines != 0) {
    float shade = scaled ? textureLod(uLineShade, P / vec2(inSize), 0.0).r : texel(uLineShade, p).r;
    b = clamp(b / max(shade, 1e-3), 0.0, 1.0);
  }
  float fix = uToneFit != 0 ? textureLod(uToneFix, P / vec2(inSize), 0.0).r : 0.0;  // half size, bilinear
  float sMaxDrop = 0.0;
  if (uWarm != 0 && texel(uValid, p).r > 0.5) {
    ivec2 q = sourcePixel(uFlow, p, size);
    if (texel(uPrevStyle, q).r > 0.5) sMaxDrop = uStyleHysteresis;
  }
  bool hatch;
  float ink;
  // Two programs, not a branch on uOutScale: with the enlarged branch's four inlined
  // draws merely present, llvmpipe ran the frame's own render markedly slower
  // (docs/benchmarks.md), although no pixel of it took that branch.
#ifndef ENLARGED
  {
    // At the input's size, or smaller (each output pixel then drawn from the input pixel
    // it lies in).
    vec2 t = texel(uField, q).xy;
    float scale = windowScale(q);
    ink = primitiveInk(phasesFrom(texel(uGrid, q).zw, t, scale, off, t), t, scale, b, fix, sMaxDrop, delta, hatch);
    if (!scaled) imageStore(uStyle, p, vec4(hatch ? 1.0 : 0.0));
  }
#else
  {
    // ENLARGED, uOutScale >= 2 (RenderStage::runScaled picks this program). An input
    // pixel covers uOutScale output pixels a side, and its phases alone would draw its
    // piece of the lattice with a step at its edges where the next pixel's
    // phases place the lattice a little elsewhere: ragged dot edges, and at a defect of
    // the lattice (a dislocation, where the phases jump) a square block of ink uOutScale
    // pixels wide where the input's own size draws a speck. So each output pixel takes
    // the four input pixels about it. Where their phases place the lattice alike (within
    // a quarter of the spacing, well short of the half where a phase wraps), their places
    // are interpolated bilinearly, so edges run smooth and a slip of the lattice is a
    // smooth shift. Where they do not, at a dislocation, each one's primitives are drawn
    // and their ink is interpolated, then sharpened back towards a printed edge: the
    // shapes change across the defect over one input pixel, merging there, instead of
    // being cut at its edge.
    vec2 f = P - 0.5;
    ivec2 q0 = ivec2(floor(f));
    vec2 w = f - vec2(q0);
    int iq = (w.x >= 0.5 ? 1 : 0) + (w.y >= 0.5 ? 2 : 0);  // q, the pixel P lies in
    vec2 t = texel(uField, q).xy;
    vec2 uk[4];
    float wk[4], sk[4];
    for (int k = 0; k < 4; ++k) {
      ivec2 qk = clamp(q0 + ivec2(k & 1, k >> 1), ivec2(0), inSize - 1);
      sk[k] = windowScale(qk);
      wk[k] = ((k & 1) != 0 ? w.x : 1.0 - w.x) * ((k >> 1) != 0 ? w.y : 1.0 - w.y);
      uk[k] = phasesFrom(texel(uGrid, qk).zw, texel(uField, qk).xy, sk[k], P - (vec2(qk) + 0.5), t);
    }
    vec2 u = uk[iq];
    vec2 du = vec2(0.0);
    bool split = false;
    for (int k = 0; k < 4; ++k) {
      float dd = uSpacing * sk[k];
      vec2 e = vec2(wrapHalf(uk[k].x - u.x, dd), wrapHalf(uk[k].y - u.y, dd));
      if (max(abs(e.x), abs(e.y)) > 0.25 * dd) split = true;
      du += wk[k] * e;
    }
    if (!split) {
      ink = primitiveInk(u + du, t, sk[iq], b, fix, sMaxDrop, delta, hatch);
    } else {
      float blended = 0.0;
      for (int k = 0; k < 4; ++k) blended += wk[k] * primitiveInk(uk[k], t, sk[k], b, fix, sMaxDrop, delta, hatch);
      // Three times the slope: an edge the blend spreads over one input pixel is printed
      // over a third of it, and a shape of less than a sixth of the weight fades out.
      ink = clamp((blended - 0.5) * 3.0 + 0.5, 0.0, 1.0);
    }
  }
#endif
  float v = 1.0 - ink;
  if (uDrawLines != 0) {
    float line = scaled ? clamp((textureLod(uLines, P / vec2(inSize), 0.0).r - 0.5) * uOutScale + 0.5, 0.0, 1.0)
                        : texel(uLines, p).r;
    v = min(v, line);
  }
  imageStore(uOut, p, vec4(v));
}
