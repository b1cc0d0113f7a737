#include "pipeline/tiled.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "core/levels.h"
#include "core/mba.h"
#include "pipeline/pass_util.h"

namespace hedcut {
namespace {

int roundUp(int v, int a) { return (v + a - 1) / a * a; }

// Puts the pipeline back to whole pictures however runTiled ends.
struct WholePictureAgain {
  Pipeline& p;
  ~WholePictureAgain() {
    p.setOrigin(0, 0);
    p.setFixedLevels(std::nullopt);
    p.setFixedLattice(nullptr);
    p.setStartSeeds(cv::Mat());
    p.setFixedGradientMax(0.0f);
  }
};

}  // namespace

namespace detail {

SeedIndex::SeedIndex(int width, int height, int cell)
    : cell_(cell),
      cw_((width + cell - 1) / cell),
      ch_((height + cell - 1) / cell),
      offset_(static_cast<size_t>(cw_) * ch_, kNone),
      bw_((width + kBucket - 1) / kBucket),
      bh_((height + kBucket - 1) / kBucket),
      buckets_(static_cast<size_t>(bw_) * bh_) {}

void SeedIndex::add(int x, int y) {
  std::uint16_t& o = offset_[static_cast<size_t>(y / cell_) * cw_ + x / cell_];
  if (o != kNone) return;
  o = static_cast<std::uint16_t>((y % cell_) * cell_ + x % cell_);
  buckets_[static_cast<size_t>(y / kBucket) * bw_ + x / kBucket].push_back({x, y});
}

cv::Vec2f SeedIndex::own(int gx, int gy) const {
  const std::uint16_t o = offset_[static_cast<size_t>(gy) * cw_ + gx];
  if (o == kNone) return {-1.0f, -1.0f};
  return {static_cast<float>(gx * cell_ + o % cell_), static_cast<float>(gy * cell_ + o / cell_)};
}

// Buckets searched ring by ring until no unseen one can hold a nearer seed.
cv::Vec2f SeedIndex::nearest(int gx, int gy) const {
  const float px = (static_cast<float>(gx) + 0.5f) * static_cast<float>(cell_) - 0.5f;
  const float py = (static_cast<float>(gy) + 0.5f) * static_cast<float>(cell_) - 0.5f;
  const int bx = std::clamp(static_cast<int>(px) / kBucket, 0, bw_ - 1);
  const int by = std::clamp(static_cast<int>(py) / kBucket, 0, bh_ - 1);
  float best = std::numeric_limits<float>::infinity();
  cv::Point bestP(-1, -1);
  auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= bw_ || y >= bh_) return;
    for (const cv::Point& s : buckets_[static_cast<size_t>(y) * bw_ + x]) {
      const float dx = static_cast<float>(s.x) - px, dy = static_cast<float>(s.y) - py;
      const float d2 = dx * dx + dy * dy;
      if (d2 < best || (d2 == best && (s.y < bestP.y || (s.y == bestP.y && s.x < bestP.x)))) {
        best = d2;
        bestP = s;
      }
    }
  };
  const int rings = std::max({bx, by, bw_ - 1 - bx, bh_ - 1 - by});
  for (int r = 0; r <= rings; ++r) {
    if (r == 0) {
      visit(bx, by);
    } else {
      for (int i = -r; i <= r; ++i) {
        visit(bx + i, by - r);
        visit(bx + i, by + r);
      }
      for (int j = -r + 1; j <= r - 1; ++j) {
        visit(bx - r, by + j);
        visit(bx + r, by + j);
      }
    }
    // Every bucket past ring r lies at least r buckets from the query's own.
    const float reach = static_cast<float>(r * kBucket);
    if (best < reach * reach) break;
  }
  if (bestP.x < 0) return {-1.0f, -1.0f};
  return {static_cast<float>(bestP.x), static_cast<float>(bestP.y)};
}

cv::Mat SeedIndex::forTile(const cv::Rect& tile, int width, int height) const {
  const int x0 = tile.x / cell_, y0 = tile.y / cell_;
  const int cw = (tile.width + cell_ - 1) / cell_, ch = (tile.height + cell_ - 1) / cell_;
  cv::Mat seeds(ch, cw, CV_32FC2);
  const bool left = tile.x > 0, top = tile.y > 0;
  const bool right = tile.x + tile.width < width, bottom = tile.y + tile.height < height;
  for (int j = 0; j < ch; ++j)
    for (int i = 0; i < cw; ++i) {
      const bool border = (left && i == 0) || (top && j == 0) || (right && i == cw - 1) || (bottom && j == ch - 1);
      seeds.at<cv::Vec2f>(j, i) = border ? nearest(x0 + i, y0 + j) : own(x0 + i, y0 + j);
    }
  return seeds;
}

}  // namespace detail

