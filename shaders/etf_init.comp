#version 450
#include "common.glsl"
#include "carry_common.glsl"
// Edge tangent flow start (Kang, Lee, Chui 2007): the Sobel gradient rotated by 90
// degrees, normalised, with the gradient magnitude kept for the magnitude weight. The
// image-wide maximum magnitude goes to an SSBO (positive floats order like their bits).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uLum;
layout(rgba16f, binding = 0) uniform writeonly image2D uEtf;  // (tx, ty, |g|, 0)
layout(std430, binding = 0) buffer MaxMag { uint maxMagBits; };
// Each block's (16 x 16, a group's) largest magnitude, blocks in rows: a carry computes
// only some blocks, and the frame's maximum is then taken over these, the carried blocks'
// as they were last computed (pipeline/line_stage.cpp).
layout(std430, binding = 1) writeonly buffer BlockMax { uint blockMaxBits[]; };
shared uint groupMax;
// Only the pixels of [x0, x1) x [y0, y1) add to the maximum (tiles, pipeline/tiled.cpp:
// a core's, whose gradient is the whole picture's); x1 <= x0: every pixel.
uniform ivec4 uMaxRegion;
// WARM (video warm frames, the variant "etf_init.comp#warm"): the start blended with the
// previous frame's smoothed flow, so the smoothing iterations continue the previous
// frame's instead of starting over (fewer are needed, and the line map flickers less).
// The previous tangent is taken at the pixel's source along the backward flow, nearest
// (a tangent's sign is arbitrary, so four neighbours cannot be blended), turned to agree
// with this frame's, and mixed with weight uBlend; where the flow is not valid, or the
// mix vanishes, this frame's own start stays. The gradient magnitude (.z) is always this
// frame's. (Blended in this pass rather than in one of its own after it: a pass less.)
#ifdef WARM
layout(binding = 1) uniform sampler2D uPrevEtf;  // (tx, ty, |g|, e), nearest
layout(binding = 2) uniform sampler2D uFlow;     // backward flow, pixels
layout(binding = 3) uniform sampler2D uValid;    // 1 where the flow is consistent
uniform float uBlend;
#endif
void main() {
  ivec2 p = carryPixel();
  ivec2 size = imageSize(uEtf);
  if (gl_LocalInvocationIndex == 0u) groupMax = 0u;
  barrier();
  // No early return before the barriers below: pixels outside the image add nothing.
  if (p.x < size.x && p.y < size.y) {
    float v[9];
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i)
        v[(j + 1) * 3 + (i + 1)] = texel(uLum, clamp(p + ivec2(i, j), ivec2(0), size - 1)).r;
    float gx = (v[2] + 2.0 * v[5] + v[8]) - (v[0] + 2.0 * v[3] + v[6]);
    float gy = (v[6] + 2.0 * v[7] + v[8]) - (v[0] + 2.0 * v[1] + v[2]);
    float mag = length(vec2(gx, gy));
    vec2 t = mag > 1e-6 ? vec2(-gy, gx) / mag : vec2(0.0);
#ifdef WARM
    if (texel(uValid, p).r >= 0.5) {
      // The blend starts from the start rounded to half floats as the image store
      // rounds it on llvmpipe (toward zero), as when the blend was a pass of its own
      // that read the stored start back: the output stays bit-identical to that version
      // on the renderer the tests run on (on a GPU that rounds to nearest, it differs
      // by at most an ulp of a half float here).
      vec2 cur = uintBitsToFloat(floatBitsToUint(t) & uvec2(0xFFFFE000u));
      vec2 prev = texel(uPrevEtf, sourcePixel(uFlow, p, size)).xy;
      if (dot(prev, cur) < 0.0) prev = -prev;
      vec2 m = mix(cur, prev, uBlend);
      float n = length(m);
      if (n > 1e-6) t = m / n;
    }
#endif
    imageStore(uEtf, p, vec4(t, mag, 0.0));
    bool counted = uMaxRegion.z <= uMaxRegion.x ||
                   (all(greaterThanEqual(p, uMaxRegion.xy)) && all(lessThan(p, uMaxRegion.zw)));
    if (counted) atomicMax(groupMax, floatBitsToUint(mag));
  }
  // One image-wide atomic per workgroup instead of one per pixel: on llvmpipe the
  // per-pixel atomics on the one word made the pass markedly slower.
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    ivec2 b = carryBlock();
    blockMaxBits[b.y * ((size.x + 15) / 16) + b.x] = groupMax;
    if (uCarryListed == 0) atomicMax(maxMagBits, groupMax);
  }
}
