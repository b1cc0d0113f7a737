#version 450
#include "common.glsl"
// Tone feedback (not in the paper; docs/method.md §7): one round of a closed loop that
// makes the rendered frame's local tone the tone map's. The render is blurred at the
// scale where dots stop being seen and only tone is (sigma = d / 2), the tone map at the
// same scale, and their difference is added to a correction the next render adds to the
// primitives' tone (render.comp, uToneFix): fix += T_blur - O_blur. At half the frame's
// size (gauss_decimate.comp takes the frames there): the correction is as smooth as the
// blur, and the render reads it bilinearly.
//
// Why: Appendix B's tone, and the exact coverage of any layout, give a pixel's ink for an
// ideal lattice; a real one has cells stretched, squeezed or merged, and on video the
// warped grid's cells change from frame to frame, so the same tone came out lighter or
// darker as the lattice moved, a flicker at the scale of a few dots (docs/coherence.md).
// The loop sees the ink actually drawn, so the tone a few dots wide follows the picture
// whatever the lattice does; only the primitives' sizes change, never their places.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uOutBlur;     // the render, blurred
layout(binding = 1) uniform sampler2D uToneBlur;    // the tone map, blurred
layout(r32f, binding = 0) uniform image2D uFix;     // the correction, in tone
uniform int uFirst;      // 1: the frame's first round (the correction starts at zero)
uniform float uLimit;    // |fix| at most this: where the lines alone are darker than the
                         // tone, no primitive can lighten it, and the correction must not grow
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uFix);
  if (p.x >= size.x || p.y >= size.y) return;
  float fix = uFirst != 0 ? 0.0 : imageLoad(uFix, p).r;
  fix += texel(uToneBlur, p).r - texel(uOutBlur, p).r;
  imageStore(uFix, p, vec4(clamp(fix, -uLimit, uLimit)));
}
