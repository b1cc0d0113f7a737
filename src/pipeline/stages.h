#pragma once
// The pipeline's stages (internal to src/pipeline/; Pipeline composes them). Each owns
// its programs, looked up once, and its textures, and takes what it reads from other
// stages as arguments, so a pass's inputs are visible where it is called. A stage's
// video-only state (the previous frame's images, the flow, the refinement) is allocated
// only when `temporal` is asked for.
//
//   ToneStage    upload, luminance, tone map T (§6)
//   CarryStage   video: the blocks of T that changed, whose line passes run again
//   LineStage    edge tangent flow and the FDoG line map (Kang et al. 2007; §3, §4.1)
//   FieldStage   feature pixels, MBA and the feature vector field (§4.1, §4.2)
//   GridStage    jump flooding, grid start, stripe synthesis, phase smoothing (§5), the
//                grid's intersections and the dot-shape enhancement (§6.4)
//   WarmStage    video: flow, warped merge, refinement mask and its reference
//   RenderStage  dots, hatching, style mixing, lines on top (§6.1-6.3, §3)
//   MosaicStage  tile mosaics: intersections, their Voronoi cells, the tiles (§7.3)
#include <opencv2/core.hpp>

#include <functional>
#include <future>
#include <memory>

#include "core/levels.h"
#include "core/mba.h"
#include "pipeline/pass_util.h"

namespace hedcut::detail {

// The motion a warm frame reads: the backward flow (pixels) and where it is valid.
struct FrameMotion {
  const gpu::Texture& flow;
  const gpu::Texture& valid;
};

// Which pixels a masked (warm-frame) pass updates: block distances to the flagged
// blocks and their match weights (refine_dist.comp), and the lists of blocks to dispatch
// (refine_lists.comp).
struct RefineMask {
  const gpu::Texture& dist;
  const gpu::Texture& strength;
  const gpu::Buffer& rowBlocks;
  const gpu::Buffer& matchBlocks;
};

// How far the frame's largest gradient may move, relative to it, before carried ETF blocks,
// whose magnitude weights were relative to the old one, are computed again: every block.
constexpr float kCarryGradientDrift = 0.1f;

class ToneStage {
 public:
  ToneStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer);
  void resize(int w, int h);
  void upload(const cv::Mat& bgr);
  // Luminance with the tone controls (`levels` from --auto-levels, or the identity), then T.
  void run(const core::Levels& levels);
  // --background paper: flat or near-white regions of T become white (background.comp).
  void background();

  gpu::Texture rgb, lum, tone;
  // --adaptive-spacing: T blurred at sigma = d, which the window's scale follows
  // (scale_common.glsl); the stages that place or read the grid take it at construction.
  gpu::Texture spacing;
  gpu::Texture scratch;  // one channel, a temporary of separable passes
  gpu::Texture bgStats, bgTmp;  // --background paper: local mean and mean square

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::ComputeProgram &luminance_, &blur_, &blurY_;
  // --background paper only (null otherwise: programVariants compiles them for it alone).
  const gpu::ComputeProgram *statsFirst_ = nullptr, *stats_ = nullptr, *background_ = nullptr;
  // --adaptive-spacing only: the x and y halves
  const gpu::ComputeProgram *spacingBlur_ = nullptr, *spacingBlurY_ = nullptr;
  int w_ = 0, h_ = 0;
};

// Scratch textures that stages share, since no two of their users are alive at once
// (docs/benchmarks.md, memory): one RGBA32F (the ETF's separable temporary, the stripe
// passes' ping-pong partner) and one RG32F (the FDoG's margin map, the flooding's
// ping-pong partner). Each stage holds a reference and ensures the size it needs; a
// stage that swaps its partner with its own texture (the stripes, the flooding) leaves
// the other stage a texture of the same size and format, whose contents it never reads.
struct SharedScratch {
  gpu::Texture rgba, rg;
};

