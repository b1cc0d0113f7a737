#include "pipeline/pipeline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <future>

#include "core/mba.h"
#include "gpu/context.h"
#include "gpu/shaders.h"
#include "pipeline/stripe_source.h"

namespace hedcut {
namespace {

// Side of a refine block in pixels; REFINE_BLOCK in the shaders (common.glsl).
constexpr int kRefineBlock = 4;
// REFINE_TILE: the masked stripe passes' tiles, one 16 x 16 work group each.
constexpr int kRefineTile = 16;
// The feature lines' local share of ink is their line map blurred at this sigma (px): about
// a third of the default spacing, the scale at which primitives share out the tone.
constexpr float kLineShadeSigma = 2.0f;

// One pass: a name on the timer for as long as the scope lives.
class ScopedPass {
 public:
  ScopedPass(gpu::PassTimer& t, const char* name) : t_(t) { t_.begin(name); }
  ~ScopedPass() { t_.end(); }
  ScopedPass(const ScopedPass&) = delete;
  ScopedPass& operator=(const ScopedPass&) = delete;

 private:
  gpu::PassTimer& t_;
};

int channelsOf(GLenum fmt) {
  switch (fmt) {
    case GL_R32F: return 1;
    case GL_RG32F: return 2;
    default: return 4;
  }
}

// The half-width of a Gaussian's kernel, ceil(3 sigma); 0 for sigma <= 0 (a copy).
int gaussianRadius(float sigma) { return sigma > 0.0f ? static_cast<int>(std::ceil(3.0f * sigma)) : 0; }

// exp(-i^2 / (2 sigma^2)) for i = 0 .. half (by default gaussianRadius(sigma)), one half
// of a symmetric Gaussian kernel: the passes take their weights from these instead of an
// exponential per tap.
std::vector<float> gaussianHalf(float sigma, int half = -1) {
  if (half < 0) half = gaussianRadius(sigma);
  std::vector<float> w(static_cast<size_t>(half) + 1, 1.0f);
  for (int i = 1; i <= half; ++i) w[static_cast<size_t>(i)] = std::exp(-0.5f * static_cast<float>(i * i) / (sigma * sigma));
  return w;
}

// Normalised over the whole kernel, -half .. half.
std::vector<float> normalisedHalf(std::vector<float> w) {
  double sum = w[0];
  for (size_t i = 1; i < w.size(); ++i) sum += 2.0 * w[i];
  for (float& v : w) v = static_cast<float>(v / sum);
  return w;
}

}  // namespace

std::vector<ProgramVariant> programVariants(const PipelineParams& params) {
  // Loop lengths are compile-time defines, so the driver unrolls the loops: on llvmpipe
  // the ETF smoothing with its loop bounded by a uniform took about 1.4 times as long
  // (12 against 8.6 ms at 720 x 528, measured on its own).
  auto define = [](const char* name, int v) { return "#define " + std::string(name) + " " + std::to_string(v) + "\n"; };
  const std::string radius = define("RADIUS", params.effectiveRadius()) + define("SPACING", params.spacing) +
                             unrolledMatchSource(params.spacing, params.effectiveRadius());
  const std::string etf = define("ETF_RADIUS", params.etf.radius);
  const std::pair<const char*, std::string> programs[] = {
      {"luminance.comp", ""},
      {"gauss_blur.comp", define("HALF", gaussianRadius(params.toneSigma))},
      {"gauss_blur.comp#lines", define("HALF", gaussianRadius(kLineShadeSigma))},
      {"etf_init.comp", ""},
      {"etf_warm.comp", ""},
      {"etf_smooth.comp", etf},
      {"etf_smooth.comp#first", etf + "#define FIRST_PASS 1\n"},
      {"fdog_dog.comp", define("HALF", gaussianRadius(1.6f * params.fdog.sigmaC))},
      {"fdog_flow.comp", define("HALF", gaussianRadius(params.fdog.sigmaM))},
      {"fdog_aa.comp", ""},
      {"features.comp", ""},
      {"mba_eval.comp", ""},
      {"jfa_init.comp", ""},
      {"jfa_step.comp", ""},
      {"grid_init.comp", ""},
      {"render.comp", ""},
      {"warm_merge.comp", ""},
      {"refine_flags.comp", ""},
      {"refine_dist.comp", ""},
      {"refine_ref.comp", ""},
      {"refine_tiles.comp", ""},
      {"phase_smooth.comp", ""},
      {"stripe_paper.comp", radius},
      {"stripe_rowavg.comp", radius},
      {"stripe_match.comp", radius},
  };
  std::vector<ProgramVariant> out;
  for (const auto& [key, defines] : programs) {
    const std::string file = std::string(key).substr(0, std::string(key).find('#'));
    out.push_back({key, gpu::shaderSource(file, defines)});
  }
  return out;
}

Pipeline::Pipeline(const PipelineParams& params) : params_(params), maxMag_(sizeof(GLuint)) {
  // Asked once: resize() checks every frame against it.
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTextureSize_);
  for (const ProgramVariant& v : programVariants(params_))
    programs_.push_back({v.key, gpu::ComputeProgram(v.key, v.source)});
}

