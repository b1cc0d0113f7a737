#version 450
#include "common.glsl"
// Luminance of the input (Rec. 601 weights on the stored sRGB values), in [0, 1].
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uRgb;
layout(r32f, binding = 0) uniform writeonly image2D uLum;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uLum);
  if (p.x >= size.x || p.y >= size.y) return;
  vec3 c = texel(uRgb, p).rgb;
  imageStore(uLum, p, vec4(dot(c, vec3(0.299, 0.587, 0.114))));
}
