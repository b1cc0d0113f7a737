#version 450
// One 1D pass of ETF smoothing (Kang et al. 2007, Eq. 1-4), applied along x then along y
// per iteration (the authors' separable speed-up):
//   t'(x) = normalise( sum_y phi(x,y) t(y) w_s w_m w_d ),
//   w_m = (1 + tanh(eta (g(y) - g(x)))) / 2, w_d = |t(x).t(y)|, phi = sign(t(x).t(y)).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;   // (tx, ty, |g|, 0)
layout(rgba32f, binding = 0) uniform writeonly image2D uDst;
layout(std430, binding = 0) buffer MaxMag { uint maxMagBits; };
uniform ivec2 uDir;
uniform int uRadius;   // mu
uniform float uEta;
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  ivec2 size = imageSize(uDst);
  if (p.x >= size.x || p.y >= size.y) return;
  float inv = 1.0 / max(uintBitsToFloat(maxMagBits), 1e-6);
  vec4 c = texelFetch(uSrc, p, 0);
  float gx = c.z * inv;
  vec2 sum = vec2(0.0);
  for (int i = -uRadius; i <= uRadius; ++i) {
    ivec2 q = p + i * uDir;
    if (q.x < 0 || q.y < 0 || q.x >= size.x || q.y >= size.y) continue;
    vec4 o = texelFetch(uSrc, q, 0);
    float dt = dot(c.xy, o.xy);
    float phi = dt >= 0.0 ? 1.0 : -1.0;
    // (1 + tanh(x)) / 2 = 1 / (1 + exp(-2x)): one exp, where llvmpipe's tanh costs two.
    float wm = 1.0 / (1.0 + exp(-2.0 * uEta * (o.z * inv - gx)));
    float wd = abs(dt);
    sum += phi * o.xy * wm * wd;
  }
  float n = length(sum);
  vec2 t = n > 1e-9 ? sum / n : c.xy;
  imageStore(uDst, p, vec4(t, c.z, 0.0));
}
