#version 450
#include "common.glsl"
// hedcut-preview: one stage's texture as an RGBA8 picture for the window, on the GPU (no
// read-back). uMode: 0 gray from R (tone, line map, output), 1 gray from G, 2 a stripe
// pattern's t (R or G by uChannel) over [0, d/2], 3 a unit vector field as colour
// (orientation as hue, sign-free), 4 the grid (t0 red, t1 green), 5 RGB as it is (the
// tile mosaic), 6 the output in its ink and paper (R the paper's share, as the CLI
// colours it: io::toOutput).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSource;  // nearest
layout(rgba8, binding = 0) uniform writeonly image2D uView;
uniform int uMode;
uniform int uChannel;
uniform float uSpacing;
uniform vec3 uInk, uPaper;  // mode 6: 8-bit levels, RGB

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uView);
  if (p.x >= size.x || p.y >= size.y) return;
  // A source of another size (a working size's stages) stretched to the view.
  ivec2 src = textureSize(uSource, 0);
  ivec2 q = src == size ? p : min(ivec2((vec2(p) + 0.5) * vec2(src) / vec2(size)), src - 1);
  vec4 v = texel(uSource, q);
  vec3 c;
  if (uMode == 0) c = vec3(v.r);
  else if (uMode == 1) c = vec3(v.g);
  else if (uMode == 2) c = vec3((uChannel == 0 ? v.r : v.g) / (0.5 * uSpacing));
  else if (uMode == 3) {
    float a = atan(v.y, v.x) * 2.0;  // a tangent and its negation are one orientation
    c = 0.5 + 0.5 * vec3(cos(a), cos(a - 2.094), cos(a + 2.094));
  } else if (uMode == 5) c = v.rgb;
  else if (uMode == 6) c = (uInk + (uPaper - uInk) * clamp(v.r, 0.0, 1.0)) / 255.0;
  else c = vec3(v.r / (0.5 * uSpacing), v.g / (0.5 * uSpacing), 0.0);
  imageStore(uView, p, vec4(clamp(c, 0.0, 1.0), 1.0));
}