const gpu::ComputeProgram& Pipeline::program(const char* file) const {
  for (const auto& p : programs_)
    if (std::string_view(p.file) == file) return p.prog;
  throw gpu::GlError(std::string("no program ") + file);
}

void Pipeline::resize(int w, int h) {
  if (w <= 0 || h <= 0) throw gpu::GlError(std::to_string(w) + "x" + std::to_string(h) + " frame has no pixels");
  if (const std::string why = gpu::textureLimitReason(w, h, maxTextureSize_); !why.empty()) throw gpu::GlError(why);
  if (w != width_ || h != height_) hasPrevious_ = false;
  width_ = w;
  height_ = h;
  gpu::ensureTexture(rgb_, w, h, GL_RGBA8);
  for (gpu::Texture* t : {&lum_, &tone_, &scratchR_, &dog_, &rows_, &output_, &lineShade_, &style_})
    gpu::ensureTexture(*t, w, h, GL_R32F);
  for (gpu::Texture* t : {&lines_, &lineMargin_, &field_, &seeds_, &seedsTmp_}) gpu::ensureTexture(*t, w, h, GL_RG32F);
  for (gpu::Texture* t : {&etf_, &etfTmp_, &features_, &tensor_, &grid_, &gridTmp_})
    gpu::ensureTexture(*t, w, h, GL_RGBA32F);
  // What only video frames use (the previous frame's state, the flow, the refinement) is
  // allocated once runFrame is called: a still needs none of it (docs/benchmarks.md has
  // what that saves).
  if (temporal_) {
    for (gpu::Texture* t : {&prevStyle_, &valid_, &refErr_, &prevRefErr_}) gpu::ensureTexture(*t, w, h, GL_R32F);
    for (gpu::Texture* t : {&prevLines_, &prevField_, &flow_}) gpu::ensureTexture(*t, w, h, GL_RG32F);
    for (gpu::Texture* t : {&prevEtf_, &prevTensor_, &prevGrid_}) gpu::ensureTexture(*t, w, h, GL_RGBA32F);
    for (gpu::Texture* t : {&refineFlags_, &refineDist_, &refineStrength_})
      gpu::ensureTexture(*t, (w + kRefineBlock - 1) / kRefineBlock, (h + kRefineBlock - 1) / kRefineBlock, GL_R32F);
    const int tx = (w + kRefineTile - 1) / kRefineTile, ty = (h + kRefineTile - 1) / kRefineTile;
    if (tx != tilesX_ || ty != tilesY_) {
      tilesX_ = tx;
      tilesY_ = ty;
      const size_t bytes = 4 * sizeof(GLuint) + 2 * sizeof(GLuint) * static_cast<size_t>(tx) * static_cast<size_t>(ty);
      rowTiles_ = gpu::Buffer(bytes);
      matchTiles_ = gpu::Buffer(bytes);
    }
  }
  // The stripe windows reach up to r * sqrt(2) pixels past the border. Clamping there
  // would give rows of one repeated value, which flattens the pattern until a uniform
  // t = d/4 region, a fixed point of the update, spreads from the border; mirroring
  // continues the stripes instead.
  for (gpu::Texture* t : {&grid_, &gridTmp_, &rows_}) {
    glTextureParameteri(t->id(), GL_TEXTURE_WRAP_S, GL_MIRRORED_REPEAT);
    glTextureParameteri(t->id(), GL_TEXTURE_WRAP_T, GL_MIRRORED_REPEAT);
  }
}

