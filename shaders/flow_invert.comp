#version 450
#include "common.glsl"
// GPU optical flow (src/flow/gpu_motion.h): one fixed-point step of the forward flow F
// (previous frame -> current) inverted from the backward flow B (current -> previous),
// F(y) = -B(y + F(y)), as temporal::invertFlow does on the CPU (its comment has the
// reasoning). The first step starts from F = -B (uFirst).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uBackward;  // bilinear, clamped to the edge
layout(binding = 1) uniform sampler2D uForward;   // the last step's F (nearest); unread on the first
layout(rg32f, binding = 0) uniform writeonly image2D uOut;
uniform int uFirst;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uOut);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 f = uFirst != 0 ? -texel(uBackward, p).xy : texel(uForward, p).xy;
  vec2 b = texture(uBackward, (vec2(p) + 0.5 + f) / vec2(size)).xy;
  imageStore(uOut, p, vec4(-b, 0.0, 0.0));
}
