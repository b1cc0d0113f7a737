#include "pipeline/pipeline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>

#include "gpu/context.h"
#include "gpu/shaders.h"
#include "pipeline/stripe_source.h"

namespace hedcut {
namespace {

// --auto-levels on video: the weight of each frame's own levels against those so far.
constexpr float kLevelsFollow = 0.1f;
// A warm frame none of whose carry blocks changed, and whose flow moves no pixel by this
// much, keeps the last frame's grid and picture whole (a static shot): well above DIS's
// largest vector between the frames of a still held and encoded (docs/video.md, item 12),
// and well below a motion that would move the grid visibly.
constexpr float kStaticMotion = 0.1f;

int channelsOf(GLenum fmt) {
  switch (fmt) {
    case GL_R32F:
    case GL_R16F:
    case GL_R16:
    case GL_R8: return 1;
    case GL_RG32F:
    case GL_RG16F:
    case GL_RG16_SNORM: return 2;
    default: return 4;
  }
}

}  // namespace

std::vector<ProgramVariant> programVariants(const PipelineParams& params) {
  // Loop lengths are compile-time defines, so the driver unrolls the loops: on llvmpipe
  // a loop bounded by a uniform is markedly slower (docs/benchmarks.md).
  auto define = [](const char* name, int v) { return "#define " + std::string(name) + " " + std::to_string(v) + "\n"; };
  const std::string radius = define("RADIUS", params.effectiveRadius()) + define("SPACING", params.spacing) +
                             unrolledMatchSource(params.spacing, params.effectiveRadius());
  const std::string etf = define("ETF_RADIUS", params.etf.radius);
  // Tone-adaptive spacing is compiled in only when asked for: the fixed spacing's
  // programs stay as they were, to the bit.
  const std::string ad = params.adaptive.enabled ? define("ADAPTIVE_SPACING", 1) : "";
  // The render's styles: defines, so that a program holds only the one it draws (render.comp).
  const std::string render = ad + define("DOT_MODEL", params.dotModel == DotModel::Exact ? 1 : 0) +
                             define("HATCH_ALONG", params.hatching == Hatching::Along ? 1 : 0);
  // The y halves of separable passes that write a narrower texture than their 32-bit
  // temporary (docs/benchmarks.md, memory).
  const std::string toneBlur = define("HALF", detail::gaussianRadius(params.toneSigma));
  const std::string shadeBlur = define("HALF", detail::gaussianRadius(params.lineShadeSigma()));
  const std::string unorm16 = "#define DST_FORMAT r16\n";
  // The separable passes read their window once for a run of pixels along their axis
  // (common.glsl, RUN): 2 h + n reads for a run of n where one pixel an invocation took
  // 2 h + 1 for each (h the half-width). The blurs take runs of 4 (8 gained nothing
  // more); the ETF, whose window is of four-channel texels and whose fallback reference
  // then reads it again for nothing, runs of 2 (at 4 its window spills, and the pass was
  // slower than one pixel an invocation: docs/benchmarks.md).
  struct Run {
    std::string defines;
    glm::ivec2 run{1, 1};
  };
  auto along = [&define](int n, bool y) {
    return Run{define("RUN", n) + (y ? "#define ALONG_Y 1\n" : ""), y ? glm::ivec2(1, n) : glm::ivec2(n, 1)};
  };
  const Run alongX = along(4, false), alongY = along(4, true), etfX = along(2, false), etfY = along(2, true);
  struct Entry {
    const char* key;
    std::string defines;
    Run run = {};
  };
  const Entry programs[] = {
      {"luminance.comp", ""},
      {"gauss_blur.comp", toneBlur, alongX},
      {"gauss_blur.comp#y", toneBlur + unorm16, alongY},
      {"gauss_blur.comp#lines", shadeBlur, alongX},
      {"gauss_blur.comp#lines-y", shadeBlur + unorm16, alongY},
      {"etf_init.comp", ""},
      {"etf_init.comp#warm", "#define WARM 1\n"},
      {"etf_smooth.comp", etf, etfX},
      {"etf_smooth.comp#first", etf + "#define FIRST_PASS 1\n", etfX},
      {"etf_smooth.comp#y", etf + "#define DST_FORMAT rgba16f\n", etfY},
      {"fdog_dog.comp", define("HALF", detail::gaussianRadius(1.6f * params.fdog.sigmaC * params.effectiveLineScale()))},
      {"fdog_flow.comp", define("HALF", detail::gaussianRadius(params.fdog.sigmaM * params.effectiveLineScale()))},
      {"fdog_aa.comp", ""},
      {"features.comp", ""},
      {"mba_eval.comp", ""},
      {"jfa_init.comp", ""},
      {"jfa_step.comp", ""},
      {"grid_init.comp", ad},
      {"render.comp", render},
      {"warm_merge.comp", ""},
      {"refine_flags.comp", ad},
      {"refine_dist.comp", ""},
      {"refine_ref.comp", ad},
      {"refine_lists.comp", ""},
      {"phase_smooth.comp", ad},
      {"stripe_paper.comp", radius + ad},
      {"stripe_rowavg.comp", radius + ad},
      {"stripe_match.comp", radius + ad},
  };
  std::vector<ProgramVariant> out;
  auto add = [&out](const char* key, const std::string& defines, bool deferred = false, const Run& run = {}) {
    const std::string file = std::string(key).substr(0, std::string(key).find('#'));
    out.push_back({key, gpu::shaderSource(file, run.defines + defines), deferred, run.run});
  };
  for (const Entry& e : programs) add(e.key, e.defines, false, e.run);
  // Video frames synthesise both patterns at once (GridStage::stripesBoth).
  const std::string both = radius + ad + "#define BOTH_PATTERNS 1\n";
  add("stripe_rowavg.comp#both", both, true);
  // Warm frames' masked passes: each row from pairs of its taps (stripe_rowavg.comp).
  add("stripe_rowavg.comp#both-paired", both + "#define PAIRED_ROWS 1\n", true);
  add("stripe_match.comp#both", both, true);
  add("carry_detect.comp", "", true);  // video frames (CarryStage)
  // A drawing enlarged by 2 or more (the working size's, a large --width): render.comp's
  // enlarged program, a program of its own so that the frame's render stays lean.
  add("render.comp#enlarged", render + "#define ENLARGED 1\n", true);
  // What only some settings run is compiled only for them (each program costs start-up
  // time on every run): --background paper and the mosaic style.
  if (params.tone.background == Background::Paper) {
    const std::string half = define("HALF", detail::gaussianRadius(static_cast<float>(params.spacing)));
    add("background_stats.comp#first", half + "#define FIRST 1\n");
    add("background_stats.comp", half);
    add("background.comp", "");
  }
  if (params.adaptive.enabled) {
    const std::string half = define("HALF", detail::gaussianRadius(static_cast<float>(params.spacing)));
    add("gauss_blur.comp#spacing", half, false, alongX);
    add("gauss_blur.comp#spacing-y", half, false, alongY);
  }
  if (params.coarseStart()) {
    // The half-resolution synthesis: its own spacing and radius, so its own generated match.
    const int cd = params.spacing / 2, cr = params.effectiveRadius() / 2;
    const std::string coarse = define("RADIUS", cr) + define("SPACING", cd) + unrolledMatchSource(cd, cr);
    add("stripe_rowavg.comp#coarse", coarse);
    add("stripe_match.comp#coarse", coarse);
    add("grid_coarse.comp", "");
    add("grid_fine.comp", "");
  }
  if (params.toneFitRounds > 0) {
    add("tone_fit.comp", "");
    const std::string half = define("HALF", detail::gaussianRadius(params.toneFitSigma()));
    add("gauss_decimate.comp", half, false, alongX);
    add("gauss_decimate.comp#y", half, false, alongY);
  }
  if (params.style == Style::Mosaic || params.enhanceDots) add("intersections.comp", ad);
  if (params.style == Style::Mosaic)
    for (const char* key : {"cell_stats.comp", "mosaic.comp"}) add(key, "");
  if (params.enhanceDots)
    for (const char* key : {"enhance_prime.comp", "enhance_blend.comp"}) add(key, ad);
  return out;
}

namespace {
// Parameters that cannot be drawn are refused before any program is made from them (a
// spacing of 0 would divide by it in the shaders' generated sources).
const PipelineParams& usable(const PipelineParams& p) {
  if (const auto errors = validate(p); !errors.empty())
    throw std::invalid_argument("PipelineParams: " + errors.front().field + ": " + errors.front().reason);
  return p;
}
}  // namespace

Pipeline::Pipeline(const PipelineParams& params)
    : params_(usable(params)),
      programs_(params_),
      tone_(programs_, params_, timer_),
      lines_(programs_, params_, timer_, shared_, tone_.scratch),
      field_(programs_, params_, timer_),
      grid_(programs_, params_, timer_, tone_.spacing, shared_),
      warm_(programs_, params_, timer_, tone_.spacing),
      render_(programs_, params_, timer_, tone_.spacing),
      carry_(programs_, params_, timer_) {
  if (params_.style == Style::Mosaic) mosaic_.emplace(programs_, params_, timer_);
  // Asked once: resize() checks every frame against it.
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTextureSize_);
}

