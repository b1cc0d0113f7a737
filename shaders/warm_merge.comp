#version 450
#include "common.glsl"
// Warm start (video), after this frame's own field is in place, at each pixel p whose
// backward flow B is valid (p came from p + B in the previous frame):
//  - the field tensor is blended with the previous one sampled at p + B (bilinear),
//    so orientations do not flicker, and the field recomputed from the blend;
//  - the grid takes the previous grid warped along the backward flow where the flow is
//    valid, and the hashed start at disoccluded pixels, which the refinement then pulls
//    into phase with the kept grid around them (written here rather than by a grid_init
//    pass over the whole frame first: one pass less a warm frame, the same texels);
//  - the reference error of refine_flags.comp moves with the grid (nearest);
//
// The grid is warped as *phases* x0, x1 (t = S(x)), not as the folded distances t: a
// phase varies linearly across the stripes, so bilinear blending of four taps is exact
// for a locally straight grid, where blending folded values goes wrong at every fold
// (0.3 and 0.7 on either side of a grid line blend to 0.5 where the truth is 0.2) and
// repeated resampling rounds the folds off frame after frame. A phase counts along its
// pixel's own window direction (the normal for x0, the tangent for x1), whose sign the
// structure tensor leaves open: each tap's phase is first turned to this pixel's new
// direction (negated where its previous tangent points the other way), then the four
// are unwrapped to the period nearest the tap closest to the sample point, blended and
// wrapped back into [0, d).
//
// A source past the previous frame's edge (content entering the frame; the mask lets
// through those up to PipelineParams::edgeReach spacings out) takes the phases at the
// nearest edge point carried on along their gradient there: a grid is locally a linear
// phase, so this continues the lattice past the edge as the picture's own grid would
// have, and the entering strip slides in with it instead of being synthesised anew (and
// differently) every frame.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uPrevGrid;     // nearest: (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uPrevTensor;   // bilinear: previous field tensors
layout(binding = 2) uniform sampler2D uValid;
layout(binding = 4) uniform sampler2D uFlow;         // backward flow, pixels
layout(binding = 5) uniform sampler2D uPrevField;    // nearest: previous unit tangents
layout(rgba16f, binding = 0) uniform image2D uTensor;  // read-write: this frame's
layout(rg16_snorm, binding = 1) uniform writeonly image2D uField;
layout(rgba32f, binding = 2) uniform writeonly image2D uGrid;
layout(binding = 6) uniform sampler2D uPrevRefErr;   // nearest: refine_ref.comp's reference
layout(r32f, binding = 3) uniform writeonly image2D uRefErr;
uniform float uFieldBlend;  // weight of the previous frame's tensor
uniform int uTurnReach;     // px: the flow's curl is taken over this reach (0: not turned)
uniform float uSpacing;
uniform uint uSeed;         // the hashed start's (grid_init.comp's)

float unwrapNear(float x, float ref, float d) { return x - d * floor((x - ref) / d + 0.5); }

