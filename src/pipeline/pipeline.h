#pragma once
// The per-frame hedcut pipeline of the paper (§3-§6.3), one named, timed GPU pass per
// stage. Needs a current OpenGL 4.5 context (gpu::GpuContext). Throws gpu::GlError on a
// GL failure, naming the pass.
//
// Stage order (pass names as they appear in the timings):
//   tone      luminance and the Gaussian-smoothed tone map T (§6)
//   etf       edge tangent flow (Kang et al. 2007)
//   fdog      flow-based DoG line map (Kang et al. 2007) (§4.1)
//   features  line pixels plus isophote pixels (§4.1)
//   mba       structure tensors at feature pixels -> MBA lattice (CPU, §4.2)
//   field     lattice evaluation and major eigenvector per pixel (§4.2)
//   jfa       jump flooding distance to the nearest feature pixel (§5.2)
//   grid-init t0 = S(distance), t1 = hash (§5.2)
//   stripe-t0, stripe-t1  stripe synthesis iterations (§5.2)
//   phase-smooth  phase-preserving smoothing of the synthesised phases (docs/method.md §6)
//   render    dots, hatching, style mixing, lines on top (§6.1-6.3, §3)
#include <opencv2/core.hpp>

#include <functional>
#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "core/mba.h"
#include "core/params.h"
#include "gpu/gl.h"
#include "pipeline/stages.h"

namespace hedcut {

// The images the pipeline keeps on the GPU; each can be read back or, for tests and
// warm starts, written.
enum class Stage {
  Luminance,  // R: luminance
  Tone,       // R: T
  Etf,        // RGBA: (tx, ty, |g|, 0)
  Dog,        // R: DoG across the flow
  Lines,      // RG: (0 line / 1 white, H)
  Features,   // RG: kind * (tx, ty), kind 0 none / 1 line / 2 isophote (the length)
  Tensor,     // RGBA: interpolated (E, F, G, 0); kept for video frames only
  Field,      // RG: unit tangent of the feature vector field
  Seeds,      // RG: coordinates of the nearest feature pixel, -1 if none (per cell of the last jfaPass)
  Grid,       // RG: (t0, t1); set with 2 channels (phases = t) or 4 as GridPhase
  GridPhase,  // RGBA: (t0, t1, x0, x1), the phases x with t = S(x) (stripe_common.glsl)
  Refine,     // R, one texel per refine block: distance in blocks to a block flagged for
              // refining on the last warm frame (refine_flags.comp)
  Output,     // R: the rendered frame in [0, 1]
  Style,      // R: 1 where the last render hatched, 0 where it drew dots (§6.3)
  Mosaic,     // RGBA: the tile mosaic, RGB in [0, 1] (mosaic style only, §7.3)
  RenderGrid,   // RGBA: the grid the primitives are drawn from (the enhanced one with --enhance-dots)
  LineShade,    // R: the lines' local white share the primitives' tone is divided by
  SpacingTone,  // R: T blurred at sigma = d, the window scale's tone (--adaptive-spacing only)
  ToneFix,      // R, half the frame's size: the tone feedback's correction of the primitives'
                // tone, read bilinearly (tone_fit.comp; params.toneFitRounds > 0 only)
};

// Every compute program the pipeline compiles for `params`, with its generated defines
// (loop lengths, the unrolled stripe match) in place: the sources the driver really
// gets. Pipeline compiles these; hedcut-shader-variants writes them out at build time
// for glslangValidator.
struct ProgramVariant {
  const char* key;     // "file.comp" or "file.comp#variant"
  std::string source;
  // Compiled at its first use instead of with the pipeline: what only video frames run,
  // so that a still does not pay for compiling it.
  bool deferred = false;
  // The pixels each invocation writes along x and y (ComputeProgram's run): its RUN and
  // ALONG_Y defines are in `source`.
  glm::ivec2 run{1, 1};
};
std::vector<ProgramVariant> programVariants(const PipelineParams& params);

// The cell a still's jump flooding floods (Pipeline::jfaPass): a third of the finest
// spacing, at least 1 px.
int floodCellFor(const PipelineParams& params);

class Pipeline {
 public:
  explicit Pipeline(const PipelineParams& params);
  // The stages hold references into the pipeline's parameters and programs.
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  const PipelineParams& params() const { return params_; }
  // A stage's texture on the GPU, for a program that shows it without a read-back (the
  // preview); valid until the next resize.
  const gpu::Texture& texture(Stage s) const { return tex(s); }

