#version 450
#include "common.glsl"
// Video warm frames: the edge tangent flow's start (etf_init.comp) blended with the
// previous frame's smoothed flow, so the smoothing iterations continue the previous
// frame's instead of starting over (fewer are needed, and the line map flickers less).
// The previous tangent is taken at the pixel's source along the backward flow, nearest
// (a tangent's sign is arbitrary, so four neighbours cannot be blended), turned to agree
// with this frame's, and mixed with weight uBlend; where the flow is not valid, or the
// mix vanishes, this frame's own start stays. The gradient magnitude (.z) is always
// this frame's.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uPrevEtf;  // (tx, ty, |g|, e), nearest
layout(binding = 1) uniform sampler2D uFlow;     // backward flow, pixels
layout(binding = 2) uniform sampler2D uValid;    // 1 where the flow is consistent
layout(rgba16f, binding = 0) uniform image2D uEtf;  // read-write: this frame's start
uniform float uBlend;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uEtf);
  if (p.x >= size.x || p.y >= size.y) return;
  if (texel(uValid, p).r < 0.5) return;
  ivec2 q = sourcePixel(uFlow, p, size);
  vec2 prev = texel(uPrevEtf, q).xy;
  vec4 cur = imageLoad(uEtf, p);
  if (dot(prev, cur.xy) < 0.0) prev = -prev;
  vec2 t = mix(cur.xy, prev, uBlend);
  float n = length(t);
  if (n > 1e-6) cur.xy = t / n;
  imageStore(uEtf, p, cur);
}