gpu::Texture& Pipeline::tex(Stage s) { return const_cast<gpu::Texture&>(std::as_const(*this).tex(s)); }

const gpu::Texture& Pipeline::tex(Stage s) const {
  switch (s) {
    case Stage::Luminance: return lum_;
    case Stage::Tone: return tone_;
    case Stage::Etf: return etf_;
    case Stage::Dog: return dog_;
    case Stage::Lines: return lines_;
    case Stage::Features: return features_;
    case Stage::Tensor: return tensor_;
    case Stage::Field: return field_;
    case Stage::Seeds: return seedScale_ > 1 ? coarseSeeds_ : seeds_;
    case Stage::Grid: return grid_;
    case Stage::GridPhase: return grid_;
    case Stage::Refine: return refineDist_;
    case Stage::Output: return output_;
  }
  return output_;
}

cv::Mat Pipeline::download(Stage stage) const {
  const gpu::Texture& t = tex(stage);
  const int ch = stage == Stage::Grid ? 2 : channelsOf(t.format());
  std::vector<float> data = t.download(ch);
  cv::Mat m(t.height(), t.width(), CV_32FC(ch));
  std::copy(data.begin(), data.end(), m.ptr<float>());
  return m;
}

void Pipeline::setStage(Stage stage, const cv::Mat& values) {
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
  cv::Mat c = bgr.isContinuous() ? bgr : bgr.clone();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(rgb_.id(), 0, 0, 0, width_, height_, GL_BGR, GL_UNSIGNED_BYTE, c.data);
  gpu::checkGl("upload frame");
}

void Pipeline::tonePass() {
  ScopedPass pass(timer_, "tone");
  const auto& lum = program("luminance.comp");
  gpu::bindSampler(0, rgb_, false);
  gpu::bindImage(0, lum_, GL_WRITE_ONLY);
  lum.dispatch2D(width_, height_);
  // T: separable Gaussian, x then y.
  const auto& blur = program("gauss_blur.comp");
  const std::vector<float> w = normalisedHalf(gaussianHalf(params_.toneSigma));
  blur.set("uWeights", w);
  separable(blur, blur, lum_, scratchR_, tone_);
}

void Pipeline::separable(const gpu::ComputeProgram& xProg, const gpu::ComputeProgram& yProg, const gpu::Texture& src,
                         const gpu::Texture& tmp, const gpu::Texture& dst) {
  xProg.set("uDir", glm::ivec2(1, 0));
  gpu::bindSampler(0, src, false);
  gpu::bindImage(0, tmp, GL_WRITE_ONLY);
  xProg.dispatch2D(width_, height_);
  yProg.set("uDir", glm::ivec2(0, 1));
  gpu::bindSampler(0, tmp, false);
  gpu::bindImage(0, dst, GL_WRITE_ONLY);
  yProg.dispatch2D(width_, height_);
}

void Pipeline::etfPass(int iterations, bool warm) {
  ScopedPass pass(timer_, "etf");
  const GLuint zero = 0;
  maxMag_.upload(&zero, sizeof zero);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, maxMag_.id());
  // The gradient is taken on T, not on the raw luminance: Kang et al. smooth the input
  // before the ETF, and on fur and grain the raw gradient's direction is noise, which the
  // isophote pixels would carry into the field (measured: median grid deviation on
  // clips/chelsea.png 7.3 deg from T, 8.4 deg from the raw luminance).
  const auto& init = program("etf_init.comp");
  gpu::bindSampler(0, tone_, false);
  gpu::bindImage(0, etf_, GL_WRITE_ONLY);
  init.dispatch2D(width_, height_);
  if (warm) {
    const auto& w = program("etf_warm.comp");
    w.set("uBlend", params_.fieldBlend);
    gpu::bindSampler(0, prevEtf_, false);
    gpu::bindSampler(1, flow_, false);
    gpu::bindSampler(2, valid_, false);
    gpu::bindImage(0, etf_, GL_READ_WRITE);
    w.dispatch2D(width_, height_);
  }
  const auto& smooth = program("etf_smooth.comp");
  smooth.set("uEta", params_.etf.eta);
  const auto& first = program("etf_smooth.comp#first");
  first.set("uEta", params_.etf.eta);
  if (iterations < 0) iterations = params_.etf.iterations;
  // The x half of the first iteration computes each tap's magnitude weight and stores
  // the pixel's factor for every half after it (etf_smooth.comp).
  for (int it = 0; it < iterations; ++it) separable(it == 0 ? first : smooth, smooth, etf_, etfTmp_, etf_);
}