void Pipeline::resize(int w, int h) {
  if (w <= 0 || h <= 0) throw gpu::FrameSizeError(std::to_string(w) + "x" + std::to_string(h) + " frame has no pixels");
  if (const std::string why = gpu::textureLimitReason(w, h, maxTextureSize_); !why.empty())
    throw gpu::FrameSizeError(why);
  if (w != width_ || h != height_) hasPrevious_ = false;
  width_ = w;
  height_ = h;
  // What only video frames use (the previous frame's state, the flow, the refinement) is
  // allocated once runFrame is called: a still needs none of it (docs/benchmarks.md has
  // what that saves).
  tone_.resize(w, h);
  lines_.resize(w, h, temporal_);
  field_.resize(w, h, temporal_);
  grid_.resize(w, h, temporal_);
  if (temporal_) warm_.resize(w, h);
  if (temporal_ && params_.carryTolerance > 0.0f) carry_.resize(w, h);
  render_.resize(w, h, temporal_);
  if (mosaic_) mosaic_->resize(w, h);
}

gpu::Texture& Pipeline::tex(Stage s) { return const_cast<gpu::Texture&>(std::as_const(*this).tex(s)); }

const gpu::Texture& Pipeline::tex(Stage s) const {
  switch (s) {
    case Stage::Luminance: return tone_.lum;
    case Stage::Tone: return tone_.tone;
    case Stage::Etf: return lines_.etfMap;
    case Stage::Dog: return lines_.dog;
    case Stage::Lines: return lines_.lines;
    case Stage::Features: return field_.featureMap;
    case Stage::Tensor:
      if (!temporal_) throw gpu::GlError("Stage::Tensor: kept for video frames only (runFrame or setStage first)");
      return field_.tensor;
    case Stage::Field: return field_.field;
    case Stage::Seeds: return grid_.seedMap();
    case Stage::Grid: return grid_.grid;
    case Stage::GridPhase: return grid_.grid;
    case Stage::Refine: return warm_.refineDist;
    case Stage::Output: return render_.output;
    case Stage::Style: return render_.style;
    case Stage::Mosaic:
      if (!mosaic_) throw gpu::GlError("Stage::Mosaic: not the mosaic style");
      return mosaic_->colour;
    case Stage::RenderGrid: return renderGrid();
    case Stage::LineShade: return render_.lineShade;
    case Stage::SpacingTone:
      if (!params_.adaptive.enabled) throw gpu::GlError("Stage::SpacingTone: the adaptive spacing is off (PipelineParams::adaptive)");
      return tone_.spacing;
    case Stage::ToneFix:
      if (params_.toneFitRounds <= 0) throw gpu::GlError("Stage::ToneFix: no tone feedback (PipelineParams::toneFitRounds is 0)");
      return render_.toneFix;
  }
  return render_.output;
}

