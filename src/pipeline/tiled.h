#pragma once
// Stills too large for one pass on the GPU (over its texture limit, or over a memory
// budget) drawn in overlapping tiles, with no seam (issue 12; docs/method.md, "Tiles").
//
// Each tile is the part of the picture it keeps (its core) and a margin about it wider
// than anything a pixel's drawing depends on (tileMargin). What reaches further than that
// is made once for the whole picture and handed to every tile: the automatic levels, the
// MBA lattice of §4.2 (from every core's feature pixels), and the seeds of §5.2's jump
// flooding (every core's, and at each tile's inner border the picture's nearest). The
// hashes of the grid start are taken in picture coordinates. So a core draws what the
// untiled picture draws there, to the rounding of the GPU's sampling, and neighbouring
// cores meet without a seam.
#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <vector>

#include "core/params.h"
#include "pipeline/pipeline.h"

namespace hedcut {

struct TileLayout {
  cv::Rect tile;  // the pixels the tile's passes run on, picture coordinates
  cv::Rect core;  // the part of them its output keeps; the cores cover the picture once
};

// GPU memory a still takes per pixel, rounded up from what docs/benchmarks.md, "Memory
// per pixel of a still", measured.
constexpr double kStillBytesPerPixel = 100.0;
// The GPU memory a still may take before it is tiled, unless told otherwise (hedcut
// --gpu-memory; the library's Stylizer).
constexpr double kDefaultStillBudgetBytes = 4096.0 * 1024.0 * 1024.0;

// How far, in pixels, what one pixel draws depends on the picture around it: the reaches
// of the passes from the tone map to the render, added up along the chain.
int tileMargin(const PipelineParams& params);
// The part of it up to the feature map (tone, ETF, FDoG, isophotes): the margin of the
// first round, which only gathers the whole picture's feature pixels.
int tileFeatureMargin(const PipelineParams& params);
// Tile origins and core sizes are multiples of this: even (the 2 x 2 blocks of the MBA's
// points, the half-size tone feedback, the coarse start) and a multiple of the still
// flood's cell (Pipeline::floodCell).
int tileAlign(int floodCell);
// The tiles of a width x height picture for cores of `core` px a side (rounded down to
// `align`, at least `align`) and the margin (rounded up to it).
std::vector<TileLayout> planTiles(int width, int height, int core, int margin, int align);
// The core size that keeps every tile within maxTexture px a side and budgetBytes of GPU
// memory (kStillBytesPerPixel); 0 when the whole picture fits both. Throws
// std::invalid_argument when not even a tile of one aligned core fits.
int autoTileCore(int width, int height, int margin, int align, int maxTexture, double budgetBytes);
// The same for a still drawn with `params` (its margin and alignment).
int autoTileCore(const PipelineParams& params, int width, int height, int maxTexture, double budgetBytes);

namespace detail {

// The feature pixels' flood seeds of the whole picture, one per cell of the still flood
// (jfa_init.comp: a cell's first feature pixel in raster order), found in the first round
// and looked up in the second: each tile's cells start from these, and its inner border's
// cells from the picture's nearest seed (jfa_step.comp's distance and tie rule), so that
// its flood finds what the whole picture's finds.
class SeedIndex {
 public:
  SeedIndex(int width, int height, int cell);
  // A feature pixel at picture (x, y); pixels come in raster order within each cell.
  void add(int x, int y);
  // The cell (gx, gy)'s own seed, or (-1, -1).
  cv::Vec2f own(int gx, int gy) const;
  // The seed nearest the centre of cell (gx, gy), as jfa_step.comp measures and breaks
  // ties, or (-1, -1) when the picture has none.
  cv::Vec2f nearest(int gx, int gy) const;
  // The start seeds of a tile (Pipeline::setStartSeeds): its cells' own, and at the sides
  // that lie inside the width x height picture, the nearest.
  cv::Mat forTile(const cv::Rect& tile, int width, int height) const;

 private:
  static constexpr std::uint16_t kNone = 0xFFFF;
  static constexpr int kBucket = 64;  // pixels
  int cell_, cw_, ch_;
  std::vector<std::uint16_t> offset_;  // per cell: the seed's place in it, or kNone
  int bw_, bh_;
  std::vector<std::vector<cv::Point>> buckets_;
};

}  // namespace detail

// Draws `bgr` (CV_8UC3) in tiles with cores of `core` px, on `pipeline` (its textures
// resized to each tile): the result is what Pipeline::run returns, CV_32FC1 in [0, 1].
// progress(tile, tiles) is called before each tile's passes, over both rounds (the
// feature round, then the drawing round: 2 x tiles calls). Not for the mosaic style
// (std::invalid_argument). The pipeline is left set for whole pictures again. margin < 0:
// tileMargin's (a smaller one is for the tests that show what it guards against).
cv::Mat runTiled(Pipeline& pipeline, const cv::Mat& bgr, int core,
                 const std::function<void(int, int)>& progress = {}, int margin = -1);

}  // namespace hedcut
