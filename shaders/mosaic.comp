#version 450
#include "common.glsl"
// Tile mosaics (§7.3): one square per Voronoi cell of the grid intersections, centred on
// the cell's intersection, turned to the feature flow there, of side sqrt(N) - s (N the
// cell's pixel count, s = --tile-gap; at most what stays inside the cell, cell_stats.comp)
// and coloured with the cell's mean input colour; the
// gaps between the tiles are the paper colour. Each pixel draws the tile of its own cell,
// with the covered share of its footprint as coverage (the product of the two slabs'
// covered shares along the tile's axes, exact for axis-aligned tiles).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSeeds;
layout(binding = 1) uniform sampler2D uField;  // unit tangents
layout(std430, binding = 0) readonly buffer Cells { uvec4 cells[]; };
layout(std430, binding = 1) readonly buffer Inscribed { uint inscribed[]; };
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;  // RGB
uniform float uGap;
uniform float uDelta;
uniform vec3 uPaper;  // RGB in [0, 1]
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uOut);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 s = texel(uSeeds, p).xy;
  vec3 colour = uPaper;
  if (s.x >= 0.0) {
    uint idx = uint(s.y) * uint(size.x) + uint(s.x);
    uvec4 cell = cells[idx];
    float n = float(cell.x);
    // The paper's side sqrt(N) - s, at most what stays inside the cell with half the gap
    // to spare. The bound runs a quarter pixel past the cell's edge midpoints: the edges
    // of pixel-seeded cells are jagged by half a pixel, and the strict bound shrank every
    // tile well below sqrt(N) - s (GpuPipeline.MosaicTilesDoNotOverlapAndTakeTheInputsColours
    // counts the borders where tiles touch, far fewer with this than with half a pixel).
    float half_ = max(min(0.5 * (sqrt(n) - uGap), uintBitsToFloat(inscribed[idx]) + 0.25 - 0.5 * uGap), 0.0);
    vec2 t = texel(uField, ivec2(s)).xy;
    vec2 nrm = vec2(-t.y, t.x);
    vec2 off = (vec2(p) + 0.5) - (s + 0.5);  // pixel centre from the tile's centre
    float a = dot(off, t), b = dot(off, nrm);
    // Share of the footprint within |a| <= half_ along t, and within |b| <= half_ along n.
    float ca = squareCdf(half_ - a, t, uDelta) - squareCdf(-half_ - a, t, uDelta);
    float cb = squareCdf(half_ - b, nrm, uDelta) - squareCdf(-half_ - b, nrm, uDelta);
    float cover = clamp(ca * cb, 0.0, 1.0);
    vec3 mean = vec3(cell.yzw) / max(n, 1.0) / 255.0;
    colour = mix(uPaper, mean, cover);
  }
  imageStore(uOut, p, vec4(colour, 1.0));
}