cv::Mat Pipeline::download(Stage stage) const {
  const gpu::Texture& t = tex(stage);
  const int ch = stage == Stage::Grid ? 2 : channelsOf(t.format());
  cv::Mat m(t.height(), t.width(), CV_32FC(ch));  // read straight into the Mat, no second copy
  t.downloadRows(0, t.height(), ch, m.ptr<float>());
  return m;
}

void Pipeline::setStage(Stage stage, const cv::Mat& values) {
  // The tensors are kept for video frames only (FieldStage::resize): setting them
  // allocates what a video frame has.
  if (stage == Stage::Tensor) ensureTemporal();
  if (stage == Stage::Grid && values.type() == CV_32FC2) {
    // (t0, t1) with phases x = t: the side of the grid line is left to synthesis.
    cv::Mat g4;
    cv::merge(std::vector<cv::Mat>{values, values}, g4);
    return setStage(Stage::GridPhase, g4);
  }
  gpu::Texture& t = tex(stage);
  const int ch = channelsOf(t.format());
  if (values.cols != t.width() || values.rows != t.height() || values.type() != CV_32FC(ch))
    throw gpu::GlError("setStage: size or channel count does not match the stage");
  cv::Mat c = values.isContinuous() ? values : values.clone();
  t.upload(c.ptr<float>(), ch);
}