void Pipeline::lineMapPass(bool warm) {
  ScopedPass pass(timer_, "fdog");
  const auto& dog = program("fdog_dog.comp");
  // f = G_sc - rho G_ss over the taps of the wider one, ss = 1.6 sc (Kang et al. 2007,
  // Eq. 7), each normalised over them.
  const float sc = params_.fdog.sigmaC;
  const int half = gaussianRadius(1.6f * sc);
  std::vector<float> k = normalisedHalf(gaussianHalf(1.6f * sc, half));
  const std::vector<float> gc = normalisedHalf(gaussianHalf(sc, half));
  for (size_t i = 0; i < k.size(); ++i) k[i] = gc[i] - params_.fdog.rho * k[i];
  dog.set("uKernel", k);
  gpu::bindSampler(0, lum_, true);
  gpu::bindSampler(1, etf_, false);
  gpu::bindImage(0, dog_, GL_WRITE_ONLY);
  dog.dispatch2D(width_, height_);
  const auto& flow = program("fdog_flow.comp");
  const std::vector<float> gm = gaussianHalf(params_.fdog.sigmaM);
  flow.set("uWeights", gm);
  flow.set("uTau", params_.fdog.tau);
  flow.set("uWarm", warm ? 1 : 0);
  flow.set("uHysteresis", params_.fdog.hysteresis);
  gpu::bindSampler(0, dog_, true);
  gpu::bindSampler(1, etf_, false);
  gpu::bindSampler(2, prevLines_, false);
  gpu::bindSampler(3, flow_, false);
  gpu::bindSampler(4, valid_, false);
  gpu::bindImage(0, lineMargin_, GL_WRITE_ONLY);
  flow.dispatch2D(width_, height_);
  const auto& aa = program("fdog_aa.comp");
  gpu::bindSampler(0, lineMargin_, false);
  gpu::bindImage(0, lines_, GL_WRITE_ONLY);
  aa.dispatch2D(width_, height_);
}

void Pipeline::featurePass() {
  ScopedPass pass(timer_, "features");
  const auto& f = program("features.comp");
  f.set("uLevels", params_.isophoteLevels);
  f.set("uUseLines", 1);
  gpu::bindSampler(0, lines_, false);
  gpu::bindSampler(1, tone_, false);
  gpu::bindSampler(2, etf_, false);
  gpu::bindImage(0, features_, GL_WRITE_ONLY);
  f.dispatch2D(width_, height_);
}

void Pipeline::fieldPass() {
  fieldStart();
  fieldFinish();
}

void Pipeline::fieldStart() {
  {
    // §4.2 on the CPU, as in the paper: structure tensors (tx^2, tx ty, ty^2) at the
    // feature pixels, scanned in raster order so the result is deterministic.
    ScopedPass pass(timer_, "mba");
    // One point per 2 x 2 pixel block (the first feature pixel in raster order): the
    // approximation's finest lattice is far coarser (28 px on a 450-px image), so the
    // field hardly changes, and the CPU work falls to about a third (80 000 feature pixels
    // at 720 x 528 took 49 ms); every line keeps points, being at least a pixel wide.
    const std::vector<float> feat = features_.download(4);
    std::vector<core::MbaPoint> pts;
    pts.reserve(feat.size() / 16);
    const int bw = (width_ + 1) / 2;
    std::vector<unsigned char> taken(static_cast<size_t>(bw) * ((height_ + 1) / 2), 0);
    featureCount_ = 0;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const float* f = &feat[(static_cast<size_t>(y) * width_ + x) * 4];
        if (f[2] < 0.5f) continue;
        ++featureCount_;
        unsigned char& block = taken[static_cast<size_t>(y / 2) * bw + x / 2];
        if (block) continue;
        block = 1;
        pts.push_back({static_cast<float>(x), static_cast<float>(y), {f[0] * f[0], f[0] * f[1], f[1] * f[1]}});
      }
    if (pts.empty()) {
      // No feature at all (a flat frame): a constant horizontal flow.
      pts.push_back({0.0f, 0.0f, {1.0f, 0.0f, 0.0f}});
    }
    // The approximation itself runs on a worker thread while the GPU passes that do not
    // need the field (jump flooding, grid start) go on; fieldFinish() takes the result.
    mbaJob_ = std::async(std::launch::async, [pts = std::move(pts), w = width_, h = height_, cell = params_.mbaFinestCell] {
      return core::mbaApproximate(pts, w, h, cell);
    });
  }
}