  // All passes on one frame (CV_8UC3, BGR as OpenCV reads it). Returns the rendered frame,
  // the input's size: CV_32FC1 in [0, 1] (0 ink, 1 paper), or for the mosaic style
  // CV_32FC3, BGR in [0, 1].
  cv::Mat run(const cv::Mat& bgr);

  // Video: one frame, warm-started from the previous frame's grid and field when
  // `motion` is given (and a previous frame was kept), cold otherwise. `backwardFlow`
  // (CV_32FC2) maps each pixel of this frame to its position in the previous one;
  // `valid` (CV_32FC1, 1 or 0) marks where that flow is consistent. Keeps this frame's
  // grid and field for the next call. Or, when the motion was computed on the GPU
  // (motion::GpuMotion), the same two as textures of the frame's size (RG32F, R32F), copied
  // on the GPU with no trip through the CPU; the Mats are then ignored.
  struct Motion {
    cv::Mat backwardFlow;
    cv::Mat valid;
    const gpu::Texture* backwardTexture = nullptr;
    const gpu::Texture* validTexture = nullptr;
    // The largest |backward flow| over the frame, px; < 0: not known, and the frame is
    // never kept whole (below).
    float largest = -1.0f;
  };
  cv::Mat runFrame(const cv::Mat& bgr, const Motion* motion);
  // Forgets the kept frame, so the next runFrame starts cold (a scene cut).
  void dropPrevious() { hasPrevious_ = false; }
  bool hasPrevious() const { return hasPrevious_; }

  // The passes one by one, in order (run() calls exactly these).
  void upload(const cv::Mat& bgr);
  void tonePass();
  // iterations < 0: the parameters' own (etf.iterations). warm: start from this frame's
  // gradient blended with the previous frame's flow (shaders/etf_init.comp, WARM; needs
  // uploadMotion and a kept frame).
  void etfPass(int iterations = -1, bool warm = false);
  // warm: threshold with hysteresis against the previous frame's line map (needs
  // uploadMotion and a kept frame).
  void lineMapPass(bool warm = false);
  void featurePass();
  void fieldPass();      // the mba and field passes: fieldStart() then fieldFinish()
  // Reads the feature pixels back and starts the MBA (CPU) on a worker thread; the passes
  // up to gridInitPass do not need its result, so run() and runFrame() put them between.
  void fieldStart();
  // Waits for the MBA, uploads its lattice and evaluates the field on the GPU.
  void fieldFinish();
  // maxReach > 0 starts the jump steps below it (video warm frames, where only disoccluded
  // pixels use the result): exact for pixels whose nearest seed lies within it. scale > 1
  // floods scale x scale pixel cells, each seeded by its first feature pixel, from the
  // cells' centres: gridInitPass then measures every pixel's distance to its cell's seed,
  // which is a feature pixel at most (2 sqrt(1/2) + sqrt(2)) (scale / 2) px farther than
  // the nearest one (cell centre to pixel twice, plus the seed's offset in its cell).
  void jfaPass(int maxReach = 0, int scale = 1);
  // The cell a still floods: a third of the finest spacing, at least 1 px (floodCellFor).
  int floodCell() const { return floodCellFor(params_); }
  // After jfaPass (stills and cold video frames; warm frames' disoccluded pixels take the
  // hashed start in warmStartPass).
  void gridInitPass();
  // restartFlat: let flat windows restart from the hash (cold starts; see stripe_common.glsl).
  // masked: update only the pixels near blocks refinePass flagged (video warm frames).
  void stripePass(int pattern, int iterations, bool restartFlat = true, bool masked = false);
  // stripePass(0, ...) then stripePass(1, ...), to the bit, in half the dispatches: what
  // video frames run (allocates what a video frame has).
  void stripePassesBoth(int iterations, bool restartFlat = true, bool masked = false);
  // params.phaseSmoothing passes of the phase-preserving 3 x 3 mean
  // (shaders/phase_smooth.comp); masked: only the pixels the masked stripePass updated.
  // Stills with PipelineParams::coarseStart: synthesis at half the resolution first, as the
  // full-resolution iterations' start (after the grid start and the field).
  void coarseStartPass();
  void phaseSmoothPass(bool masked = false);
  // Dot-shape enhancement (§6.4) when params.enhanceDots: the grid to render, from the
  // grid's intersections; the grid itself (what video warps) is left as synthesised.
  void enhancePass();
  // warm: the dot/hatching switch with hysteresis against the previous frame's style.
  void renderPass(bool warm = false);
  // Video passes: uploadMotion puts the flow and mask on the GPU (first, as the ETF's
  // warm start uses them too); warmStartPass warps the previous grid and tensors along
  // the backward flow and merges them into this frame's cold start and field
  // (shaders/warm_merge.comp).
  void uploadMotion(const Motion& motion);
  void warmStartPass();
  // Flags the blocks of the warped grid that need synthesis again (refine_flags.comp)
  // and the distance of every block to them (refine_dist.comp), for masked stripePass.
  void refinePass();
  // After the stripe passes: the grid error of every pixel they updated (all when not
  // masked), the reference the next frame's refinePass measures against (refine_ref.comp).
  void refineReferencePass(bool masked);
  // The shares of blocks the last refinePass flagged, and that the masked passes ran on.
  detail::RefineShares refineShares() const;
  // The last video frame's carry of the line passes (CarryStage; PipelineParams::carryTolerance).
  detail::CarryShares carryShares() const { return carryShares_; }
  void keepForNextFrame();