// The previous grid's phases at pixel c, counted along this pixel's direction tc (the
// twin of phase_common.glsl's, on the previous frame's grid and field).
vec2 phasesToward(ivec2 c, vec2 tc) {
  vec2 x = texel(uPrevGrid, c).zw;
  return dot(texel(uPrevField, c).xy, tc) < 0.0 ? -x : x;
}
// Their change per pixel along `step` (one pixel into the frame) from edge pixel c: the
// mean of three one-pixel differences, each well under half a period, so unwrapping each
// is safe where a longer baseline could wrap.
vec2 edgeGradient(ivec2 c, ivec2 step, vec2 tc, ivec2 size, float d) {
  vec2 sum = vec2(0.0);
  vec2 prev = phasesToward(c, tc);
  for (int k = 1; k <= 3; ++k) {
    vec2 x = phasesToward(clamp(c + k * step, ivec2(0), size - 1), tc);
    sum += vec2(wrapHalf(x.x - prev.x, d), wrapHalf(x.y - prev.y, d));
    prev = x;
  }
  return sum / 3.0;
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uGrid);
  if (p.x >= size.x || p.y >= size.y) return;
  if (texel(uValid, p).r < 0.5) {
    imageStore(uGrid, p, hashedGridStart(p, uSeed, uSpacing));
    return;
  }
  vec2 q = vec2(p) + texel(uFlow, p).xy;  // source position, pixel-centre units
  vec4 warpedTensor = texture(uPrevTensor, (q + 0.5) / vec2(size));
  // Turned with the picture (PipelineParams::fieldTurnReach): bilinear sampling carries a
  // tensor to its new place but not to its new orientation, so on a turning picture the
  // warped field lagged the content the warped phases follow, the more the heavier its
  // blend. The local rotation is the backward flow B's curl over ±uTurnReach px: a turn by
  // theta from the previous frame to this one gives dBx/dy - dBy/dx = 2 sin theta. (Its
  // full Jacobian, stretch and shear too, was noisier: docs/coherence.md.)
  if (uTurnReach > 0) {
    ivec2 rx = ivec2(uTurnReach, 0), ry = ivec2(0, uTurnReach);
    float dBxdy = texel(uFlow, clamp(p + ry, ivec2(0), size - 1)).x - texel(uFlow, clamp(p - ry, ivec2(0), size - 1)).x;
    float dBydx = texel(uFlow, clamp(p + rx, ivec2(0), size - 1)).y - texel(uFlow, clamp(p - rx, ivec2(0), size - 1)).y;
    float w = 0.25 * (dBxdy - dBydx) / float(uTurnReach);
    mat2 R = mat2(cos(w), sin(w), -sin(w), cos(w));
    mat2 T = R * mat2(warpedTensor.x, warpedTensor.y, warpedTensor.y, warpedTensor.z) * transpose(R);
    warpedTensor.xyz = vec3(T[0][0], T[0][1], T[1][1]);
  }
  vec4 tensor = mix(imageLoad(uTensor, p), warpedTensor, uFieldBlend);
  imageStore(uTensor, p, tensor);
  vec2 tc = majorEigenvector(tensor.x, tensor.y, tensor.z);
  imageStore(uField, p, vec4(tc, 0.0, 0.0));

  float d = uSpacing;
  vec2 qc = clamp(q, vec2(0.0), vec2(size - 1));
  vec2 past = q - qc;  // how far past the edge the source lies (0 inside)
  q = qc;
  vec2 base = floor(q);
  vec2 f = q - base;
  ivec2 b = ivec2(base);
  ivec2 taps[4] = ivec2[4](b, b + ivec2(1, 0), b + ivec2(0, 1), b + ivec2(1, 1));
  vec2 ph[4];
  for (int k = 0; k < 4; ++k) ph[k] = phasesToward(clamp(taps[k], ivec2(0), size - 1), tc);
  int ref = (f.x < 0.5 ? 0 : 1) + (f.y < 0.5 ? 0 : 2);
  vec2 u[4];
  for (int k = 0; k < 4; ++k)
    u[k] = vec2(unwrapNear(ph[k].x, ph[ref].x, d), unwrapNear(ph[k].y, ph[ref].y, d));
  vec2 x = mix(mix(u[0], u[1], f.x), mix(u[2], u[3], f.x), f.y);
  ivec2 edge = ivec2(round(qc));
  if (past.x != 0.0) x += edgeGradient(edge, ivec2(past.x < 0.0 ? 1 : -1, 0), tc, size, d) * -abs(past.x);
  if (past.y != 0.0) x += edgeGradient(edge, ivec2(0, past.y < 0.0 ? 1 : -1), tc, size, d) * -abs(past.y);
  x -= d * floor(x / d);
  vec4 g = vec4(periodicS(x.x, d), periodicS(x.y, d), x);
  imageStore(uGrid, p, g);
  imageStore(uRefErr, p, texel(uPrevRefErr, clamp(taps[ref], ivec2(0), size - 1)));
}