void Pipeline::upload(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3) throw gpu::GlError("upload: expected an 8-bit, 3-channel image");
  resize(bgr.cols, bgr.rows);
  tone_.upload(bgr);
}

void Pipeline::setOrigin(int x, int y) {
  // Even, so that the 2 x 2 blocks of the MBA's points, the half-size tone feedback and the
  // coarse start's half resolution are the picture's (pipeline/tiled.cpp aligns them).
  if (x < 0 || y < 0 || x % 2 != 0 || y % 2 != 0)
    throw std::invalid_argument("Pipeline::setOrigin: the origin must be even and not negative");
  field_.origin = grid_.origin = {x, y};
}

std::vector<core::MbaPoint> Pipeline::featurePoints(const cv::Rect& region,
                                                    const std::function<void(int, int)>& eachPixel) const {
  size_t count = 0;
  return detail::mbaPoints(field_, region, field_.origin, count, eachPixel);
}

void Pipeline::tonePass() { tone_.run(levels_); }

void Pipeline::etfPass(int iterations, bool warm) {
  const detail::FrameMotion m = frameMotion();
  const int n = iterations < 0 ? params_.etf.iterations : iterations;
  carryEtfIterations_ = n;
  if (lines_.etf(tone_.tone, n, warm ? &m : nullptr, carryNow_)) return;
  // The largest gradient moved since the carried blocks were computed: every block again,
  // and every block's reference this frame's T.
  carryBlocks_.emplace(carry_.detect(tone_.tone, true));
  carryNow_ = nullptr;
  carryShares_.refused = true;
  lines_.etf(tone_.tone, n, warm ? &m : nullptr, nullptr);
}

void Pipeline::lineMapPass(bool warm) {
  const detail::FrameMotion m = frameMotion();
  lines_.lineMap(tone_.lum, warm ? &m : nullptr, carryNow_, carryEtfIterations_);
}

void Pipeline::featurePass() {
  field_.features(lines_.lines, tone_.tone, lines_.etfMap, carryNow_, lines_.lineReach(carryEtfIterations_));
}

void Pipeline::fieldPass() {
  fieldStart();
  fieldFinish();
}

void Pipeline::fieldStart() {
  // No block changed: the same feature map, so the same lattice.
  const bool keep = carryNow_ && carryNow_->changed == 0;
  carryShares_.latticeKept = keep;
  field_.start(keep);
}

void Pipeline::fieldFinish() { field_.finish(); }

int floodCellFor(const PipelineParams& params) {
  const float finest = params.adaptive.enabled ? params.adaptive.minScale * static_cast<float>(params.spacing)
                                               : static_cast<float>(params.spacing);
  return std::max(1, static_cast<int>(finest / 3.0f));
}

void Pipeline::jfaPass(int maxReach, int scale) { grid_.jfa(field_.featureMap, maxReach, scale); }

void Pipeline::gridInitPass() { grid_.init(field_.featureMap); }

void Pipeline::stripePass(int pattern, int iterations, bool restartFlat, bool masked) {
  const detail::RefineMask m = refineMask();
  grid_.stripes(pattern, iterations, field_.field, restartFlat, masked ? &m : nullptr);
}

void Pipeline::stripePassesBoth(int iterations, bool restartFlat, bool masked) {
  ensureTemporal();
  const detail::RefineMask m = refineMask();
  grid_.stripesBoth(iterations, field_.field, restartFlat, masked ? &m : nullptr);
}

void Pipeline::coarseStartPass() { grid_.coarseStart(field_.field, params_.coarseIterations); }

void Pipeline::phaseSmoothPass(bool masked) {
  const detail::RefineMask m = refineMask();
  grid_.phaseSmooth(field_.field, masked ? &m : nullptr);
}