  // After run(): the hedcut drawn again at width x height (the input's aspect; any size
  // the GPU's textures allow), in [0, 1], from the frame's grid, tone and lines: each
  // output pixel inked by the primitives about it (render.comp), not the frame enlarged.
  // Not for the mosaic style (throws std::invalid_argument).
  cv::Mat renderAt(int width, int height);
  // One more round of the tone feedback (with it on) whose render is the drawing at
  // width x height, area-averaged back to the frame's size; renderAt and renderInto then
  // draw with that correction. The rounds run() made corrected the frame's own render,
  // which at another scale places its dots' edges elsewhere (docs/method.md, "The working
  // size"). Once after each run(): each call moves the correction again.
  void refitAt(int width, int height);
  // The same into `out` (made R16, width x height), for a caller that shows it on the GPU.
  void renderInto(gpu::Texture& out, int width, int height) const;

  // Tiles of a picture too large for one pass (pipeline/tiled.h). setOrigin: this frame's
  // top-left pixel in the whole picture, whose coordinates the hashes, the flood's seeds
  // and the field's lattice then use, so that a tile draws what the whole picture would
  // there ((0, 0) for a whole picture). setFixedLevels: --auto-levels takes these instead of
  // each frame's own. setFixedLattice: the field from this lattice (the whole picture's MBA)
  // instead of this frame's feature pixels. setStartSeeds: the next still flood starts
  // from these cells' seeds (CV_32FC2, one per floodCell() cell, picture coordinates,
  // x < 0 for none) instead of this frame's feature pixels. Empty or null: back to the
  // frame's own.
  void setOrigin(int x, int y);
  void setFixedLevels(std::optional<core::Levels> levels) {
    fixedLevels_ = levels;
    if (levels) levels_ = *levels;  // for tonePass() called on its own as well
  }
  void setFixedLattice(std::shared_ptr<const core::MbaLattice> lattice) { field_.fixedLattice = std::move(lattice); }
  void setStartSeeds(cv::Mat seeds) { grid_.startSeeds = std::move(seeds); }
  // The ETF's magnitude weight is relative to the largest gradient magnitude of the
  // picture: gradientMax measures it over `region` of this frame (after tonePass; it runs
  // the ETF's start alone), setFixedGradientMax makes the ETF take the given one (> 0)
  // instead of this frame's own (0: its own again).
  float gradientMax(const cv::Rect& region) { return lines_.gradientMax(tone_.tone, region); }
  void setFixedGradientMax(float m) { lines_.fixedGradientMax = m; }
  // After featurePass: the MBA's points of `region` (this frame's pixels), in the whole
  // picture's coordinates, one per 2 x 2 block as fieldStart takes them; each feature pixel
  // of it also goes, in raster order, to eachPixel(x, y) in this frame's pixels (one
  // read-back for both).
  std::vector<core::MbaPoint> featurePoints(const cv::Rect& region,
                                            const std::function<void(int, int)>& eachPixel = {}) const;

