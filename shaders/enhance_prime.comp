#version 450
#include "common.glsl"
// Dot-shape enhancement (§6.4), first pass: G'. Each pixel's phases are measured afresh
// from the centre c of its Voronoi cell (its nearest grid intersection, by jump
// flooding): x0 = (p - c) . n and x1 = (p - c) . t, with n and t the field at the pixel,
// as render.comp reads them, so that the dot rendered from G' is centred on c and its
// shape set by the field alone, not by how the warped stripes happen to cross there. G'
// is discontinuous at the cell borders; the stripe synthesis run on it (G'') and the
// blend (enhance_blend.comp) remove that.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uGrid;   // nearest: G (t0, t1, x0, x1)
layout(binding = 1) uniform sampler2D uField;  // nearest: unit tangents
layout(binding = 2) uniform sampler2D uSeeds;  // nearest: the cell's intersection pixel, or -1
layout(binding = 3) uniform sampler2D uMarks;  // nearest: .xy the intersection's sub-pixel offset
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
uniform float uSpacing;
#include "enhance_common.glsl"
#include "scale_common.glsl"
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 v;
  if (!cellOffset(p, v)) {  // no intersection anywhere: G stays
    imageStore(uDst, p, texel(uGrid, p));
    return;
  }
  vec2 t = texel(uField, p).xy, n = vec2(-t.y, t.x);
  float d = uSpacing;
  vec2 x = vec2(dot(v, n), dot(v, t)) / windowScale(p);  // pixels to phase units
  x -= d * floor(x / d);
  imageStore(uDst, p, vec4(periodicS(x.x, d), periodicS(x.y, d), x));
}
