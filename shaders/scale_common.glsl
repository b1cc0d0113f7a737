// Tone-adaptive spacing (end of §5.2, §7.2): the stripe window's scale factor at a pixel,
// so the local grid spacing is windowScale(p) x d. Phases stay in the window's units
// (period d): a pixel distance is the phase difference times the scale. Compiled in only
// with --adaptive-spacing (programVariants defines ADAPTIVE_SPACING); otherwise the scale
// is the constant 1, and the shaders' code is the same as without this file.
// Texture unit 10: above every unit the including shaders use.
#ifndef SCALE_COMMON_GLSL
#define SCALE_COMMON_GLSL
#ifdef ADAPTIVE_SPACING
layout(binding = 10) uniform sampler2D uScaleTone;  // T blurred at sigma = d, nearest
uniform vec2 uScaleRange;                                   // (scale at black, at white)
float windowScale(ivec2 p) {
  return mix(uScaleRange.x, uScaleRange.y, clamp(texel(uScaleTone, p).r, 0.0, 1.0));
}
#else
float windowScale(ivec2 p) { return 1.0; }
#endif
#endif
