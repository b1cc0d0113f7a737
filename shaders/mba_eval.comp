#version 450
#include "common.glsl"
// Feature vector field (§4.2): evaluates the cubic B-spline whose control lattice the
// multilevel B-spline approximation built (src/core/mba.cpp; Lee, Wolberg, Shin 1997) for
// the three structure-tensor components, and takes the major eigenvector as the tangent.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uLattice;   // (E, F, G, 0), (m+3) x (n+3), nearest
layout(rgba16f, binding = 0) uniform writeonly image2D uTensor;  // (E, F, G, 0)
// Video only: the next frame blends its tensors with these (warm_merge.comp); a still
// reads only the field.
uniform int uWriteTensor;
layout(rg16_snorm, binding = 1) uniform writeonly image2D uField;     // unit tangent
uniform float uCell;   // lattice spacing in pixels
// This frame's top-left pixel in the lattice's picture (tiles, pipeline/tiled.h; else 0).
uniform ivec2 uOrigin;
float B(int k, float t) {
  float it = 1.0 - t;
  if (k == 0) return it * it * it / 6.0;
  if (k == 1) return (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0;
  if (k == 2) return (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0;
  return t * t * t / 6.0;
}
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uField);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 u = vec2(p + uOrigin) / uCell;
  ivec2 base = ivec2(floor(u));
  vec2 f = u - vec2(base);
  vec3 acc = vec3(0.0);
  for (int l = 0; l < 4; ++l) {
    float bl = B(l, f.y);
    for (int k = 0; k < 4; ++k)
      acc += B(k, f.x) * bl * texel(uLattice, base + ivec2(k, l)).xyz;
  }
  if (uWriteTensor != 0) imageStore(uTensor, p, vec4(acc, 0.0));
  imageStore(uField, p, vec4(majorEigenvector(acc.x, acc.y, acc.z), 0.0, 0.0));
}
