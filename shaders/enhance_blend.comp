#version 450
#include "common.glsl"
// Dot-shape enhancement (§6.4), last pass: w G' + (1 - w) G'', with G' the phases from the
// cell centres (enhance_prime.comp) and G'' the stripe synthesis run on G'. w falls with
// the distance from the cell centre ("inversely proportional"), linearly from 1 there to
// 0 at uReach (PipelineParams::enhanceReach), so that the dot cores take the regular
// shapes of G' and the rest, the cell borders above all, the continuous stripes of G''.
// Phases blend as angles: G' is moved toward G'' the shorter way round its period, then
// folded.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;   // nearest: G''
layout(binding = 1) uniform sampler2D uPrime;  // nearest: G'
layout(binding = 2) uniform sampler2D uSeeds;
layout(binding = 3) uniform sampler2D uMarks;
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
uniform float uSpacing;
uniform float uReach;
#include "enhance_common.glsl"
#include "scale_common.glsl"
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  vec4 g2 = texel(uGrid, p);
  vec2 v;
  if (!cellOffset(p, v)) {
    imageStore(uDst, p, g2);
    return;
  }
  float w = clamp(1.0 - length(v) / (uReach * windowScale(p)), 0.0, 1.0);
  float d = uSpacing;
  vec2 x1 = texel(uPrime, p).zw;
  vec2 x = g2.zw + w * vec2(wrapHalf(x1.x - g2.z, d), wrapHalf(x1.y - g2.w, d));
  x -= d * floor(x / d);
  imageStore(uDst, p, vec4(periodicS(x.x, d), periodicS(x.y, d), x));
}