void Pipeline::enhancePass() { grid_.enhance(field_.field); }

const gpu::Texture& Pipeline::renderGrid() const { return params_.enhanceDots ? grid_.enhanced : grid_.grid; }

void Pipeline::renderPass(bool warm) {
  const detail::FrameMotion m = frameMotion();
  render_.run(tone_.tone, renderGrid(), lines_.lines, field_.field, tone_.scratch, warm ? &m : nullptr);
}

cv::Mat Pipeline::renderAt(int width, int height) {
  gpu::Texture out;
  renderInto(out, width, height);
  cv::Mat m(height, width, CV_32FC1);
  out.downloadRows(0, height, 1, m.ptr<float>());
  return m;
}

void Pipeline::refitAt(int width, int height) {
  const int w = render_.output.width(), h = render_.output.height();
  if (params_.toneFitRounds <= 0 || (width == w && height == h)) return;
  cv::Mat back;
  cv::resize(renderAt(width, height), back, cv::Size(w, h), 0, 0, cv::INTER_AREA);
  gpu::Texture drawn(w, h, GL_R32F);
  drawn.upload(back.ptr<float>(), 1);
  render_.refit(drawn, tone_.scratch);
}

void Pipeline::renderInto(gpu::Texture& out, int width, int height) const {
  if (params_.style == Style::Mosaic) throw std::invalid_argument("renderAt: the mosaic style has no scaled render");
  render_.runScaled(tone_.tone, renderGrid(), lines_.lines, field_.field, out, width, height);
}

void Pipeline::uploadMotion(const Motion& motion) {
  ensureTemporal();
  if (motion.backwardTexture && motion.validTexture) warm_.copyMotion(*motion.backwardTexture, *motion.validTexture);
  else warm_.uploadMotion(motion.backwardFlow, motion.valid);
}

void Pipeline::warmStartPass() {
  ensureTemporal();
  warm_.merge(grid_.prevGrid, field_.prevTensor, field_.prevField, field_.tensor, field_.field, grid_.grid);
}

void Pipeline::refinePass() {
  ensureTemporal();
  warm_.flag(grid_.grid, field_.field);
}

void Pipeline::refineReferencePass(bool masked) {
  ensureTemporal();
  warm_.reference(grid_.grid, field_.field, masked);
}

detail::RefineShares Pipeline::refineShares() const { return warm_.refineShares(); }

void Pipeline::keepForNextFrame() {
  ensureTemporal();
  detail::ScopedPass pass(timer_, "keep");
  // What the next frame's warm start warps: the grid, the field tensors and tangents (the
  // grid's phases count along them), the ETF, the refinement's reference, and what the
  // hystereses compare against (lines, style).
  grid_.keep();
  field_.keep();
  lines_.keep();
  warm_.keep();
  render_.keep();
  gpu::checkGl("keep for next frame");
  hasPrevious_ = true;
}

void Pipeline::ensureTemporal() {
  if (temporal_) return;
  temporal_ = true;
  if (width_ > 0 && height_ > 0) resize(width_, height_);
}

cv::Mat Pipeline::run(const cv::Mat& bgr) { return process(bgr, nullptr, false); }

cv::Mat Pipeline::runFrame(const cv::Mat& bgr, const Motion* motion) {
  temporal_ = true;
  return process(bgr, motion, true);
}

