#version 450
// FDoG, first stage (Kang et al. 2007, Eq. 6-7): a 1D DoG across the flow, sampled on the
// line through x along the gradient direction, f = G_sc - rho G_ss, ss = 1.6 sc.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uLum;   // bilinear
layout(binding = 1) uniform sampler2D uEtf;   // nearest
layout(r32f, binding = 0) uniform writeonly image2D uDog;
uniform float uSigmaC;
uniform float uRho;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDog);
  if (p.x >= size.x || p.y >= size.y) return;
  vec2 t = texelFetch(uEtf, p, 0).xy;
  vec2 g = vec2(t.y, -t.x);  // across the flow
  float ss = 1.6 * uSigmaC;
  int S = int(ceil(3.0 * ss));
  vec2 inv = 1.0 / vec2(size);
  vec2 pc = vec2(p) + 0.5;
  float sc = 0.0, sw = 0.0, wc = 0.0, ws = 0.0;
  for (int s = -S; s <= S; ++s) {
    float I = texture(uLum, (pc + float(s) * g) * inv).r;
    float s2 = float(s * s);
    float gc = exp(-0.5 * s2 / (uSigmaC * uSigmaC));
    float gs = exp(-0.5 * s2 / (ss * ss));
    sc += gc * I; wc += gc;
    sw += gs * I; ws += gs;
  }
  imageStore(uDog, p, vec4(sc / wc - uRho * sw / ws));
}
