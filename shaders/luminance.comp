#version 450
#include "common.glsl"
// Luminance of the input (Rec. 601 weights on the stored sRGB values), in [0, 1], with
// the tone controls applied before anything else sees it (docs/method.md §1): levels
// (black and white points, from --auto-levels), then l^uExponent (the automatic mid-tone
// exponent over --gamma), then --contrast about 0.5. Identity controls skip the maths,
// so the default output is exactly the luminance.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uRgb;
layout(r16, binding = 0) uniform writeonly image2D uLum;  // in [0, 1]: 16-bit unorm
uniform int uAdjust;  // 0: no tone control is on
uniform float uBlack, uWhite, uExponent, uContrast;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uLum);
  if (p.x >= size.x || p.y >= size.y) return;
  vec3 c = texel(uRgb, p).rgb;
  float l = dot(c, vec3(0.299, 0.587, 0.114));
  if (uAdjust != 0) {
    l = clamp((l - uBlack) / max(uWhite - uBlack, 1e-3), 0.0, 1.0);
    if (uExponent != 1.0) l = pow(l, uExponent);
    l = clamp(0.5 + uContrast * (l - 0.5), 0.0, 1.0);
  }
  imageStore(uLum, p, vec4(l));
}
