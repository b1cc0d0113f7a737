#include "pipeline/stages.h"

#include <algorithm>
#include <cmath>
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
  temporal_ = temporal;
  gpu::ensureTexture(dog, w, h, GL_R32F);
  gpu::ensureTexture(lines, w, h, GL_RG16F);
  gpu::ensureTexture(lineMargin, w, h, GL_RG32F);
  gpu::ensureTexture(etfMap, w, h, GL_RGBA16F);
  gpu::ensureTexture(etfTmp, w, h, GL_RGBA32F);
  const size_t blocks = static_cast<size_t>((w + kCarryBlock - 1) / kCarryBlock) * ((h + kCarryBlock - 1) / kCarryBlock);
  if (blockMax_.size() != blocks * sizeof(std::uint32_t)) blockMax_ = gpu::Buffer(blocks * sizeof(std::uint32_t));
  hostBlockMax_.assign(blocks, 0);
  if (!temporal) return;
  gpu::ensureTexture(etfStart, w, h, GL_RGBA16F);
  gpu::ensureTexture(prevLines, w, h, GL_RG16F);
  gpu::ensureTexture(prevEtf, w, h, GL_RGBA16F);
}

// In px from the changed blocks, rounded to blocks only where a pass's region is.
// The ETF: the start's Sobel, then each iteration's x and y halves of radius mu.
static int etfReachPx(const PipelineParams& p, int iterations) { return 1 + 2 * iterations * p.etf.radius; }

int LineStage::etfReach(int iterations) const { return carryBlocks(etfReachPx(params_, iterations)); }

int LineStage::lineReach(int etfIterations) const {
  // Past the ETF's reach: the flow curve's U unit steps and the bilinear tap at its end,
  // and the antialiasing's one pixel (fdog_flow.comp, fdog_aa.comp); the DoG across the
  // flow reads the luminance, which every frame computes whole, and the ETF at its own
  // pixel. (Beyond its reach the ETF is carried, and as it would be computed.)
  return carryBlocks(etfReachPx(params_, etfIterations) + flowSteps() + 1 + 1);
}

int LineStage::dogMargin(int etfIterations) const {
  // The antialiasing reads the margin map a pixel round; the margin map, the DoG along
  // the flow curves (both this frame's scratch).
  return lineReach(etfIterations) + carryBlocks(1 + flowSteps() + 1);
}

int LineStage::flowSteps() const { return gaussianRadius(params_.fdog.sigmaM * params_.effectiveLineScale()); }

