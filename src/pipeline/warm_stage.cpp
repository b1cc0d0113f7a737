#include "pipeline/stages.h"

namespace hedcut::detail {

WarmStage::WarmStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer,
                     const gpu::Texture& scale)
    : params_(params),
      timer_(timer),
      scale_(scale),
      merge_(programs["warm_merge.comp"]),
      flags_(programs["refine_flags.comp"]),
      dist_(programs["refine_dist.comp"]),
      lists_(programs["refine_lists.comp"]),
      ref_(programs["refine_ref.comp"]) {}

void WarmStage::resize(int w, int h) {
  w_ = w;
  h_ = h;
  for (gpu::Texture* t : {&valid, &refErr, &prevRefErr}) gpu::ensureTexture(*t, w, h, GL_R32F);
  gpu::ensureTexture(flow, w, h, GL_RG32F);
  for (gpu::Texture* t : {&refineFlags, &refineDist, &refineStrength})
    gpu::ensureTexture(*t, (w + kRefineBlock - 1) / kRefineBlock, (h + kRefineBlock - 1) / kRefineBlock, GL_R32F);
  const int bx = refineDist.width(), by = refineDist.height();
  if (bx != blocksX_ || by != blocksY_) {
    blocksX_ = bx;
    blocksY_ = by;
    const size_t bytes = 4 * sizeof(GLuint) + 2 * sizeof(GLuint) * static_cast<size_t>(bx) * static_cast<size_t>(by);
    rowBlocks_ = gpu::Buffer(bytes);
    matchBlocks_ = gpu::Buffer(bytes);
  }
}

void WarmStage::uploadMotion(const cv::Mat& backwardFlow, const cv::Mat& validMask) {
  cv::Mat f = backwardFlow.isContinuous() ? backwardFlow : backwardFlow.clone();
  cv::Mat v = validMask.isContinuous() ? validMask : validMask.clone();
  if (f.size() != cv::Size(w_, h_) || f.type() != CV_32FC2 || v.size() != f.size() || v.type() != CV_32FC1)
    throw gpu::GlError("warm start: flow or mask does not match the frame");
  flow.upload(f.ptr<float>(), 2);
  valid.upload(v.ptr<float>(), 1);
}

void WarmStage::copyMotion(const gpu::Texture& backwardFlow, const gpu::Texture& validMask) {
  if (backwardFlow.width() != w_ || backwardFlow.height() != h_ || backwardFlow.format() != GL_RG32F ||
      validMask.width() != w_ || validMask.height() != h_ || validMask.format() != GL_R32F)
    throw gpu::GlError("warm start: flow or mask texture does not match the frame");
  glCopyImageSubData(backwardFlow.id(), GL_TEXTURE_2D, 0, 0, 0, 0, flow.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
  glCopyImageSubData(validMask.id(), GL_TEXTURE_2D, 0, 0, 0, 0, valid.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
  gpu::checkGl("warm start: motion copy");
}

void WarmStage::merge(const gpu::Texture& prevGrid, const gpu::Texture& prevTensor, const gpu::Texture& prevField,
                      const gpu::Texture& tensor, const gpu::Texture& field, const gpu::Texture& grid) {
  ScopedPass pass(timer_, "warm-start");
  merge_.set("uFieldBlend", params_.fieldBlend);
  merge_.set("uTurnReach", params_.fieldTurnReach);
  merge_.set("uSpacing", static_cast<float>(params_.spacing));
  merge_.set("uSeed", params_.seed);
  merge_.sample("uPrevGrid", prevGrid);
  merge_.sample("uPrevTensor", prevTensor, gpu::Filter::Linear);
  merge_.sample("uValid", valid);
  merge_.sample("uFlow", flow);
  merge_.sample("uPrevField", prevField);
  merge_.image("uTensor", tensor, GL_READ_WRITE);
  merge_.image("uField", field, GL_WRITE_ONLY);
  merge_.image("uGrid", grid, GL_WRITE_ONLY);
  merge_.sample("uPrevRefErr", prevRefErr);
  merge_.image("uRefErr", refErr, GL_WRITE_ONLY);
  merge_.dispatch2D(w_, h_);
}

void WarmStage::flag(const gpu::Texture& grid, const gpu::Texture& field) {
  ScopedPass pass(timer_, "refine-mask");
  flags_.set("uSpacing", static_cast<float>(params_.spacing));
  flags_.set("uThreshold", params_.refineThreshold);
  flags_.set("uRiseWeight", params_.refineRiseWeight);
  flags_.set("uRefreshPeriod", params_.refreshPeriod);
  flags_.set("uRefreshPhase", params_.refreshPeriod > 0 ? warmFrames_++ % params_.refreshPeriod : 0);
  flags_.sample("uGrid", grid);
  bindWindowScale(flags_, params_, scale_);
  flags_.sample("uField", field);
  flags_.sample("uValid", valid);
  flags_.sample("uFlow", flow);
  flags_.sample("uRefErr", refErr);
  flags_.image("uFlags", refineFlags, GL_WRITE_ONLY);
  flags_.dispatch2D(refineFlags.width(), refineFlags.height());
  dist_.sample("uFlags", refineFlags);
  dist_.image("uDist", refineDist, GL_WRITE_ONLY);
  dist_.image("uStrength", refineStrength, GL_WRITE_ONLY);
  dist_.dispatch2D(refineDist.width(), refineDist.height());
  const GLuint reset[4] = {0, 1, 1, 0};
  rowBlocks_.upload(reset, sizeof reset);
  matchBlocks_.upload(reset, sizeof reset);
  lists_.sample("uRefine", refineDist);
  lists_.storage("RowBlocks", rowBlocks_);
  lists_.storage("MatchBlocks", matchBlocks_);
  lists_.dispatch2D(blocksX_, blocksY_);
}

void WarmStage::reference(const gpu::Texture& grid, const gpu::Texture& field, bool masked) {
  ScopedPass pass(timer_, "refine-ref");
  ref_.set("uSpacing", static_cast<float>(params_.spacing));
  ref_.set("uMasked", masked ? 1 : 0);
  ref_.sample("uGrid", grid);
  bindWindowScale(ref_, params_, scale_);
  ref_.sample("uField", field);
  ref_.sample("uRefine", refineDist);
  ref_.image("uRefErr", refErr, GL_READ_WRITE);
  if (!masked) return ref_.dispatch2D(w_, h_);
  ref_.storage("RefineBlocks", matchBlocks_);
  ref_.dispatchIndirect(matchBlocks_);
}

RefineShares WarmStage::refineShares() const {
  // The same distances the lists are made from (refine_lists.comp): flagged at 0, matched
  // up to the margin, rows averaged up to REFINE_ROWS.
  const std::vector<float> d = refineDist.download(1);
  RefineShares s;
  if (d.empty()) return s;
  for (float v : d) {
    s.flagged += v < 0.5f;
    s.matched += v <= static_cast<float>(kRefineMargin);
    s.rows += v <= static_cast<float>(kRefineRows);
  }
  const double n = static_cast<double>(d.size());
  s.flagged /= n;
  s.matched /= n;
  s.rows /= n;
  return s;
}

void WarmStage::keep() {
  glCopyImageSubData(refErr.id(), GL_TEXTURE_2D, 0, 0, 0, 0, prevRefErr.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
