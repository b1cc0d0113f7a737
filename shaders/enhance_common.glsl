// Dot-shape enhancement (§6.4): the offset of pixel p from the centre of its Voronoi
// cell, the sub-pixel place of its nearest grid intersection (intersections.comp), false
// where the flooding found none. Needs uSeeds and uMarks, both nearest.
bool cellOffset(ivec2 p, out vec2 v) {
  vec2 s = texel(uSeeds, p).xy;
  v = vec2(0.0);
  if (s.x < 0.0) return false;
  vec2 c = s + 0.5 + texel(uMarks, ivec2(s)).xy;
  v = vec2(p) + 0.5 - c;
  return true;
}