bool LineStage::etf(const gpu::Texture& tone, int iterations, const FrameMotion* warm, const CarryBlocks* carry) {
  ScopedPass pass(timer_, "etf");
  // A changed block moves the ETF up to `reach` blocks from it. Each half of the
  // smoothing must see this frame's values over its own radius, and the start and the
  // halves before the last write scratch that only this frame's passes read, so each
  // pass's margin is the reach plus the radii of the halves after it (a region of whole
  // blocks, widened by so many px, rounded out to blocks).
  const int mu = params_.etf.radius, reach = etfReach(iterations), halves = 2 * iterations;
  // Video smooths from a start of its own, so that etfMap holds final results only.
  const gpu::Texture& work = temporal_ ? etfStart : etfMap;
  const gpu::ComputeProgram& init = warm ? etfInitWarm_ : etfInit_;
  if (warm) {
    init.set("uBlend", params_.etfBlend);
    init.sample("uPrevEtf", prevEtf);
    init.sample("uFlow", warm->flow);
    init.sample("uValid", warm->valid);
  }
  start(init, work, tone, glm::ivec4(0), carry, reach + carryBlocks(halves * mu));
  if (temporal_ && params_.carryTolerance > 0.0f && fixedGradientMax <= 0.0f) {
    // The frame's largest gradient, over the blocks just computed and the carried ones as
    // they were (read back: a word a block, after a pass that had to finish before the
    // smoothing anyway). The carried blocks' magnitude weights were relative to the
    // maximum of the frame that last computed every block. Without a carry (its tolerance
    // 0) nothing reads it, and the GPU is not waited for.
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    blockMax_.download(hostBlockMax_.data(), hostBlockMax_.size() * sizeof(std::uint32_t));
    const GLuint bits = *std::max_element(hostBlockMax_.begin(), hostBlockMax_.end());
    float m = 0.0f;
    std::memcpy(&m, &bits, sizeof m);
    if (carry && std::abs(m - carriedMax_) > kCarryGradientDrift * carriedMax_) return false;
    if (!carry) carriedMax_ = m;
  }
  // A carry keeps that maximum for the blocks it computes too, so the frame's blocks weigh
  // their magnitudes alike (and the weights do not follow one pixel's noise from frame to
  // frame).
  const float fixedMax = carry ? carriedMax_ : fixedGradientMax;
  if (fixedMax > 0.0f) {
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    GLuint bits = 0;
    std::memcpy(&bits, &fixedMax, sizeof bits);
    maxMag_.upload(&bits, sizeof bits);
  }
  etfSmooth_.set("uEta", params_.etf.eta);
  etfSmoothFirst_.set("uEta", params_.etf.eta);
  etfSmoothY_.set("uEta", params_.etf.eta);
  etfSmoothY_.storage("MaxMag", maxMag_);
  etfSmooth_.storage("MaxMag", maxMag_);
  // The x half of the first iteration computes each tap's magnitude weight and stores
  // the pixel's factor for every half after it (etf_smooth.comp).
  for (int it = 0; it < iterations; ++it) {
    const gpu::ComputeProgram& x = it == 0 ? etfSmoothFirst_ : etfSmooth_;
    const int after = halves - 2 * it - 1;  // halves after this iteration's x half
    separable(x, etfSmoothY_, work, etfTmp, it + 1 == iterations ? etfMap : work, w_, h_, carry,
              reach + carryBlocks(after * mu), reach + carryBlocks((after - 1) * mu));
  }
  return true;
}

void LineStage::start(const gpu::ComputeProgram& init, const gpu::Texture& out, const gpu::Texture& tone,
                      glm::ivec4 maxRegion, const CarryBlocks* carry, int margin) {
  const GLuint zero = 0;
  maxMag_.upload(&zero, sizeof zero);
  // The gradient is taken on T, not on the raw luminance: Kang et al. smooth the input
  // before the ETF, and on fur and grain the raw gradient's direction is noise, which the
  // isophote pixels would carry into the field (docs/method.md §2).
  init.storage("MaxMag", maxMag_);
  init.storage("BlockMax", blockMax_);
  init.sample("uLum", tone);
  init.image("uEtf", out, GL_WRITE_ONLY);
  init.set("uMaxRegion", maxRegion);
  dispatchCarried(init, carry, margin, w_, h_);
}

float LineStage::gradientMax(const gpu::Texture& tone, const cv::Rect& region) {
  ScopedPass pass(timer_, "etf-max");
  start(etfInit_, etfMap, tone, glm::ivec4(region.x, region.y, region.x + region.width, region.y + region.height));
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  GLuint bits = 0;
  maxMag_.download(&bits, sizeof bits);
  float m = 0.0f;
  std::memcpy(&m, &bits, sizeof m);
  return m;
}

void LineStage::lineMap(const gpu::Texture& lum, const FrameMotion* warm, const CarryBlocks* carry,
                        int etfIterations) {
  ScopedPass pass(timer_, "fdog");
  // The line map changes up to `reach` blocks from a changed one; the antialiasing reads
  // the margin map a pixel round, which reads the DoG along the flow curves (both only this
  // frame's scratch), each a margin past it (dogMargin).
  const int reach = lineReach(etfIterations);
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
  dispatchCarried(dog_, carry, dogMargin(etfIterations), w_, h_);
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
  dispatchCarried(flow_, carry, reach + carryBlocks(1), w_, h_);
  aa_.sample("uMargin", lineMargin);
  aa_.image("uLines", lines, GL_WRITE_ONLY);
  dispatchCarried(aa_, carry, reach, w_, h_);
}

void LineStage::keep() {
  for (auto [from, to] : {std::pair{&etfMap, &prevEtf}, std::pair{&lines, &prevLines}})
    glCopyImageSubData(from->id(), GL_TEXTURE_2D, 0, 0, 0, 0, to->id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