cv::Mat Pipeline::process(const cv::Mat& bgr, const Motion* motion, bool video) {
  upload(bgr);  // may drop the kept frame if the size changed
  const bool warm = video && motion && hasPrevious_;
  if (warm) uploadMotion(*motion);
  if (params_.tone.autoLevels && fixedLevels_) {
    levels_ = *fixedLevels_;
  } else if (params_.tone.autoLevels) {
    // On video the levels follow the frames slowly since the last cold start (a cut
    // resets them), so the automatic choice does not flicker.
    const core::Levels now = core::autoLevels(bgr);
    levels_ = warm ? core::blend(levels_, now, kLevelsFollow) : now;
  }
  tonePass();
  // Video: the line passes run again only near the blocks whose T changed (CarryStage);
  // cold frames compute every block, and every block's reference takes their T.
  carryShares_ = {};
  carryNow_ = nullptr;
  if (video && params_.carryTolerance > 0.0f) {
    ensureTemporal();
    carryBlocks_.emplace(carry_.detect(tone_.tone, !warm));
    if (warm) carryNow_ = &*carryBlocks_;
    carryShares_.changed = static_cast<double>(carryBlocks_->changed) / static_cast<double>(std::max(carryBlocks_->total, 1));
  }
  const int etfIterations = warm ? params_.etf.warmIterations : params_.etf.iterations;
  etfPass(etfIterations, warm);  // may refuse the carry
  if (carryNow_) carryShares_.computed = carry_.computedShare(lines_.dogMargin(etfIterations));
  if (carryNow_ && carryNow_->changed == 0 && motion->largest >= 0.0f && motion->largest < kStaticMotion && !mosaic_) {
    // Nothing to draw again: the line passes ran on no block, and the grid, the field and
    // the picture of the last frame are this one's (the kept state stays as it is). On
    // video this is what coherence asks of a static shot, and it costs the tone and the
    // flow alone.
    carryNow_ = nullptr;
    carryShares_.frameKept = true;
    return download(Stage::Output);
  }
  lineMapPass(warm);
  featurePass();
  fieldStart();
  // Warm frames keep the warped grid and refine its spoilt parts and disocclusions, which
  // border kept grid that pulls their phase in: their start is hashed, no jump flooding
  // (as coherent on the coherence suite, and cheaper: docs/video.md, item 6).
  // Stills flood cells of a third of the spacing (the finest local spacing with
  // --adaptive-spacing): t0 = S(distance) is only synthesis's start, and its iterations
  // leave the same grid within the seeds' spread (alignment, spacing CV and tone on the
  // bundled stills), at a third of the flooding's cost (docs/benchmarks.md). Cells of
  // half the spacing were cheaper still, but left the stripes beside the feature lines
  // less in phase with them (GpuPipeline.OptionsChangeTheRendering). Cold video frames
  // keep one-pixel cells: a clip's first frame is the grid every warm frame inherits,
  // and the long clip's grid figures moved with it (docs/coherence.md).
  // Warm frames' disoccluded pixels take the hashed start in the warm start's own pass.
  if (!warm) {
    jfaPass(0, video ? 1 : floodCell());
    gridInitPass();
  }
  fieldFinish();
  if (warm) {
    warmStartPass();
    refinePass();
  }
  // Stills synthesise at half the resolution first, and fewer passes at full resolution
  // finish the grid (PipelineParams::coarseIterations).
  const bool coarse = !video && params_.coarseStart();
  if (coarse) coarseStartPass();
  const int n = warm ? params_.warmIterations : coarse ? params_.fineIterations : params_.iterations;
  // Video frames synthesise both patterns at once: the same grid in half the dispatches
  // (GridStage::stripesBoth); stills keep one pattern at a time, whose rows take half the
  // memory.
  if (video) stripePassesBoth(n, !warm, warm);
  else {
    stripePass(0, n, !warm, warm);
    stripePass(1, n, !warm, warm);
  }
  phaseSmoothPass(warm);
  if (video) refineReferencePass(warm);
  carryNow_ = nullptr;  // the passes called on their own compute every block
  if (params_.enhanceDots) enhancePass();
  if (mosaic_) {
    // The tiles take the input's colours: neither the tone's background nor the hedcut
    // render has a part in them.
    cv::Mat picture = mosaicPass();
    if (video) keepForNextFrame();
    return picture;
  }
  tone_.background();
  renderPass(warm);  // also the style the next frame's hysteresis compares against
  if (video) keepForNextFrame();
  return download(Stage::Output);
}

cv::Mat Pipeline::mosaicPass() {
  // The Voronoi cells of the grid's intersections by jump flooding (§6.4), over the
  // seeds texture the grid start is done with; with the enhancement those are its cells
  // already (§7.3: "the Voronoi diagram used in the dot shape enhancement").
  if (!params_.enhanceDots) {
    grid_.intersections(field_.field);
    grid_.jfa(grid_.marks, 0, 1);
  }
  mosaic_->render(grid_.seedMap(), tone_.rgb, field_.field);
  cv::Mat rgb = download(Stage::Mosaic), bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGBA2BGR);
  return bgr;
}

}  // namespace hedcut