void Pipeline::fieldFinish() {
  ScopedPass pass(timer_, "field");
  if (!mbaJob_.valid()) throw gpu::GlError("fieldFinish without fieldStart");
  const core::MbaLattice lattice = mbaJob_.get();
  {
    std::vector<float> flat(static_cast<size_t>(lattice.cols) * lattice.rows * 4, 0.0f);
    for (size_t i = 0; i < lattice.phi.size(); ++i)
      for (int c = 0; c < 3; ++c) flat[i * 4 + static_cast<size_t>(c)] = lattice.phi[i][static_cast<size_t>(c)];
    gpu::ensureTexture(lattice_, lattice.cols, lattice.rows, GL_RGBA32F);
    lattice_.upload(flat.data(), 4);
  }
  const auto& eval = program("mba_eval.comp");
  eval.set("uCell", lattice.cell);
  gpu::bindSampler(0, lattice_, false);
  gpu::bindImage(0, tensor_, GL_WRITE_ONLY);
  gpu::bindImage(1, field_, GL_WRITE_ONLY);
  eval.dispatch2D(width_, height_);
}

void Pipeline::jfaPass(int maxReach, int scale) {
  ScopedPass pass(timer_, "jfa");
  scale = std::max(scale, 1);
  seedScale_ = scale;
  // Cells of scale x scale pixels: the full-resolution seeds_ for one-pixel cells (what
  // Stage::Seeds shows), a smaller pair of textures otherwise.
  gpu::Texture* seeds = &seeds_;
  gpu::Texture* tmp = &seedsTmp_;
  const int cw = (width_ + scale - 1) / scale, ch = (height_ + scale - 1) / scale;
  if (scale > 1) {
    gpu::ensureTexture(coarseSeeds_, cw, ch, GL_RG32F);
    gpu::ensureTexture(coarseSeedsTmp_, cw, ch, GL_RG32F);
    seeds = &coarseSeeds_;
    tmp = &coarseSeedsTmp_;
  }
  const auto& init = program("jfa_init.comp");
  init.set("uScale", scale);
  gpu::bindSampler(0, features_, false);
  gpu::bindImage(0, *seeds, GL_WRITE_ONLY);
  init.dispatch2D(cw, ch);
  // 1+JFA+2 (Rong and Tan 2006): a first step of 1, the halving steps N/2 .. 1, then 2
  // and 1 again; together they remove nearly all of plain JFA's errors.
  int n = 1;
  while (n < std::max(cw, ch)) n *= 2;
  if (maxReach > 0)
    while (n > 2 && n / 2 * scale >= maxReach) n /= 2;
  std::vector<int> steps{1};
  for (int k = n / 2; k >= 1; k /= 2) steps.push_back(k);
  steps.push_back(2);
  steps.push_back(1);
  const auto& step = program("jfa_step.comp");
  step.set("uScale", scale);
  for (int k : steps) {
    step.set("uStep", k);
    gpu::bindSampler(0, *seeds, false);
    gpu::bindImage(0, *tmp, GL_WRITE_ONLY);
    step.dispatch2D(cw, ch);
    std::swap(*seeds, *tmp);
  }
}

void Pipeline::gridInitPass(bool distanceStart) {
  ScopedPass pass(timer_, "grid-init");
  const auto& init = program("grid_init.comp");
  init.set("uHashOnly", distanceStart ? 0 : 1);
  init.set("uSpacing", static_cast<float>(params_.spacing));
  init.set("uSeed", params_.seed);
  init.set("uSeedScale", seedScale_);
  gpu::bindSampler(0, seedScale_ > 1 ? coarseSeeds_ : seeds_, false);
  gpu::bindSampler(1, features_, false);
  gpu::bindImage(0, grid_, GL_WRITE_ONLY);
  init.dispatch2D(width_, height_);
}