namespace {

struct Reach {
  int front, grid, back;
};

Reach reachOf(const PipelineParams& p) {
  const float d = static_cast<float>(p.spacing);
  const float ls = p.effectiveLineScale();
  const int r = p.effectiveRadius();
  // One stripe iteration reads its window's corners, r sqrt(2) away, bilinearly.
  const int stripeStep = static_cast<int>(std::ceil(static_cast<float>(r) * std::sqrt(2.0f))) + 1;
  const int etfStep = static_cast<int>(std::ceil(static_cast<float>(p.etf.radius) * std::sqrt(2.0f)));
  // Up to the feature map: the tone blur, the ETF's iterations, FDoG's two kernels (the one
  // along the flow is followed pixel by pixel) and its antialiasing, the isophotes.
  const int front = detail::gaussianRadius(p.toneSigma) + p.etf.iterations * etfStep +
                    detail::gaussianRadius(1.6f * p.fdog.sigmaC * ls) + detail::gaussianRadius(p.fdog.sigmaM * ls) + 4;
  // The grid: both patterns' iterations (the coarse start's reach the same in full
  // pixels), the phase smoothing, the dot-shape enhancement's own synthesis and reach.
  const int synth = p.coarseStart() ? p.coarseIterations + p.fineIterations : p.iterations;
  int grid = 2 * synth * stripeStep + p.phaseSmoothing;
  if (p.enhanceDots)
    grid += 2 * p.enhanceIterations * stripeStep + p.phaseSmoothing + static_cast<int>(std::ceil((p.enhanceReach + 1.0f) * d));
  // The render: a lattice cell each way, the line shade's blur, and each round of the tone
  // feedback (its blur at half size and the render it corrects); the paper background's
  // local statistics.
  const int cell = static_cast<int>(std::ceil(d * std::sqrt(2.0f)));
  int back = cell + detail::gaussianRadius(p.lineShadeSigma());
  back += p.toneFitRounds * (2 * detail::gaussianRadius(p.toneFitSigma()) + 2 + cell);
  if (p.tone.background == Background::Paper) back += detail::gaussianRadius(d);
  return {front, grid, back};
}

}  // namespace

int tileMargin(const PipelineParams& p) {
  const Reach r = reachOf(p);
  return r.front + r.grid + r.back;
}

int tileFeatureMargin(const PipelineParams& p) { return reachOf(p).front; }

int tileAlign(int floodCell) { return std::lcm(2, std::max(floodCell, 1)); }

std::vector<TileLayout> planTiles(int width, int height, int core, int margin, int align) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("planTiles: the picture has no pixels");
  core = std::max(align, core / align * align);
  margin = roundUp(std::max(margin, 0), align);
  std::vector<TileLayout> out;
  for (int y = 0; y < height; y += core)
    for (int x = 0; x < width; x += core) {
      const cv::Rect c(x, y, std::min(core, width - x), std::min(core, height - y));
      const int tx = std::max(0, x - margin), ty = std::max(0, y - margin);
      const int tx1 = std::min(width, c.x + c.width + margin), ty1 = std::min(height, c.y + c.height + margin);
      out.push_back({cv::Rect(tx, ty, tx1 - tx, ty1 - ty), c});
    }
  return out;
}

int autoTileCore(int width, int height, int margin, int align, int maxTexture, double budgetBytes) {
  const double pixels = static_cast<double>(width) * height;
  if (width <= maxTexture && height <= maxTexture && pixels * kStillBytesPerPixel <= budgetBytes) return 0;
  margin = roundUp(margin, align);
  // The largest square tile both allow, less its margins.
  const int side = std::min(maxTexture, static_cast<int>(std::sqrt(budgetBytes / kStillBytesPerPixel)));
  const int core = (side - 2 * margin) / align * align;
  if (core < align)
    throw std::invalid_argument("a tile of " + std::to_string(side) + " px a side cannot hold its " +
                                std::to_string(margin) + "-px margins");
  return core;
}

