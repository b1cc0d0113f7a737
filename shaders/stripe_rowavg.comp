#version 450
#include "common.glsl"
#include "stripe_common.glsl"
#include "refine_common.glsl"
#include "scale_common.glsl"
// Split stripe window, first half: at every pixel q, the average of 2r+1 bilinear samples
// of the pattern along q's own row direction (the tangent for t0, the normal for t1).
// stripe_match.comp then samples this across the flow. The split averages each row along
// the local flow at that row instead of along the centre pixel's straight tangent; see
// docs/method.md for its measured effect.
// BOTH_PATTERNS: both patterns' rows at once, t0's along the tangent into .r and t1's
// along the normal into .g. The two syntheses never read each other's channels
// (stripe_common.glsl: updatedTexel), so iteration k of both at once is iteration k of
// each alone, to the bit, in half the dispatches and with one lookup of the field
// (GridStage::synthesiseBoth; video frames, whose memory budget has room for the second
// channel).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;   // bilinear
layout(binding = 1) uniform sampler2D uField;  // nearest
#ifdef BOTH_PATTERNS
layout(rg16f, binding = 0) uniform writeonly image2D uRows;
#else
layout(r16f, binding = 0) uniform writeonly image2D uRows;
#endif
uniform int uPattern;
void main() {
  ivec2 p = invocationPixel();
  ivec2 size = imageSize(uRows);
  if (p.x >= size.x || p.y >= size.y) return;
  // Warm frames: only rows that an updated pixel's window reads.
  if (blockDistance(p) > float(REFINE_ROWS)) return;
  vec2 t = texel(uField, p).xy;
  vec2 inv = 1.0 / vec2(size);
  vec2 pc = vec2(p) + 0.5;
#ifdef BOTH_PATTERNS
  float scale = windowScale(p);
  vec2 dir0 = t * scale, dir1 = vec2(-t.y, t.x) * scale;
  float sum0 = 0.0, sum1 = 0.0;
#ifdef PAIRED_ROWS
  // The taps j and j + 1 (j = 1, 3, ...) as one bilinear sample at j + 1/2 of twice the
  // weight, on both sides, with the centre (and for an odd radius the last tap) alone:
  // 2 ceil(r / 2) + 1 samples instead of 2r + 1, over the same support. A row runs along
  // its pattern's stripes, where the grid changes slowly, so the midpoint's sample is the
  // two taps' mean to within the bilinear interpolation's curvature.
  vec2 centre = texture(uGrid, pc * inv).xy;
  sum0 = centre.x;
  sum1 = centre.y;
  for (int j = 1; j + 1 <= RADIUS; j += 2) {
    float s = float(j) + 0.5;
    sum0 += 2.0 * (texture(uGrid, (pc + s * dir0) * inv).x + texture(uGrid, (pc - s * dir0) * inv).x);
    sum1 += 2.0 * (texture(uGrid, (pc + s * dir1) * inv).y + texture(uGrid, (pc - s * dir1) * inv).y);
  }
  if (RADIUS % 2 == 1) {
    sum0 += texture(uGrid, (pc + float(RADIUS) * dir0) * inv).x + texture(uGrid, (pc - float(RADIUS) * dir0) * inv).x;
    sum1 += texture(uGrid, (pc + float(RADIUS) * dir1) * inv).y + texture(uGrid, (pc - float(RADIUS) * dir1) * inv).y;
  }
#else
  for (int j = -RADIUS; j <= RADIUS; ++j) {
    sum0 += texture(uGrid, (pc + float(j) * dir0) * inv).x;
    sum1 += texture(uGrid, (pc + float(j) * dir1) * inv).y;
  }
#endif
  imageStore(uRows, p, vec4(sum0 / float(kTaps), sum1 / float(kTaps), 0.0, 0.0));
  return;
#endif
  // The window's scale factor sets the sample step, and so the stripes' period in pixels.
  vec2 rowDir = (uPattern == 0 ? t : vec2(-t.y, t.x)) * windowScale(p);
  float sum = 0.0;
  for (int j = -RADIUS; j <= RADIUS; ++j) {
    vec2 g = texture(uGrid, (pc + float(j) * rowDir) * inv).xy;
    sum += uPattern == 0 ? g.x : g.y;
  }
  imageStore(uRows, p, vec4(sum / float(kTaps)));
}
