#pragma once
// What the pipeline's stages share (internal to src/pipeline/): the compiled programs,
// the timed-pass scope, Gaussian kernels and the separable two-pass dispatch.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/params.h"
#include "gpu/gl.h"
#include "gpu/program_pool.h"

namespace hedcut::detail {

// Side of a refine block in pixels; REFINE_BLOCK in the shaders (common.glsl), as the
// margins below are REFINE_MARGIN and REFINE_ROWS there (RefineConstants.MatchTheShaders
// checks them against the embedded source).
constexpr int kRefineBlock = 4;
// Blocks within this many of a flagged one take the match; within kRefineRows, their rows
// are averaged (the match's windows reach that far).
constexpr int kRefineMargin = 1, kRefineRows = 3;

// Per warm frame: the shares of refine blocks flagged, and those the masked stripe match
// and its row averages ran on.
struct RefineShares {
  double flagged = 0.0, matched = 0.0, rows = 0.0;
};

// Per warm frame: the shares of carry blocks whose T changed and of those the line passes
// computed (the changed ones with the widest pass's margin, the DoG's), whether the MBA
// kept the last lattice, and whether the ETF refused the carry (its gradient maximum moved).
struct CarryShares {
  double changed = 1.0, computed = 1.0;
  bool latticeKept = false, refused = false;
  bool frameKept = false;  // no block changed and nothing moved: the last picture stands
};

// Video warm frames carry the line passes' results where the tone map did not change
// (CarryStage, carry_common.glsl): which 16 x 16 blocks changed, out of how many; a pass
// given none computes every block.
class CarryStage;
struct CarryBlocks {
  const CarryStage& stage;
  int changed, total;
};
constexpr int kCarryBlock = 16;  // a carry block's side: the line passes' work group
// How many blocks a footprint of r px (Chebyshev) reaches past its own: a block k >= 1
// blocks from another is (k - 1) x 16 + 1 px from it at least. Margins add up in blocks
// (each pass's region, rounded to blocks, is what the next pass reads past).
inline int carryBlocks(int radiusPx) { return (radiusPx + kCarryBlock - 1) / kCarryBlock; }
// Runs `prog`, a pass that includes carry_common.glsl, over a width x height frame: every
// block without a carry, else the blocks up to `margin` blocks from a changed one.
void dispatchCarried(const gpu::ComputeProgram& prog, const CarryBlocks* carry, int margin, int width, int height);

// Every program of programVariants(params), compiled once, or taken from the programs an
// earlier pipeline on this context gave back (gpu/program_pool.h). Stages look theirs up
// by key when they are made, never per pass; a deferred one is compiled at its first
// lookup, which its stage makes at its first use.
class Programs {
 public:
  explicit Programs(const PipelineParams& params);
  Programs(const Programs&) = delete;
  Programs& operator=(const Programs&) = delete;
  // Throws gpu::GlError for a key programVariants does not list.
  const gpu::ComputeProgram& operator[](std::string_view key) const;

 private:
  mutable std::vector<std::pair<std::string, gpu::ProgramPool::Handle>> list_;
  struct Deferred {
    std::string key, source;
    glm::ivec2 run;
  };
  mutable std::vector<Deferred> deferred_;
};

using gpu::ScopedPass;  // one pass on the timer for as long as the scope lives

// The half-width of a Gaussian's kernel, ceil(3 sigma); 0 for sigma <= 0 (a copy).
int gaussianRadius(float sigma);
// exp(-i^2 / (2 sigma^2)) for i = 0 .. half (by default gaussianRadius(sigma)), one half
// of a symmetric Gaussian kernel: the passes take their weights from these instead of an
// exponential per tap.
std::vector<float> gaussianHalf(float sigma, int half = -1);
// Normalised over the whole kernel, -half .. half.
std::vector<float> normalisedHalf(std::vector<float> w);
// A blur that halves the frame as it goes (gauss_decimate.comp): the Gaussian about the
// midpoint between two source pixels, at the 2 x half offsets -half + 1 .. half from the
// first of them (half = gaussianRadius(sigma)), normalised.
std::vector<float> halfPixelGaussian(float sigma);

// A separable pass over a width x height frame: `xProg` along x from src into tmp, then
// `yProg` along y from tmp into dst (each samples uSrc and writes uDst). With a carry
// (programs that include carry_common.glsl), each half runs the blocks of its margin.
void separable(const gpu::ComputeProgram& xProg, const gpu::ComputeProgram& yProg, const gpu::Texture& src,
               const gpu::Texture& tmp, const gpu::Texture& dst, int width, int height,
               const CarryBlocks* carry = nullptr, int marginX = 0, int marginY = 0);  // margins in blocks

// Tone-adaptive spacing (scale_common.glsl): the window-scale map and its range, bound
// where `prog` reads them; nothing when the spacing is fixed (the shaders then have no
// such inputs).
void bindWindowScale(const gpu::ComputeProgram& prog, const PipelineParams& params, const gpu::Texture& scaleTone);

}  // namespace hedcut::detail