void Pipeline::dispatchStripe(const gpu::ComputeProgram& prog, const gpu::Buffer& tiles, bool masked) {
  if (!masked) return prog.dispatch2D(width_, height_);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, tiles.id());
  prog.dispatchIndirect(tiles);
}

void Pipeline::stripePass(int pattern, int iterations, bool restartFlat, bool masked) {
  ScopedPass pass(timer_, pattern == 0 ? "stripe-t0" : "stripe-t1");
  // Masked updates leave the kept pixels unwritten, so both ping-pong textures must hold
  // them: the target starts as a copy.
  if (masked && iterations > 0)
    glCopyImageSubData(grid_.id(), GL_TEXTURE_2D, 0, 0, 0, 0, gridTmp_.id(), GL_TEXTURE_2D, 0, 0, 0, 0, width_, height_, 1);
  gpu::bindSampler(3, refineDist_, false);
  gpu::bindSampler(4, refineStrength_, false);
  for (int it = 0; it < iterations; ++it) {
    // Flat windows restart from the hash in the first half of the iterations only, so
    // the restarted pixels have the second half to organise (stripe_common.glsl).
    const unsigned reseed = restartFlat && 2 * it < iterations - 1
        ? (params_.seed * 7919u + static_cast<unsigned>(pattern) * 131u + static_cast<unsigned>(it)) | 1u
        : 0u;
    if (params_.window == StripeWindow::Paper) {
      const auto& p = program("stripe_paper.comp");
      p.set("uPattern", pattern);
      p.set("uReseed", reseed);
      p.set("uMasked", masked ? 1 : 0);
      gpu::bindSampler(0, grid_, true);
      gpu::bindSampler(1, field_, false);
      gpu::bindImage(0, gridTmp_, GL_WRITE_ONLY);
      dispatchStripe(p, matchTiles_, masked);
    } else {
      const auto& rows = program("stripe_rowavg.comp");
      rows.set("uPattern", pattern);
      rows.set("uMasked", masked ? 1 : 0);
      gpu::bindSampler(0, grid_, true);
      gpu::bindSampler(1, field_, false);
      gpu::bindImage(0, rows_, GL_WRITE_ONLY);
      dispatchStripe(rows, rowTiles_, masked);
      const auto& match = program("stripe_match.comp");
      match.set("uPattern", pattern);
      match.set("uReseed", reseed);
      match.set("uMasked", masked ? 1 : 0);
      gpu::bindSampler(0, rows_, true);
      gpu::bindSampler(1, field_, false);
      gpu::bindSampler(2, grid_, false);
      gpu::bindImage(0, gridTmp_, GL_WRITE_ONLY);
      dispatchStripe(match, matchTiles_, masked);
    }
    std::swap(grid_, gridTmp_);
  }
}

void Pipeline::phaseSmoothPass(bool masked) {
  if (params_.phaseSmoothing <= 0) return;
  ScopedPass pass(timer_, "phase-smooth");
  const auto& sm = program("phase_smooth.comp");
  sm.set("uSpacing", static_cast<float>(params_.spacing));
  sm.set("uMasked", masked ? 1 : 0);
  if (masked) gpu::bindSampler(3, refineDist_, false);
  for (int it = 0; it < params_.phaseSmoothing; ++it) {
    // Masked, the kept pixels are left unwritten: the target starts as a copy.
    if (masked)
      glCopyImageSubData(grid_.id(), GL_TEXTURE_2D, 0, 0, 0, 0, gridTmp_.id(), GL_TEXTURE_2D, 0, 0, 0, 0, width_, height_, 1);
    gpu::bindSampler(0, grid_, false);
    gpu::bindSampler(1, field_, false);
    gpu::bindImage(0, gridTmp_, GL_WRITE_ONLY);
    dispatchStripe(sm, matchTiles_, masked);
    std::swap(grid_, gridTmp_);
  }
}

