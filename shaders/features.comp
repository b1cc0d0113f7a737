#version 450
#include "common.glsl"
#include "carry_common.glsl"
// Feature pixels (§4.1): FDoG line pixels, plus isophote pixels where the tone map
// quantised to q levels changes. An isophote pixel is marked on the darker side of the
// boundary only, so isophotes are one pixel wide. Tangents come from the ETF; where the
// ETF has none (flat luminance) the isophote direction of T itself is used.
// Output kind * (tx, ty): kind 0 none, 1 line, 2 isophote, the length telling which, in
// two half floats (docs/benchmarks.md, memory).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uLines;  // .r: 0 line, 1 white
layout(binding = 1) uniform sampler2D uTone;
layout(binding = 2) uniform sampler2D uEtf;
layout(rg16f, binding = 0) uniform writeonly image2D uFeatures;
uniform int uLevels;        // q, 0 = no isophotes
uniform int uUseLines;      // 0 leaves FDoG lines out of the feature map
int level(ivec2 q, ivec2 size) {
  float T = texel(uTone, clamp(q, ivec2(0), size - 1)).r;
  return min(int(floor(T * float(uLevels))), uLevels - 1);
}
void main() {
  ivec2 p = carryPixel();
  ivec2 size = imageSize(uFeatures);
  if (p.x >= size.x || p.y >= size.y) return;
  float kind = 0.0;
  if (uUseLines != 0 && texel(uLines, p).r < 0.5) kind = 1.0;
  if (kind == 0.0 && uLevels > 1) {
    int l = level(p, size);
    bool edge = (p.x + 1 < size.x && level(p + ivec2(1, 0), size) > l) ||
                (p.x > 0 && level(p - ivec2(1, 0), size) > l) ||
                (p.y + 1 < size.y && level(p + ivec2(0, 1), size) > l) ||
                (p.y > 0 && level(p - ivec2(0, 1), size) > l);
    if (edge) kind = 2.0;
  }
  if (kind == 0.0) {
    imageStore(uFeatures, p, vec4(0.0));
    return;
  }
  vec2 t = texel(uEtf, p).xy;
  if (dot(t, t) < 1e-12) {
    float gx = texel(uTone, clamp(p + ivec2(1, 0), ivec2(0), size - 1)).r -
               texel(uTone, clamp(p - ivec2(1, 0), ivec2(0), size - 1)).r;
    float gy = texel(uTone, clamp(p + ivec2(0, 1), ivec2(0), size - 1)).r -
               texel(uTone, clamp(p - ivec2(0, 1), ivec2(0), size - 1)).r;
    vec2 g = vec2(-gy, gx);
    t = dot(g, g) > 1e-12 ? normalize(g) : vec2(1.0, 0.0);
  }
  imageStore(uFeatures, p, vec4(kind * normalize(t), 0.0, 0.0));
}