// Video: compares each frame's T with a reference, block by block (carry_detect.comp). A
// block whose T moved by more than the tolerance at any pixel counts as changed, and its
// reference takes this frame's T; the others keep the T their line results were computed
// from, which stays within the tolerance of every frame since.
class CarryStage {
 public:
  CarryStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer);
  void resize(int w, int h);  // video only
  // reset: every block counts as changed (a cold frame, or a carry the ETF refused).
  CarryBlocks detect(const gpu::Texture& tone, bool reset);
  // The blocks of the last detect() up to `margin` blocks from a changed one, packed
  // x | y << 16 for carry_common.glsl, uploaded once a frame for each margin asked.
  struct List {
    const gpu::Buffer& blocks;
    int count;
  };
  List list(int margin) const;
  // The share of the last detect()'s blocks that a pass of this margin computes.
  double computedShare(int margin) const;

  gpu::Texture ref;

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::ComputeProgram& detect_;
  gpu::Buffer changed_;
  std::vector<std::uint32_t> hostChanged_;
  std::vector<int> hostDist_;  // Chebyshev distance in blocks to the nearest changed one
  // By margin: the list's buffer and count, and the frame it was made for.
  mutable std::vector<gpu::Buffer> lists_;
  mutable std::vector<int> listCount_, listFrame_;
  int frame_ = 0;
  int w_ = 0, h_ = 0, bx_ = 0, by_ = 0;
};

class LineStage {
 public:
  // dog: the tone stage's scratch (the DoG lives from its pass to the next only).
  LineStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer, SharedScratch& shared,
            gpu::Texture& dog);
  void resize(int w, int h, bool temporal);
  // warm: start from this frame's gradient blended with the previous frame's flow.
  // carry: compute only the blocks near a changed one. Returns false, having computed
  // only the start, when the frame's largest gradient, which every block's magnitude
  // weight is relative to, moved by more than kCarryGradientDrift since the carried
  // blocks were computed: the caller then runs it again with every block.
  bool etf(const gpu::Texture& tone, int iterations, const FrameMotion* warm, const CarryBlocks* carry = nullptr);
  // warm: threshold with hysteresis against the previous frame's line map.
  // carry: compute only the blocks near those the ETF (of `etfIterations`) changed.
  void lineMap(const gpu::Texture& lum, const FrameMotion* warm, const CarryBlocks* carry = nullptr,
               int etfIterations = 0);
  // How many blocks from a changed one the ETF of `iterations`, and the line map after it,
  // can change: where the carried passes' final outputs are computed again.
  int etfReach(int iterations) const;
  int lineReach(int etfIterations) const;
  // The widest margin of the line map's passes, in blocks: the DoG's, read along the flow
  // curves of the margin map that the antialiasing reads a pixel round.
  int dogMargin(int etfIterations) const;
  int flowSteps() const;  // U, the flow curve's steps each way (fdog_flow.comp)
  void keep();
  // The largest gradient magnitude of the ETF's start over `region` (this frame's
  // pixels): the ETF's magnitude weight is relative to the image-wide maximum, which
  // tiles take from the whole picture (pipeline/tiled.cpp). Runs the start alone.
  float gradientMax(const gpu::Texture& tone, const cv::Rect& region);

  gpu::Texture etfMap, lines;
  // Video: the ETF's start and the map between iterations, so that etfMap holds only
  // final results (a carried block keeps its own; stills smooth in etfMap itself).
  gpu::Texture etfStart;
  // > 0: the ETF's magnitude weight takes this maximum instead of the frame's own (tiles).
  float fixedGradientMax = 0.0f;
  gpu::Texture &etfTmp, &dog, &lineMargin;  // shared scratch
  gpu::Texture prevEtf, prevLines;  // video

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  // The ETF's start (etf_init.comp, `init` with its variant's own uniforms set) into `out`,
  // the largest gradient over maxRegion (all of it when empty) into maxMag_.
  void start(const gpu::ComputeProgram& init, const gpu::Texture& out, const gpu::Texture& tone, glm::ivec4 maxRegion,
             const CarryBlocks* carry = nullptr, int margin = 0);

  const gpu::ComputeProgram &etfInit_, &etfInitWarm_, &etfSmooth_, &etfSmoothFirst_, &etfSmoothY_, &dog_, &flow_, &aa_;
  gpu::Buffer maxMag_, blockMax_;
  std::vector<std::uint32_t> hostBlockMax_;
  int w_ = 0, h_ = 0;
  bool temporal_ = false;
  float carriedMax_ = 0.0f;  // video: the largest gradient when every block was last computed
};

