#include "pipeline/stages.h"

#include <cmath>

namespace hedcut::detail {

std::vector<core::MbaPoint> mbaPoints(const FieldStage& stage, const cv::Rect& region, glm::ivec2 origin,
                                      size_t& featureCount, const std::function<void(int, int)>& eachPixel) {
  // One point per 2 x 2 pixel block of the picture (the first feature pixel in raster
  // order): the approximation's finest lattice is far coarser (mbaFinestCell), so the
  // field hardly changes, and the CPU work falls to about a third (docs/benchmarks.md,
  // "The MBA's time"); every line keeps points, being at least a pixel wide.
  // The blocks are the picture's (origin even), so tiles take the points the whole would.
  std::vector<core::MbaPoint> pts;
  const int x0 = region.x & ~1, y0 = region.y & ~1;
  const int bw = (region.x + region.width - x0 + 1) / 2;
  std::vector<unsigned char> taken(static_cast<size_t>(bw) * ((region.y + region.height - y0 + 1) / 2), 0);
  featureCount = 0;
  stage.visitFeatures(region, [&](int x, int y, float tx, float ty) {
    ++featureCount;
    if (eachPixel) eachPixel(x, y);
    unsigned char& block = taken[static_cast<size_t>((y - y0) / 2) * bw + (x - x0) / 2];
    if (block) return;
    block = 1;
    pts.push_back({static_cast<float>(x + origin.x), static_cast<float>(y + origin.y), {tx * tx, tx * ty, ty * ty}});
  });
  return pts;
}

FieldStage::FieldStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer)
    : params_(params), timer_(timer), features_(programs["features.comp"]), eval_(programs["mba_eval.comp"]) {}

void FieldStage::resize(int w, int h, bool temporal) {
  w_ = w;
  h_ = h;
  gpu::ensureTexture(field, w, h, GL_RG16_SNORM);
  gpu::ensureTexture(featureMap, w, h, GL_RG16F);
  // The tensors are read only by the next video frame's blend (warm_merge.comp): a still
  // gets a 1 x 1 placeholder for the image binding, which the evaluation does not write
  // (8 bytes a pixel less; docs/benchmarks.md, memory).
  gpu::ensureTexture(tensor, temporal ? w : 1, temporal ? h : 1, GL_RGBA16F);
  if (!temporal) return;
  gpu::ensureTexture(prevField, w, h, GL_RG16_SNORM);
  gpu::ensureTexture(prevTensor, w, h, GL_RGBA16F);
}

void FieldStage::features(const gpu::Texture& lines, const gpu::Texture& tone, const gpu::Texture& etf,
                          const CarryBlocks* carry, int margin) {
  ScopedPass pass(timer_, "features");
  features_.set("uLevels", params_.isophoteLevels);
  features_.set("uUseLines", 1);
  features_.sample("uLines", lines);
  features_.sample("uTone", tone);
  features_.sample("uEtf", etf);
  features_.image("uFeatures", featureMap, GL_WRITE_ONLY);
  dispatchCarried(features_, carry, margin, w_, h_);
}

void FieldStage::visitFeatures(const cv::Rect& region, const std::function<void(int, int, float, float)>& f) const {
  // Read back in strips of rows: the whole map at once was the still's peak of memory
  // (16 bytes a pixel on top of the textures).
  constexpr int kStrip = 64;
  const cv::Rect r = region & cv::Rect(0, 0, w_, h_);
  if (r.empty()) return;
  std::vector<float> feat(static_cast<size_t>(w_) * kStrip * 2);
  for (int y = r.y; y < r.y + r.height; ++y) {
    const int row = (y - r.y) % kStrip;
    if (row == 0) featureMap.downloadRows(y, std::min(kStrip, r.y + r.height - y), 2, feat.data());
    for (int x = r.x; x < r.x + r.width; ++x) {
      const float* v = &feat[(static_cast<size_t>(row) * w_ + x) * 2];
      const float len = std::hypot(v[0], v[1]);  // the kind (features.comp)
      if (len < 0.5f) continue;
      f(x, y, v[0] / len, v[1] / len);
    }
  }
}

void FieldStage::start(bool keepLattice) {
  if (fixedLattice) return;  // a tile: the whole picture's lattice (finish())
  // The same feature pixels give the same lattice: the last one, still uploaded, serves.
  keepLattice_ = keepLattice && lattice;
  if (keepLattice_) return;
  // §4.2 on the CPU, as in the paper: structure tensors (tx^2, tx ty, ty^2) at the
  // feature pixels, scanned in raster order so the result is deterministic.
  ScopedPass pass(timer_, "mba");
  std::vector<core::MbaPoint> pts = mbaPoints(*this, cv::Rect(0, 0, w_, h_), glm::ivec2(0), featureCount_);
  // No feature at all (a flat frame): a constant horizontal flow.
  if (pts.empty()) pts.push_back({0.0f, 0.0f, {1.0f, 0.0f, 0.0f}});
  // The approximation itself runs on a worker thread while the GPU passes that do not
  // need the field (jump flooding, grid start) go on; finish() takes the result.
  mbaJob_ = std::async(std::launch::async, [pts = std::move(pts), w = w_, h = h_, cell = params_.mbaFinestCell] {
    return core::mbaApproximate(pts, w, h, cell);
  });
}

void FieldStage::finish() {
  ScopedPass pass(timer_, "field");
  if (keepLattice_) {
    keepLattice_ = false;
  } else {
    if (!fixedLattice && !mbaJob_.valid()) throw gpu::GlError("field: finish without start");
    const core::MbaLattice m = fixedLattice ? *fixedLattice : mbaJob_.get();
    std::vector<float> flat(static_cast<size_t>(m.cols) * m.rows * 4, 0.0f);
    for (size_t i = 0; i < m.phi.size(); ++i)
      for (int c = 0; c < 3; ++c) flat[i * 4 + static_cast<size_t>(c)] = m.phi[i][static_cast<size_t>(c)];
    gpu::ensureTexture(lattice, m.cols, m.rows, GL_RGBA32F);
    lattice.upload(flat.data(), 4);
    latticeCell_ = m.cell;
  }
  eval_.set("uCell", latticeCell_);
  eval_.set("uOrigin", origin);
  eval_.sample("uLattice", lattice);
  eval_.set("uWriteTensor", tensor.width() == w_ && tensor.height() == h_ ? 1 : 0);
  eval_.image("uTensor", tensor, GL_WRITE_ONLY);
  eval_.image("uField", field, GL_WRITE_ONLY);
  eval_.dispatch2D(w_, h_);
}

void FieldStage::keep() {
  for (auto [from, to] : {std::pair{&tensor, &prevTensor}, std::pair{&field, &prevField}})
    glCopyImageSubData(from->id(), GL_TEXTURE_2D, 0, 0, 0, 0, to->id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
