#include "pipeline/pass_util.h"

#include <cmath>

#include "pipeline/pipeline.h"

namespace hedcut::detail {

Programs::Programs(const PipelineParams& params) {
  for (ProgramVariant& v : programVariants(params)) {
    if (v.deferred) deferred_.push_back({v.key, std::move(v.source), v.run});
    else list_.emplace_back(v.key, gpu::ProgramPool::take(v.key, v.source, v.run));
  }
}

const gpu::ComputeProgram& Programs::operator[](std::string_view key) const {
  for (const auto& [k, prog] : list_)
    if (k == key) return *prog;
  for (auto it = deferred_.begin(); it != deferred_.end(); ++it) {
    if (it->key != key) continue;
    list_.emplace_back(it->key, gpu::ProgramPool::take(it->key, it->source, it->run));
    deferred_.erase(it);
    return *list_.back().second;
  }
  throw gpu::GlError("no program " + std::string(key));
}

int gaussianRadius(float sigma) { return sigma > 0.0f ? static_cast<int>(std::ceil(3.0f * sigma)) : 0; }

std::vector<float> gaussianHalf(float sigma, int half) {
  if (half < 0) half = gaussianRadius(sigma);
  std::vector<float> w(static_cast<size_t>(half) + 1, 1.0f);
  for (int i = 1; i <= half; ++i) w[static_cast<size_t>(i)] = std::exp(-0.5f * static_cast<float>(i * i) / (sigma * sigma));
  return w;
}

std::vector<float> normalisedHalf(std::vector<float> w) {
  double sum = w[0];
  for (size_t i = 1; i < w.size(); ++i) sum += 2.0 * w[i];
  for (float& v : w) v = static_cast<float>(v / sum);
  return w;
}

std::vector<float> halfPixelGaussian(float sigma) {
  const int half = gaussianRadius(sigma);
  std::vector<float> w(static_cast<std::size_t>(2 * half));
  float sum = 0.0f;
  for (int k = 0; k < 2 * half; ++k) {
    const float x = static_cast<float>(k - half + 1) - 0.5f;
    w[static_cast<std::size_t>(k)] = std::exp(-x * x / (2.0f * sigma * sigma));
    sum += w[static_cast<std::size_t>(k)];
  }
  for (float& v : w) v /= sum;
  return w;
}

void separable(const gpu::ComputeProgram& xProg, const gpu::ComputeProgram& yProg, const gpu::Texture& src,
               const gpu::Texture& tmp, const gpu::Texture& dst, int width, int height, const CarryBlocks* carry,
               int marginX, int marginY) {
  xProg.set("uDir", glm::ivec2(1, 0));
  xProg.sample("uSrc", src);
  xProg.image("uDst", tmp, GL_WRITE_ONLY);
  dispatchCarried(xProg, carry, marginX, width, height);
  yProg.set("uDir", glm::ivec2(0, 1));
  yProg.sample("uSrc", tmp);
  yProg.image("uDst", dst, GL_WRITE_ONLY);
  dispatchCarried(yProg, carry, marginY, width, height);
}

void bindWindowScale(const gpu::ComputeProgram& prog, const PipelineParams& params, const gpu::Texture& scaleTone) {
  if (!params.adaptive.enabled) return;
  prog.sample("uScaleTone", scaleTone);
  prog.set("uScaleRange", glm::vec2(params.adaptive.minScale, params.adaptive.maxScale));
}

}  // namespace hedcut::detail