class FieldStage {
 public:
  FieldStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer);
  void resize(int w, int h, bool temporal);
  // carry: compute only the blocks up to `margin` blocks from a changed one.
  void features(const gpu::Texture& lines, const gpu::Texture& tone, const gpu::Texture& etf,
                const CarryBlocks* carry = nullptr, int margin = 0);
  // Reads the feature pixels back and starts the MBA on a worker thread; finish() waits
  // for it and evaluates the field on the GPU. keepLattice (video, when no block of the
  // feature map changed): the last lattice is evaluated again, the MBA skipped.
  void start(bool keepLattice = false);
  void finish();
  void keep();
  size_t featureCount() const { return featureCount_; }
  // Calls f(x, y, tx, ty) for each feature pixel of `region` (this frame's pixels) in raster
  // order, with its unit tangent; reads the feature map back in strips of rows.
  void visitFeatures(const cv::Rect& region, const std::function<void(int, int, float, float)>& f) const;

  gpu::Texture featureMap, tensor, field, lattice;
  // Tiles of a larger picture (pipeline/tiled.h): this frame's top-left pixel there, and
  // the whole picture's lattice, which start() then takes instead of approximating this
  // frame's own feature pixels.
  glm::ivec2 origin{0, 0};
  std::shared_ptr<const core::MbaLattice> fixedLattice;
  gpu::Texture prevTensor, prevField;  // video

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::ComputeProgram &features_, &eval_;
  std::future<core::MbaLattice> mbaJob_;
  bool keepLattice_ = false;  // this frame's start() kept the last lattice
  float latticeCell_ = 0.0f;  // the uploaded lattice's cell, px
  size_t featureCount_ = 0;
  int w_ = 0, h_ = 0;
};

// The MBA's points from the feature pixels of `region` of a stage's frame, one per 2 x 2
// block, in picture coordinates (the frame's pixel plus `origin`, which is even);
// featureCount is set to the feature pixels seen, each of which also goes to eachPixel(x, y)
// (this frame's pixels) when given.
std::vector<core::MbaPoint> mbaPoints(const FieldStage& stage, const cv::Rect& region, glm::ivec2 origin,
                                      size_t& featureCount, const std::function<void(int, int)>& eachPixel = {});

