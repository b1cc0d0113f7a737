#version 450
// One direction of a separable Gaussian blur (tone map T of §6, and image metrics).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;
layout(r32f, binding = 0) uniform writeonly image2D uDst;
uniform ivec2 uDir;     // (1,0) or (0,1)
uniform float uSigma;   // pixels; <= 0 copies
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  if (uSigma <= 0.0) { imageStore(uDst, p, texelFetch(uSrc, p, 0)); return; }
  int radius = int(ceil(3.0 * uSigma));
  float sum = 0.0, wsum = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    ivec2 q = clamp(p + i * uDir, ivec2(0), size - 1);
    float w = exp(-0.5 * float(i * i) / (uSigma * uSigma));
    sum += w * texelFetch(uSrc, q, 0).r;
    wsum += w;
  }
  imageStore(uDst, p, vec4(sum / wsum));
}
