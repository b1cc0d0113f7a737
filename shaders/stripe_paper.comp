#version 450
#include "common.glsl"
#include "stripe_common.glsl"
#include "refine_common.glsl"
#include "scale_common.glsl"
// One stripe-synthesis update with the paper's full oriented window (§5.2, Fig. 6): the
// (2r+1) x (2r+1) window W centred on p, rows averaged along the row direction into
// w[i], then matched against S. For t0 (pattern 0) the rows run along the tangent and w
// along the normal; for t1 (pattern 1) the other way round.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;   // bilinear, (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;  // nearest, unit tangent
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
uniform int uPattern;
void main() {
  ivec2 p = invocationPixel();
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  float alpha = refineWeight(blockDistance(p)) * blockStrength(p);
  if (alpha <= 0.0) return;  // kept: uDst already holds it (Pipeline::stripePass)
  vec2 t = texel(uField, p).xy;
  vec2 n = vec2(-t.y, t.x);
  float scale = windowScale(p);  // the window's coverage (end of §5.2)
  vec2 wDir = (uPattern == 0 ? n : t) * scale;
  vec2 rowDir = (uPattern == 0 ? t : n) * scale;
  vec2 inv = 1.0 / vec2(size);
  vec2 pc = vec2(p) + 0.5;
  float w[kTaps];
  for (int k = 0; k < kTaps; ++k) {
    vec2 c = pc + float(k - RADIUS) * wDir;
    float sum = 0.0;
    for (int j = -RADIUS; j <= RADIUS; ++j) {
      vec2 g = texture(uGrid, (c + float(j) * rowDir) * inv).xy;
      sum += uPattern == 0 ? g.x : g.y;
    }
    w[k] = sum / float(kTaps);
  }
  vec4 old = texelFetch(uGrid, p, 0);  // bilinear-bound: an exact fetch
  imageStore(uDst, p, updatedTexel(old, uPattern, updatePhase(w, p), alpha));
}