void Pipeline::renderPass(bool warm) {
  ScopedPass pass(timer_, "render");
  if (params_.drawLines) {
    // The lines' local white share, which the primitives' tone is divided by (render.comp).
    const auto& blur = program("gauss_blur.comp#lines");
    blur.set("uWeights", normalisedHalf(gaussianHalf(kLineShadeSigma)));
    separable(blur, blur, lines_, scratchR_, lineShade_);
  }
  const auto& r = program("render.comp");
  r.set("uSpacing", static_cast<float>(params_.spacing));
  r.set("uSMax", params_.sMax);
  r.set("uDelta", params_.delta);
  r.set("uDotModel", params_.dotModel == DotModel::Exact ? 1 : 0);
  r.set("uDrawLines", params_.drawLines ? 1 : 0);
  gpu::bindSampler(0, tone_, false);
  gpu::bindSampler(1, grid_, false);
  gpu::bindSampler(2, lines_, false);
  gpu::bindSampler(3, field_, false);
  gpu::bindSampler(4, lineShade_, false);
  gpu::bindSampler(5, prevStyle_, false);
  gpu::bindSampler(6, flow_, false);
  gpu::bindSampler(7, valid_, false);
  r.set("uWarm", warm ? 1 : 0);
  r.set("uStyleHysteresis", params_.styleHysteresis);
  gpu::bindImage(1, style_, GL_WRITE_ONLY);
  gpu::bindImage(0, output_, GL_WRITE_ONLY);
  r.dispatch2D(width_, height_);
}

void Pipeline::uploadMotion(const Motion& motion) {
  ensureTemporal();
  cv::Mat flow = motion.backwardFlow.isContinuous() ? motion.backwardFlow : motion.backwardFlow.clone();
  cv::Mat valid = motion.valid.isContinuous() ? motion.valid : motion.valid.clone();
  if (flow.size() != cv::Size(width_, height_) || flow.type() != CV_32FC2 || valid.size() != flow.size() ||
      valid.type() != CV_32FC1)
    throw gpu::GlError("warm start: flow or mask does not match the frame");
  flow_.upload(flow.ptr<float>(), 2);
  valid_.upload(valid.ptr<float>(), 1);
}

void Pipeline::warmStartPass() {
  ensureTemporal();
  ScopedPass pass(timer_, "warm-start");
  const auto& merge = program("warm_merge.comp");
  merge.set("uFieldBlend", params_.fieldBlend);
  merge.set("uSpacing", static_cast<float>(params_.spacing));
  gpu::bindSampler(0, prevGrid_, false);
  gpu::bindSampler(1, prevTensor_, true);
  gpu::bindSampler(2, valid_, false);
  gpu::bindSampler(4, flow_, false);
  gpu::bindSampler(5, prevField_, false);
  gpu::bindImage(0, tensor_, GL_READ_WRITE);
  gpu::bindImage(1, field_, GL_WRITE_ONLY);
  gpu::bindImage(2, grid_, GL_READ_WRITE);
  gpu::bindSampler(6, prevRefErr_, false);
  gpu::bindImage(3, refErr_, GL_WRITE_ONLY);
  merge.dispatch2D(width_, height_);
}

void Pipeline::refinePass() {
  ensureTemporal();
  ScopedPass pass(timer_, "refine-mask");
  const auto& flags = program("refine_flags.comp");
  flags.set("uSpacing", static_cast<float>(params_.spacing));
  flags.set("uThreshold", params_.refineThreshold);
  flags.set("uRiseWeight", params_.refineRiseWeight);
  flags.set("uRefreshPeriod", params_.refreshPeriod);
  flags.set("uRefreshPhase", params_.refreshPeriod > 0 ? warmFrames_++ % params_.refreshPeriod : 0);
  gpu::bindSampler(0, grid_, false);
  gpu::bindSampler(1, field_, false);
  gpu::bindSampler(2, valid_, false);
  gpu::bindSampler(3, refErr_, false);
  gpu::bindImage(0, refineFlags_, GL_WRITE_ONLY);
  flags.dispatch2D(refineFlags_.width(), refineFlags_.height());
  const auto& dist = program("refine_dist.comp");
  gpu::bindSampler(0, refineFlags_, false);
  gpu::bindImage(0, refineDist_, GL_WRITE_ONLY);
  gpu::bindImage(1, refineStrength_, GL_WRITE_ONLY);
  dist.dispatch2D(refineDist_.width(), refineDist_.height());
  const GLuint reset[4] = {0, 1, 1, 0};
  rowTiles_.upload(reset, sizeof reset);
  matchTiles_.upload(reset, sizeof reset);
  const auto& tiles = program("refine_tiles.comp");
  tiles.set("uTiles", glm::ivec2(tilesX_, tilesY_));
  gpu::bindSampler(0, refineDist_, false);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, rowTiles_.id());
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, matchTiles_.id());
  tiles.dispatch2D(tilesX_, tilesY_);
}

