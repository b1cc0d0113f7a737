#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_motion.h): the occlusion test of Lai et al. 2018 on the
// backward flow B and the forward flow F sampled where B points, as temporal::
// consistencyMask does on the CPU (its comment has the reasoning):
//   valid where |B + F(p + B)|^2 <= 0.01 (|B|^2 + |F(p + B)|^2) + 0.5,
// and p + B within uReach pixels of the previous frame (F sampled at its nearest edge
// pixel past it). The valid pixels are counted, so that the frame loop can tell a scene
// cut by the share of them.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uBackward;  // nearest
layout(binding = 1) uniform sampler2D uForward;   // bilinear, clamped to the edge
layout(r32f, binding = 0) uniform writeonly image2D uValid;
layout(std430, binding = 0) buffer Count { uint validCount; };
uniform float uReach;
// One atomic per work group on the global count, not one per pixel.
shared uint groupCount;
void main() {
  if (gl_LocalInvocationIndex == 0u) groupCount = 0u;
  barrier();
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uValid);
  if (p.x < size.x && p.y < size.y) {
    vec2 b = texel(uBackward, p).xy;
    vec2 src = vec2(p) + b;
    bool inside = all(greaterThanEqual(src, vec2(-uReach))) && all(lessThanEqual(src, vec2(size - 1) + uReach));
    vec2 f = texture(uForward, (src + 0.5) / vec2(size)).xy;
    vec2 s = b + f;
    bool ok = inside && dot(s, s) <= 0.01 * (dot(b, b) + dot(f, f)) + 0.5;
    imageStore(uValid, p, vec4(ok ? 1.0 : 0.0));
    if (ok) atomicAdd(groupCount, 1u);
  }
  barrier();
  if (gl_LocalInvocationIndex == 0u && groupCount > 0u) atomicAdd(validCount, groupCount);
}
