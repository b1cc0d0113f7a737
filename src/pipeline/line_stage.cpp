#include "pipeline/stages.h"

#include <cstring>

namespace hedcut::detail {

LineStage::LineStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer,
                     SharedScratch& shared, gpu::Texture& dogScratch)
    : etfTmp(shared.rgba),
      dog(dogScratch),
      lineMargin(shared.rg),
      params_(params),
      timer_(timer),
      etfInit_(programs["etf_init.comp"]),
      etfInitWarm_(programs["etf_init.comp#warm"]),
      etfSmooth_(programs["etf_smooth.comp"]),
      etfSmoothFirst_(programs["etf_smooth.comp#first"]),
      etfSmoothY_(programs["etf_smooth.comp#y"]),
      dog_(programs["fdog_dog.comp"]),
      flow_(programs["fdog_flow.comp"]),
      aa_(programs["fdog_aa.comp"]),
      maxMag_(sizeof(GLuint)) {}

void LineStage::resize(int w, int h, bool temporal) {
  w_ = w;
  h_ = h;
  gpu::ensureTexture(dog, w, h, GL_R32F);
  gpu::ensureTexture(lines, w, h, GL_RG16F);
  gpu::ensureTexture(lineMargin, w, h, GL_RG32F);
  gpu::ensureTexture(etfMap, w, h, GL_RGBA16F);
  gpu::ensureTexture(etfTmp, w, h, GL_RGBA32F);
  if (!temporal) return;
  gpu::ensureTexture(prevLines, w, h, GL_RG16F);
  gpu::ensureTexture(prevEtf, w, h, GL_RGBA16F);
}

void LineStage::etf(const gpu::Texture& tone, int iterations, const FrameMotion* warm) {
  ScopedPass pass(timer_, "etf");
  const gpu::ComputeProgram& init = warm ? etfInitWarm_ : etfInit_;
  if (warm) {
    init.set("uBlend", params_.etfBlend);
    init.sample("uPrevEtf", prevEtf);
    init.sample("uFlow", warm->flow);
    init.sample("uValid", warm->valid);
  }
  start(init, tone, glm::ivec4(0));
  if (fixedGradientMax > 0.0f) {
    // A tile: the whole picture's maximum, in place of the one just taken.
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    GLuint bits = 0;
    std::memcpy(&bits, &fixedGradientMax, sizeof bits);
    maxMag_.upload(&bits, sizeof bits);
  }
  etfSmooth_.set("uEta", params_.etf.eta);
  etfSmoothFirst_.set("uEta", params_.etf.eta);
  etfSmoothY_.set("uEta", params_.etf.eta);
  etfSmoothY_.storage("MaxMag", maxMag_);
  etfSmooth_.storage("MaxMag", maxMag_);
  // The x half of the first iteration computes each tap's magnitude weight and stores
  // the pixel's factor for every half after it (etf_smooth.comp).
  for (int it = 0; it < iterations; ++it)
    separable(it == 0 ? etfSmoothFirst_ : etfSmooth_, etfSmoothY_, etfMap, etfTmp, etfMap, w_, h_);
}

void LineStage::start(const gpu::ComputeProgram& init, const gpu::Texture& tone, glm::ivec4 maxRegion) {
  const GLuint zero = 0;
  maxMag_.upload(&zero, sizeof zero);
  // The gradient is taken on T, not on the raw luminance: Kang et al. smooth the input
  // before the ETF, and on fur and grain the raw gradient's direction is noise, which the
  // isophote pixels would carry into the field (docs/method.md §2).
  init.storage("MaxMag", maxMag_);
  init.sample("uLum", tone);
  init.image("uEtf", etfMap, GL_WRITE_ONLY);
  init.set("uMaxRegion", maxRegion);
  init.dispatch2D(w_, h_);
}

float LineStage::gradientMax(const gpu::Texture& tone, const cv::Rect& region) {
  ScopedPass pass(timer_, "etf-max");
  start(etfInit_, tone, glm::ivec4(region.x, region.y, region.x + region.width, region.y + region.height));
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint bits = 0;
  maxMag_.download(&bits, sizeof bits);
  float m = 0.0f;
  std::memcpy(&m, &bits, sizeof m);
  return m;
}

void LineStage::lineMap(const gpu::Texture& lum, const FrameMotion* warm) {
  ScopedPass pass(timer_, "fdog");
  // f = G_sc - rho G_ss over the taps of the wider one, ss = 1.6 sc (Kang et al. 2007,
  // Eq. 7), each normalised over them.
  // Kang et al.'s sigmas at d = 6, scaled so that lines keep their weight at any spacing.
  const float sc = params_.fdog.sigmaC * params_.effectiveLineScale();
  const int half = gaussianRadius(1.6f * sc);
  std::vector<float> k = normalisedHalf(gaussianHalf(1.6f * sc, half));
  const std::vector<float> gc = normalisedHalf(gaussianHalf(sc, half));
  for (size_t i = 0; i < k.size(); ++i) k[i] = gc[i] - params_.fdog.rho * k[i];
  dog_.set("uKernel", k);
  dog_.sample("uLum", lum, gpu::Filter::Linear);
  dog_.sample("uEtf", etfMap);
  dog_.image("uDog", dog, GL_WRITE_ONLY);
  dog_.dispatch2D(w_, h_);
  flow_.set("uWeights", gaussianHalf(params_.fdog.sigmaM * params_.effectiveLineScale()));
  flow_.set("uTau", params_.fdog.tau);
  flow_.set("uWarm", warm ? 1 : 0);
  flow_.set("uHysteresis", params_.fdog.hysteresis);
  flow_.sample("uDog", dog, gpu::Filter::Linear);
  flow_.sample("uEtf", etfMap);
  if (warm) {
    flow_.sample("uPrevLines", prevLines);
    flow_.sample("uFlow", warm->flow);
    flow_.sample("uValid", warm->valid);
  }
  flow_.image("uLines", lineMargin, GL_WRITE_ONLY);
  flow_.dispatch2D(w_, h_);
  aa_.sample("uMargin", lineMargin);
  aa_.image("uLines", lines, GL_WRITE_ONLY);
  aa_.dispatch2D(w_, h_);
}

void LineStage::keep() {
  for (auto [from, to] : {std::pair{&etfMap, &prevEtf}, std::pair{&lines, &prevLines}})
    glCopyImageSubData(from->id(), GL_TEXTURE_2D, 0, 0, 0, 0, to->id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