class GridStage {
 public:
  // scale: ToneStage::spacing, read with --adaptive-spacing only.
  GridStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer, const gpu::Texture& scale,
            SharedScratch& shared);
  void resize(int w, int h, bool temporal);
  void jfa(const gpu::Texture& features, int maxReach, int scale);
  void init(const gpu::Texture& features);
  // mask: update only the pixels near flagged blocks (video warm frames).
  void stripes(int pattern, int iterations, const gpu::Texture& field, bool restartFlat, const RefineMask* mask);
  // Both patterns' `iterations` at once (video frames, split window): the same grid as
  // stripes(0, ...) then stripes(1, ...), to the bit, in half the dispatches
  // (stripe_rowavg.comp, BOTH_PATTERNS). The paper's window takes the two in turn.
  void stripesBoth(int iterations, const gpu::Texture& field, bool restartFlat, const RefineMask* mask);
  void phaseSmooth(const gpu::Texture& field, const RefineMask* mask);
  // Coarse-to-fine start on stills (PipelineParams::coarseStart): the grid start taken to
  // half the resolution, `iterations` of each pattern synthesised there at d / 2 and r / 2,
  // and the result brought back as the full-resolution start (grid_coarse.comp,
  // grid_fine.comp).
  void coarseStart(const gpu::Texture& field, int iterations);
  // The grid's intersections as a feature map (.z = 1) for the flooding, with their
  // sub-pixel places in .xy (intersections.comp): the mosaic and the enhancement only.
  void intersections(const gpu::Texture& field);
  // Dot-shape enhancement (§6.4) into `enhanced`; `grid` is left as it was, since the
  // next video frame warps the grid as synthesised, not as enhanced for rendering.
  void enhance(const gpu::Texture& field);
  void keep();
  // The seeds of the last jfa: per pixel, or per cell when it flooded cells.
  const gpu::Texture& seedMap() const { return seedScale_ > 1 ? coarseSeeds : seeds; }

  gpu::Texture seeds, coarseSeeds, coarseSeedsTmp, grid, rows;
  // Tiles of a larger picture (pipeline/tiled.h): this frame's top-left pixel there, in
  // whose coordinates the seeds and the hashes are taken; and, when not empty, the cells'
  // seeds the next flood starts from instead of this frame's feature pixels (CV_32FC2, one
  // per cell of that flood, picture coordinates, x < 0 for none).
  glm::ivec2 origin{0, 0};
  cv::Mat startSeeds;
  gpu::Texture &seedsTmp, &gridTmp;  // shared scratch
  gpu::Texture prevGrid;  // video
  gpu::Texture bothRows;  // video: both patterns' rows (stripesBoth)
  gpu::Texture marks;                    // intersections (mosaic, enhancement)
  gpu::Texture prime, enhanced, saved;   // enhancement: G', the result, G set aside

 private:
  // Over the whole w x h level, or (masked) over the blocks listed in `blocks`.
  void dispatch(const gpu::ComputeProgram& prog, const gpu::Buffer* blocks, int w, int h) const;
  // Masked updates leave the kept pixels unwritten, so both ping-pong textures must hold
  // them: the target starts as a copy.
  void copyGridToTmp() const;
  // One resolution's split-window synthesis: its programs, grid ping-pong, rows, field, size.
  struct Level {
    const gpu::ComputeProgram &rowAvg, &match;
    gpu::Texture &grid, &tmp, &rows;  // rows: both patterns' where the programs are BOTH_PATTERNS
    const gpu::Texture& field;
    int w, h;
    glm::ivec2 origin;  // the level's top-left pixel in the whole picture, at its resolution
  };
  // pattern -1: both at once, with the BOTH_PATTERNS programs.
  void synthesise(const Level& level, int pattern, int iterations, bool restartFlat, const RefineMask* mask);
  void paperStripes(int pattern, int iterations, const gpu::Texture& field, bool restartFlat, const RefineMask* mask);
  void bindStripeCommon(const gpu::ComputeProgram& p, int pattern, const RefineMask* mask, glm::ivec2 at) const;
  unsigned reseedSalt(int pattern, int it, int iterations, bool restartFlat) const;
  // Mirrored wrapping for the textures the stripe windows read past the border (resize).
  static void mirror(const gpu::Texture& t);

  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::Texture& scale_;
  const Programs& programs_;
  const gpu::ComputeProgram &jfaInit_, &jfaStep_, &init_, &paper_, &rowAvg_, &match_, &smooth_;
  const gpu::ComputeProgram *rowAvgBoth_ = nullptr, *rowAvgPaired_ = nullptr, *matchBoth_ = nullptr;  // stripesBoth, at its first use
  // Compiled only for the settings that run them (null otherwise): the mosaic and the
  // enhancement.
  const gpu::ComputeProgram *intersections_ = nullptr, *enhancePrime_ = nullptr, *enhanceBlend_ = nullptr;
  const gpu::ComputeProgram *coarseRowAvg_ = nullptr, *coarseMatch_ = nullptr, *coarseDown_ = nullptr,
                           *coarseUp_ = nullptr;  // coarseStart only
  int seedScale_ = 1;
  int w_ = 0, h_ = 0;
};

class WarmStage {
 public:
  WarmStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer, const gpu::Texture& scale);
  void resize(int w, int h);  // video only: allocates everything
  void uploadMotion(const cv::Mat& backwardFlow, const cv::Mat& valid);
  // The same from textures already on the GPU (a copy there).
  void copyMotion(const gpu::Texture& backwardFlow, const gpu::Texture& valid);
  // Warps the previous grid and tensors along the backward flow and merges them into
  // this frame's cold start and field (warm_merge.comp).
  void merge(const gpu::Texture& prevGrid, const gpu::Texture& prevTensor, const gpu::Texture& prevField,
             const gpu::Texture& tensor, const gpu::Texture& field, const gpu::Texture& grid);
  // Flags the blocks that need synthesis again and the distance of every block to them.
  void flag(const gpu::Texture& grid, const gpu::Texture& field);
  // The grid error of every pixel synthesis updated (all when not masked).
  void reference(const gpu::Texture& grid, const gpu::Texture& field, bool masked);
  RefineShares refineShares() const;
  void keep();
  FrameMotion motion() const { return {flow, valid}; }
  RefineMask mask() const { return {refineDist, refineStrength, rowBlocks_, matchBlocks_}; }

  gpu::Texture flow, valid, refineFlags, refineDist, refineStrength, refErr, prevRefErr;

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::Texture& scale_;
  const gpu::ComputeProgram &merge_, &flags_, &dist_, &lists_, &ref_;
  // The blocks the masked stripe passes run (refine_lists.comp): the row averages' and the
  // match's, each (groups x, y, z, blocks listed) then one (x, y) a block.
  gpu::Buffer rowBlocks_, matchBlocks_;
  int blocksX_ = 0, blocksY_ = 0;
  int warmFrames_ = 0;  // warm frames run, the refresh's phase
  int w_ = 0, h_ = 0;
};