void Pipeline::refineReferencePass(bool masked) {
  ensureTemporal();
  ScopedPass pass(timer_, "refine-ref");
  const auto& ref = program("refine_ref.comp");
  ref.set("uSpacing", static_cast<float>(params_.spacing));
  ref.set("uMasked", masked ? 1 : 0);
  gpu::bindSampler(0, grid_, false);
  gpu::bindSampler(1, field_, false);
  gpu::bindSampler(3, refineDist_, false);
  gpu::bindImage(0, refErr_, GL_READ_WRITE);
  dispatchStripe(ref, matchTiles_, masked);
}

double Pipeline::refinedShare() const {
  const std::vector<float> d = refineDist_.download(1);
  size_t flagged = 0;
  for (float v : d) flagged += v < 0.5f;
  return d.empty() ? 0.0 : static_cast<double>(flagged) / static_cast<double>(d.size());
}

void Pipeline::keepForNextFrame() {
  ensureTemporal();
  ScopedPass pass(timer_, "keep");
  // What the next frame's warm start warps: the grid, the field tensors and tangents (the
  // grid's phases count along them) and the ETF.
  for (auto [from, to] : {std::pair{&grid_, &prevGrid_}, std::pair{&tensor_, &prevTensor_}, std::pair{&etf_, &prevEtf_},
                          std::pair{&field_, &prevField_}, std::pair{&refErr_, &prevRefErr_},
                          std::pair{&lines_, &prevLines_}, std::pair{&style_, &prevStyle_}})
    glCopyImageSubData(from->id(), GL_TEXTURE_2D, 0, 0, 0, 0, to->id(), GL_TEXTURE_2D, 0, 0, 0, 0, width_, height_, 1);
  gpu::checkGl("keep for next frame");
  hasPrevious_ = true;
}

void Pipeline::ensureTemporal() {
  if (temporal_) return;
  temporal_ = true;
  if (width_ > 0 && height_ > 0) resize(width_, height_);
}

cv::Mat Pipeline::runFrame(const cv::Mat& bgr, const Motion* motion) {
  temporal_ = true;
  upload(bgr);  // may drop the kept frame if the size changed
  const bool warm = motion && hasPrevious_;
  if (warm) uploadMotion(*motion);
  tonePass();
  etfPass(warm ? params_.etf.warmIterations : params_.etf.iterations, warm);
  lineMapPass(warm);
  featurePass();
  fieldStart();
  // Warm frames keep the warped grid and refine its spoilt parts and disocclusions, which
  // border kept grid that pulls their phase in: their start is hashed, no jump flooding
  // (measured on the coherence suite: the same warping error, tone within 0.5 dB, 30 ms a
  // frame less at 720 x 528; docs/video.md).
  if (!warm) jfaPass();
  gridInitPass(!warm);
  fieldFinish();
  if (warm) {
    warmStartPass();
    refinePass();
  }
  const int n = warm ? params_.warmIterations : params_.iterations;
  stripePass(0, n, !warm, warm);
  stripePass(1, n, !warm, warm);
  phaseSmoothPass(warm);
  refineReferencePass(warm);
  renderPass(warm);
  keepForNextFrame();
  return download(Stage::Output);
}

cv::Mat Pipeline::run(const cv::Mat& bgr) {
  upload(bgr);
  tonePass();
  etfPass();
  lineMapPass();
  featurePass();
  fieldStart();
  jfaPass();
  gridInitPass();
  fieldFinish();
  stripePass(0, params_.iterations);
  stripePass(1, params_.iterations);
  phaseSmoothPass();
  renderPass();
  return download(Stage::Output);
}

}  // namespace hedcut
