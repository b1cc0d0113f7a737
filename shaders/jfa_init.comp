#version 450
// Jump flooding (Rong and Tan 2006), seeds: every feature pixel stores its own
// coordinates; other pixels start empty (-1).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uFeatures;   // .z: kind
layout(rg32f, binding = 0) uniform writeonly image2D uSeeds;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uSeeds);
  if (p.x >= size.x || p.y >= size.y) return;
  bool seed = texelFetch(uFeatures, p, 0).z > 0.5;
  imageStore(uSeeds, p, seed ? vec4(vec2(p), 0.0, 0.0) : vec4(-1.0));
}