  // Allocates every image for a width x height frame (upload() does this too).
  void resize(int width, int height);
  // Reads a stage back as a float Mat with the stage's channel count.
  cv::Mat download(Stage stage) const;
  // Replaces a stage's contents with a float Mat of the frame's size (1, 2 or 4 channels
  // as download() returns them).
  void setStage(Stage stage, const cv::Mat& values);

  // Times of the passes run since the last call, in pass order.
  std::vector<gpu::PassTime> takeTimings() { return timer_.collect(); }
  // When on, glFinish around every pass so wall-clock times per pass are exact.
  void setSynchronousTiming(bool on) { timer_.setSynchronous(on); }
  void setCpuClock(std::function<double()> clock) { timer_.setCpuClock(std::move(clock)); }
  // Called with each pass's name as it begins (gpu::PassTimer::setOnBegin).
  void setProgress(std::function<void(const std::string&)> f) { timer_.setOnBegin(std::move(f)); }
  // Number of feature pixels found by the last featurePass / fieldPass.
  size_t featureCount() const { return field_.featureCount(); }

 private:
  gpu::Texture& tex(Stage s);
  const gpu::Texture& tex(Stage s) const;
  // Allocates the video-only textures (at the current size) on first use.
  void ensureTemporal();
  // The one stage list, for stills (video false: no video state is made or kept) and for
  // video frames (warm when `motion` is given and a frame was kept).
  cv::Mat process(const cv::Mat& bgr, const Motion* motion, bool video);
  // The mosaic style's last passes: intersections, their Voronoi cells, the tiles (BGR).
  cv::Mat mosaicPass();
  // The grid the primitives are drawn from: the enhanced one when enhancing.
  const gpu::Texture& renderGrid() const;
  detail::FrameMotion frameMotion() const { return warm_.motion(); }
  detail::RefineMask refineMask() const { return warm_.mask(); }

  PipelineParams params_;
  int width_ = 0, height_ = 0;
  GLint maxTextureSize_ = 0;  // GL_MAX_TEXTURE_SIZE, asked once
  gpu::PassTimer timer_;
  detail::Programs programs_;
  detail::SharedScratch shared_;  // before the stages that hold references to it
  detail::ToneStage tone_;
  detail::LineStage lines_;
  detail::FieldStage field_;
  detail::GridStage grid_;
  detail::WarmStage warm_;
  detail::RenderStage render_;
  detail::CarryStage carry_;
  // This video frame's carried blocks (null: every block computed), and the ETF's
  // iterations, which the line map's margins follow.
  std::optional<detail::CarryBlocks> carryBlocks_;
  const detail::CarryBlocks* carryNow_ = nullptr;
  int carryEtfIterations_ = 0;
  detail::CarryShares carryShares_;
  std::optional<detail::MosaicStage> mosaic_;  // the mosaic style only
  core::Levels levels_;  // --auto-levels: the frame's, smoothed over a clip
  std::optional<core::Levels> fixedLevels_;  // tiles: the whole picture's (setFixedLevels)
  bool hasPrevious_ = false;
  bool temporal_ = false;  // runFrame has run: the video-only textures are allocated
};

}  // namespace hedcut
