#include <algorithm>

#include "pipeline/stages.h"

namespace hedcut::detail {

void dispatchCarried(const gpu::ComputeProgram& prog, const CarryBlocks* carry, int margin, int width, int height) {
  // Set on every dispatch: a program keeps its uniforms from its last one. (A program
  // without carry_common.glsl has no such uniform, and GL ignores the set.)
  prog.set("uCarryListed", carry ? 1 : 0);
  if (!carry) {
    prog.dispatch2D(width, height);
    return;
  }
  const CarryStage::List l = carry->stage.list(margin);
  prog.storage("CarryList", l.blocks);
  if (l.count > 0) prog.dispatchGroups(l.count);
}

CarryStage::CarryStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer)
    : params_(params), timer_(timer), detect_(programs["carry_detect.comp"]) {}

void CarryStage::resize(int w, int h) {
  w_ = w;
  h_ = h;
  bx_ = (w + kCarryBlock - 1) / kCarryBlock;
  by_ = (h + kCarryBlock - 1) / kCarryBlock;
  gpu::ensureTexture(ref, w, h, GL_R16);
  const size_t n = static_cast<size_t>(bx_) * static_cast<size_t>(by_);
  if (changed_.size() != n * sizeof(std::uint32_t)) changed_ = gpu::Buffer(n * sizeof(std::uint32_t));
  hostChanged_.assign(n, 0);
  hostDist_.assign(n, 0);
  lists_.clear();
  listCount_.clear();
  listFrame_.clear();
}

CarryBlocks CarryStage::detect(const gpu::Texture& tone, bool reset) {
  ScopedPass pass(timer_, "carry");
  ++frame_;
  detect_.set("uTolerance", params_.carryTolerance / 255.0f);
  detect_.set("uReset", reset ? 1 : 0);
  detect_.sample("uTone", tone);
  detect_.image("uRef", ref, GL_READ_WRITE);
  detect_.storage("Changed", changed_);
  detect_.dispatch2D(w_, h_);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  changed_.download(hostChanged_.data(), hostChanged_.size() * sizeof(std::uint32_t));
  // Chebyshev distance in blocks to the nearest changed block: a 3 x 3 chamfer of unit
  // weights, two sweeps, is exact for this metric (a few thousand blocks).
  constexpr int kFar = 1 << 20;
  int changed = 0;
  for (size_t i = 0; i < hostChanged_.size(); ++i) {
    hostDist_[i] = hostChanged_[i] ? 0 : kFar;
    changed += hostChanged_[i] ? 1 : 0;
  }
  auto at = [&](int x, int y) -> int& { return hostDist_[static_cast<size_t>(y) * bx_ + x]; };
  auto sweep = [&](int x, int y, int dy) {
    int& d = at(x, y);
    if (x - 1 >= 0 && dy > 0) d = std::min(d, at(x - 1, y) + 1);
    if (x + 1 < bx_ && dy < 0) d = std::min(d, at(x + 1, y) + 1);
    const int yy = y - dy;
    if (yy < 0 || yy >= by_) return;
    for (int dx = -1; dx <= 1; ++dx)
      if (x + dx >= 0 && x + dx < bx_) d = std::min(d, at(x + dx, yy) + 1);
  };
  for (int y = 0; y < by_; ++y)
    for (int x = 0; x < bx_; ++x) sweep(x, y, 1);
  for (int y = by_ - 1; y >= 0; --y)
    for (int x = bx_ - 1; x >= 0; --x) sweep(x, y, -1);
  return {*this, changed, bx_ * by_};
}

CarryStage::List CarryStage::list(int margin) const {
  const size_t k = static_cast<size_t>(std::max(margin, 0));
  if (lists_.size() <= k) {
    lists_.resize(k + 1);
    listCount_.resize(k + 1, 0);
    listFrame_.resize(k + 1, -1);
  }
  if (listFrame_[k] != frame_) {
    std::vector<std::uint32_t> blocks;
    blocks.reserve(hostDist_.size());
    for (int y = 0; y < by_; ++y)
      for (int x = 0; x < bx_; ++x)
        if (hostDist_[static_cast<size_t>(y) * bx_ + x] <= margin) blocks.push_back(static_cast<std::uint32_t>(x) | static_cast<std::uint32_t>(y) << 16);
    const size_t bytes = std::max<size_t>(hostDist_.size(), 1) * sizeof(std::uint32_t);
    if (lists_[k].size() != bytes) lists_[k] = gpu::Buffer(bytes);
    if (!blocks.empty()) lists_[k].upload(blocks.data(), blocks.size() * sizeof(std::uint32_t));
    listCount_[k] = static_cast<int>(blocks.size());
    listFrame_[k] = frame_;
  }
  return {lists_[k], listCount_[k]};
}

double CarryStage::computedShare(int margin) const {
  if (hostDist_.empty()) return 0.0;
  const auto n = std::count_if(hostDist_.begin(), hostDist_.end(), [&](int d) { return d <= margin; });
  return static_cast<double>(n) / static_cast<double>(hostDist_.size());
}

}  // namespace hedcut::detail