class RenderStage {
 public:
  RenderStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer, const gpu::Texture& scale);
  void resize(int w, int h, bool temporal);
  // warm: the dot/hatching switch with hysteresis against the previous frame's style.
  void run(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines, const gpu::Texture& field,
           const gpu::Texture& scratch, const FrameMotion* warm);
  // The primitives again into `out`, outW x outH (the input's aspect), from the textures
  // run() drew from (its line shade included): a larger output drawn, not enlarged.
  void runScaled(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines,
                 const gpu::Texture& field, gpu::Texture& out, int outW, int outH) const;
  // One more round of the tone feedback, its render the scaled one (`drawn`: runScaled's
  // output area-averaged back to the frame's size), so that the correction the next
  // runScaled reads is that of the drawing at the output's size, not of the frame's.
  void refit(const gpu::Texture& drawn, const gpu::Texture& scratch);
  void keep();

  gpu::Texture output, lineShade, style;
  gpu::Texture prevStyle;  // video
  // Tone feedback (params.toneFitRounds > 0): the render and the tone map blurred, and
  // the correction the next round's render adds to the primitives' tone.
  // At half the frame's size (tone_fit.comp); the blur's temporary is the scratch run() takes.
  gpu::Texture fitOut, fitTone, toneFix;

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::Texture& scale_;
  const Programs& programs_;
  const gpu::ComputeProgram &blur_, &blurY_, &render_;
  // render.comp's ENLARGED program, looked up (compiled) at the first drawing enlarged by
  // 2 or more.
  mutable const gpu::ComputeProgram* enlarged_ = nullptr;
  // The tone feedback's passes: compiled only with params.toneFitRounds > 0.
  const gpu::ComputeProgram *decimate_ = nullptr, *decimateY_ = nullptr, *fit_ = nullptr;
  // The uniforms and inputs both renders share (uOutScale 1: the frame's own size).
  void bindInputs(const gpu::ComputeProgram& render, const gpu::Texture& tone, const gpu::Texture& grid,
                  const gpu::Texture& lines, const gpu::Texture& field, float outScale, gpu::Filter between) const;
  // A frame blurred at the feedback's sigma and halved into `dst` (gauss_decimate.comp).
  void halfBlur(const gpu::Texture& src, const gpu::Texture& dst, const gpu::Texture& scratch) const;
  // One round: the correction moved by the tone less the blurred render `drawnBlur`.
  void fitRound(const gpu::Texture& drawnBlur, bool first) const;
  int w_ = 0, h_ = 0;
};

// Tile mosaics (§7.3): over the Voronoi cells of the grid's intersections (found and
// flooded by GridStage), each cell's pixel count and mean colour, and a square per cell.
class MosaicStage {
 public:
  MosaicStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer);
  void resize(int w, int h);  // mosaic style only
  // After the flooding: the tiles, from the seeds (each pixel's nearest intersection).
  void render(const gpu::Texture& seeds, const gpu::Texture& rgb, const gpu::Texture& field);

  gpu::Texture colour;  // RGB in [0, 1]

 private:
  const PipelineParams& params_;
  gpu::PassTimer& timer_;
  const gpu::ComputeProgram &stats_, &mosaic_;
  gpu::Buffer cells_;      // (N, sum r, sum g, sum b) per pixel that may be a seed
  gpu::Buffer inscribed_;  // per seed: the largest half-side of a tile inside its cell
  int w_ = 0, h_ = 0;
};

}  // namespace hedcut::detail