int autoTileCore(const PipelineParams& params, int width, int height, int maxTexture, double budgetBytes) {
  return autoTileCore(width, height, tileMargin(params), tileAlign(floodCellFor(params)), maxTexture, budgetBytes);
}

cv::Mat runTiled(Pipeline& pipeline, const cv::Mat& bgr, int core, const std::function<void(int, int)>& progress,
                 int margin) {
  const PipelineParams& params = pipeline.params();
  if (params.style == Style::Mosaic) throw std::invalid_argument("tiles: the mosaic style is drawn whole");
  if (bgr.type() != CV_8UC3 || bgr.empty()) throw std::invalid_argument("tiles: expected an 8-bit, 3-channel picture");
  const int width = bgr.cols, height = bgr.rows;
  const int cell = pipeline.floodCell();
  const int align = tileAlign(cell);
  const std::vector<TileLayout> tiles = planTiles(width, height, core, margin < 0 ? tileMargin(params) : margin, align);
  // The feature round needs only the reach of the passes up to the feature map: the same
  // cores with narrower margins.
  const std::vector<TileLayout> featureTiles =
      planTiles(width, height, core, margin < 0 ? tileFeatureMargin(params) : margin, align);
  const int n = static_cast<int>(tiles.size());
  WholePictureAgain reset{pipeline};
  if (params.tone.autoLevels) pipeline.setFixedLevels(core::autoLevels(bgr));

  // Round 0: the picture's largest gradient magnitude, which the ETF's magnitude weight is
  // relative to (etf_init.comp), over each core as the whole picture's passes find it.
  float gradientMax = 0.0f;
  for (int k = 0; k < n; ++k) {
    const TileLayout& t = featureTiles[static_cast<size_t>(k)];
    pipeline.setOrigin(t.tile.x, t.tile.y);
    pipeline.upload(bgr(t.tile));
    pipeline.tonePass();
    gradientMax = std::max(gradientMax, pipeline.gradientMax(t.core - t.tile.tl()));
  }
  // A picture with no gradient at all keeps its own (zero) maximum: the ETF then guards it.
  if (gradientMax > 0.0f) pipeline.setFixedGradientMax(gradientMax);

  // Round 1: every core's feature pixels, as the whole picture's passes find them (the
  // margin is as wide as the passes up to the feature map reach).
  std::vector<core::MbaPoint> points;
  detail::SeedIndex seeds(width, height, cell);
  for (int k = 0; k < n; ++k) {
    const TileLayout& t = featureTiles[static_cast<size_t>(k)];
    if (progress) progress(k, 2 * n);
    pipeline.setOrigin(t.tile.x, t.tile.y);
    pipeline.upload(bgr(t.tile));
    pipeline.tonePass();
    pipeline.etfPass();
    pipeline.lineMapPass();
    pipeline.featurePass();
    const cv::Rect local = t.core - t.tile.tl();
    const std::vector<core::MbaPoint> pts =
        pipeline.featurePoints(local, [&](int x, int y) { seeds.add(x + t.tile.x, y + t.tile.y); });
    points.insert(points.end(), pts.begin(), pts.end());
  }
  // The whole picture's MBA, its points in raster order as one pass takes them.
  std::sort(points.begin(), points.end(),
            [](const core::MbaPoint& a, const core::MbaPoint& b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
  if (points.empty()) points.push_back({0.0f, 0.0f, {1.0f, 0.0f, 0.0f}});  // as FieldStage::start
  pipeline.setFixedLattice(
      std::make_shared<const core::MbaLattice>(core::mbaApproximate(points, width, height, params.mbaFinestCell)));
  points = {};

  // Round 2: each tile drawn with the picture's lattice and seeds, its core kept.
  cv::Mat out(height, width, CV_32FC1);
  for (int k = 0; k < n; ++k) {
    const TileLayout& t = tiles[static_cast<size_t>(k)];
    if (progress) progress(n + k, 2 * n);
    pipeline.setOrigin(t.tile.x, t.tile.y);
    pipeline.setStartSeeds(seeds.forTile(t.tile, width, height));
    const cv::Mat drawn = pipeline.run(bgr(t.tile));
    drawn(t.core - t.tile.tl()).copyTo(out(t.core));
  }
  return out;
}

}  // namespace hedcut
