#include "pipeline/stages.h"

#include <algorithm>

namespace hedcut::detail {

GridStage::GridStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer,
                     const gpu::Texture& scale, SharedScratch& shared)
    : seedsTmp(shared.rg),
      gridTmp(shared.rgba),
      params_(params),
      timer_(timer),
      scale_(scale),
      programs_(programs),
      jfaInit_(programs["jfa_init.comp"]),
      jfaStep_(programs["jfa_step.comp"]),
      init_(programs["grid_init.comp"]),
      paper_(programs["stripe_paper.comp"]),
      rowAvg_(programs["stripe_rowavg.comp"]),
      match_(programs["stripe_match.comp"]),

      smooth_(programs["phase_smooth.comp"]) {
  if (params.style == Style::Mosaic || params.enhanceDots) intersections_ = &programs["intersections.comp"];
  if (params.coarseStart()) {
    coarseRowAvg_ = &programs["stripe_rowavg.comp#coarse"];
    coarseMatch_ = &programs["stripe_match.comp#coarse"];
    coarseDown_ = &programs["grid_coarse.comp"];
    coarseUp_ = &programs["grid_fine.comp"];
  }
  if (params.enhanceDots) {
    enhancePrime_ = &programs["enhance_prime.comp"];
    enhanceBlend_ = &programs["enhance_blend.comp"];
  }
}

void GridStage::resize(int w, int h, bool temporal) {
  w_ = w;
  h_ = h;
  // One pattern's rows (stills); video frames take both patterns' (bothRows) instead.
  if (!temporal) gpu::ensureTexture(rows, w, h, GL_R16F);
  else if (rows.id() != 0 && (rows.width() != w || rows.height() != h)) rows = gpu::Texture();
  // The full-resolution seeds are allocated by the first one-pixel flood (jfa): stills
  // flood coarser cells (Pipeline::floodCell), so there only the intersections' cells
  // (mosaics, the dot-shape enhancement) need them; cold video frames flood pixels.
  for (gpu::Texture* t : {&grid, &gridTmp}) gpu::ensureTexture(*t, w, h, GL_RGBA32F);
  if (temporal) {
    gpu::ensureTexture(prevGrid, w, h, GL_RGBA32F);
    gpu::ensureTexture(bothRows, w, h, GL_RG16F);
  }
  if (intersections_) gpu::ensureTexture(marks, w, h, GL_RGBA32F);
  if (enhancePrime_)
    for (gpu::Texture* t : {&prime, &enhanced, &saved}) gpu::ensureTexture(*t, w, h, GL_RGBA32F);
  // The stripe windows reach up to r * sqrt(2) pixels past the border. Clamping there
  // would give rows of one repeated value, which flattens the pattern until a uniform
  // t = d/4 region, a fixed point of the update, spreads from the border; mirroring
  // continues the stripes instead.
  // (`saved` takes the grid's place while the enhancement synthesises on G'.)
  for (gpu::Texture* t : {&grid, &gridTmp, &rows, &saved, &bothRows}) mirror(*t);
}

void GridStage::mirror(const gpu::Texture& t) {
  if (t.id() == 0) return;
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_MIRRORED_REPEAT);
  glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_MIRRORED_REPEAT);
}

void GridStage::jfa(const gpu::Texture& features, int maxReach, int scale) {
  ScopedPass pass(timer_, "jfa");
  scale = std::max(scale, 1);
  seedScale_ = scale;
  // Cells of scale x scale pixels: the full-resolution seeds for one-pixel cells (what
  // Stage::Seeds shows), a smaller pair of textures otherwise.
  gpu::Texture* s = &seeds;
  gpu::Texture* tmp = &seedsTmp;
  const int cw = (w_ + scale - 1) / scale, ch = (h_ + scale - 1) / scale;
  if (scale == 1)
    for (gpu::Texture* t : {&seeds, &seedsTmp}) gpu::ensureTexture(*t, w_, h_, GL_RG32F);
  if (scale > 1) {
    gpu::ensureTexture(coarseSeeds, cw, ch, GL_RG32F);
    gpu::ensureTexture(coarseSeedsTmp, cw, ch, GL_RG32F);
    s = &coarseSeeds;
    tmp = &coarseSeedsTmp;
  }
  // The intersections' cells (mosaic, enhancement) stay in this frame's coordinates; the
  // feature pixels' seeds are the whole picture's (tiles).
  const bool marksFlood = &features == &marks;
  const glm::ivec2 seedOrigin = marksFlood ? glm::ivec2(0) : origin;
  if (!marksFlood && !startSeeds.empty()) {
    // A tile's flood starts from the whole picture's seeds (pipeline/tiled.cpp), not from
    // its own feature pixels, whose outer margin is not the picture's.
    if (startSeeds.cols != cw || startSeeds.rows != ch || startSeeds.type() != CV_32FC2)
      throw gpu::GlError("jfa: the start seeds do not match the flood's cells");
    cv::Mat c = startSeeds.isContinuous() ? startSeeds : startSeeds.clone();
    s->upload(c.ptr<float>(), 2);
  } else {
    jfaInit_.set("uScale", scale);
    jfaInit_.set("uMarks", marksFlood ? 1 : 0);
    jfaInit_.set("uOrigin", seedOrigin);
    jfaInit_.sample("uFeatures", features);
    jfaInit_.image("uSeeds", *s, GL_WRITE_ONLY);
    jfaInit_.dispatch2D(cw, ch);
  }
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
  jfaStep_.set("uScale", scale);
  jfaStep_.set("uOrigin", seedOrigin);
  for (int k : steps) {
    jfaStep_.set("uStep", k);
    jfaStep_.sample("uSrc", *s);
    jfaStep_.image("uDst", *tmp, GL_WRITE_ONLY);
    jfaStep_.dispatch2D(cw, ch);
    std::swap(*s, *tmp);
  }
}

void GridStage::init(const gpu::Texture& features) {
  ScopedPass pass(timer_, "grid-init");
  init_.set("uSpacing", static_cast<float>(params_.spacing));
  init_.set("uSeed", params_.seed);
  init_.set("uSeedScale", seedScale_);
  init_.set("uOrigin", origin);
  init_.sample("uSeeds", seedMap());
  init_.sample("uFeatures", features);
  bindWindowScale(init_, params_, scale_);
  init_.image("uGrid", grid, GL_WRITE_ONLY);
  init_.dispatch2D(w_, h_);
}

void GridStage::dispatch(const gpu::ComputeProgram& prog, const gpu::Buffer* blocks, int w, int h) const {
  if (!blocks) return prog.dispatch2D(w, h);
  prog.storage("RefineBlocks", *blocks);
  prog.dispatchIndirect(*blocks);
}

void GridStage::copyGridToTmp() const {
  glCopyImageSubData(grid.id(), GL_TEXTURE_2D, 0, 0, 0, 0, gridTmp.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

// The masked passes read the refinement through refine_common.glsl's uRefine and
// uRefineStrength; unmasked they never do.
void GridStage::stripes(int pattern, int iterations, const gpu::Texture& field, bool restartFlat,
                        const RefineMask* mask) {
  ScopedPass pass(timer_, pattern == 0 ? "stripe-t0" : "stripe-t1");
  if (mask && iterations > 0) copyGridToTmp();
  if (params_.window == StripeWindow::Paper) {
    paperStripes(pattern, iterations, field, restartFlat, mask);
    return;
  }
  if (rows.id() == 0) {  // a video pipeline asked for one pattern alone
    gpu::ensureTexture(rows, w_, h_, GL_R16F);
    mirror(rows);
  }
  synthesise({rowAvg_, match_, grid, gridTmp, rows, field, w_, h_, origin}, pattern, iterations, restartFlat, mask);
}

void GridStage::stripesBoth(int iterations, const gpu::Texture& field, bool restartFlat, const RefineMask* mask) {
  if (params_.window == StripeWindow::Paper) {
    stripes(0, iterations, field, restartFlat, mask);
    stripes(1, iterations, field, restartFlat, mask);
    return;
  }
  if (bothRows.id() == 0) throw gpu::GlError("GridStage::stripesBoth: for video frames only (resize with temporal)");
  ScopedPass pass(timer_, "stripes");
  // Looked up (and so compiled: deferred) at the first video frame.
  if (!rowAvgBoth_) {
    rowAvgBoth_ = &programs_["stripe_rowavg.comp#both"];
    rowAvgPaired_ = &programs_["stripe_rowavg.comp#both-paired"];
    matchBoth_ = &programs_["stripe_match.comp#both"];
  }
  if (mask && iterations > 0) copyGridToTmp();
  // A warm frame's refinement averages its rows from pairs of taps (stripe_rowavg.comp:
  // nearly half the samples, the same support); a frame synthesised whole keeps every tap.
  synthesise({mask ? *rowAvgPaired_ : *rowAvgBoth_, *matchBoth_, grid, gridTmp, bothRows, field, w_, h_, origin}, -1,
             iterations, restartFlat, mask);
}

// Flat windows restart from the hash in the first half of the iterations only, so the
// restarted pixels have the second half to organise (stripe_common.glsl).
unsigned GridStage::reseedSalt(int pattern, int it, int iterations, bool restartFlat) const {
  return restartFlat && 2 * it < iterations - 1
      ? (params_.seed * 7919u + static_cast<unsigned>(pattern) * 131u + static_cast<unsigned>(it)) | 1u
      : 0u;
}

void GridStage::bindStripeCommon(const gpu::ComputeProgram& p, int pattern, const RefineMask* mask,
                                 glm::ivec2 at) const {
  p.set("uPattern", pattern);
  p.set("uOrigin", at);
  p.set("uMasked", mask ? 1 : 0);
  bindWindowScale(p, params_, scale_);
  if (mask) {
    p.sample("uRefine", mask->dist);
    p.sample("uRefineStrength", mask->strength);
  }
}

void GridStage::paperStripes(int pattern, int iterations, const gpu::Texture& field, bool restartFlat,
                             const RefineMask* mask) {
  bindStripeCommon(paper_, pattern, mask, origin);
  for (int it = 0; it < iterations; ++it) {
    paper_.set("uReseed", reseedSalt(pattern, it, iterations, restartFlat));
    paper_.sample("uGrid", grid, gpu::Filter::Linear);
    paper_.sample("uField", field);
    paper_.image("uDst", gridTmp, GL_WRITE_ONLY);
    dispatch(paper_, mask ? &mask->matchBlocks : nullptr, w_, h_);
    std::swap(grid, gridTmp);
  }
}

void GridStage::synthesise(const Level& level, int pattern, int iterations, bool restartFlat, const RefineMask* mask) {
  for (const gpu::ComputeProgram* p : {&level.rowAvg, &level.match}) bindStripeCommon(*p, pattern, mask, level.origin);
  for (int it = 0; it < iterations; ++it) {
    level.rowAvg.sample("uGrid", level.grid, gpu::Filter::Linear);
    level.rowAvg.sample("uField", level.field);
    level.rowAvg.image("uRows", level.rows, GL_WRITE_ONLY);
    dispatch(level.rowAvg, mask ? &mask->rowBlocks : nullptr, level.w, level.h);
    level.match.set("uReseed", reseedSalt(std::max(pattern, 0), it, iterations, restartFlat));
    if (pattern < 0) level.match.set("uReseed1", reseedSalt(1, it, iterations, restartFlat));
    level.match.sample("uRows", level.rows, gpu::Filter::Linear);
    level.match.sample("uField", level.field);
    level.match.sample("uGrid", level.grid);
    level.match.image("uDst", level.tmp, GL_WRITE_ONLY);
    dispatch(level.match, mask ? &mask->matchBlocks : nullptr, level.w, level.h);
    std::swap(level.grid, level.tmp);
  }
}

void GridStage::coarseStart(const gpu::Texture& field, int iterations) {
  if (!coarseDown_) throw gpu::GlError("GridStage::coarseStart: not compiled for these settings");
  ScopedPass pass(timer_, "stripe-coarse");
  const int cw = (w_ + 1) / 2, ch = (h_ + 1) / 2;
  // Held for this pass only: a quarter of the full-resolution grid's texels each.
  gpu::Texture cGrid(cw, ch, GL_RGBA32F), cTmp(cw, ch, GL_RGBA32F), cRows(cw, ch, GL_R16F), cField(cw, ch, GL_RG16_SNORM);
  for (const gpu::Texture* t : {&cGrid, &cTmp, &cRows}) mirror(*t);
  coarseDown_->sample("uGrid", grid);
  coarseDown_->sample("uField", field);
  coarseDown_->image("uCoarseGrid", cGrid, GL_WRITE_ONLY);
  coarseDown_->image("uCoarseField", cField, GL_WRITE_ONLY);
  coarseDown_->dispatch2D(cw, ch);
  // Tile origins are even (pipeline/tiled.cpp), so the half-resolution pixel of the picture is
  // exact.
  const Level level{*coarseRowAvg_, *coarseMatch_, cGrid, cTmp, cRows, cField, cw, ch, origin / 2};
  synthesise(level, 0, iterations, true, nullptr);
  synthesise(level, 1, iterations, true, nullptr);
  coarseUp_->set("uSpacing", static_cast<float>(params_.spacing));
  coarseUp_->sample("uCoarseGrid", cGrid);
  coarseUp_->sample("uCoarseField", cField);
  coarseUp_->image("uGrid", grid, GL_WRITE_ONLY);
  coarseUp_->dispatch2D(w_, h_);
}

void GridStage::phaseSmooth(const gpu::Texture& field, const RefineMask* mask) {
  if (params_.phaseSmoothing <= 0) return;
  ScopedPass pass(timer_, "phase-smooth");
  smooth_.set("uSpacing", static_cast<float>(params_.spacing));
  smooth_.set("uMasked", mask ? 1 : 0);
  bindWindowScale(smooth_, params_, scale_);
  if (mask) smooth_.sample("uRefine", mask->dist);
  for (int it = 0; it < params_.phaseSmoothing; ++it) {
    if (mask) copyGridToTmp();
    smooth_.sample("uGrid", grid);
    smooth_.sample("uField", field);
    smooth_.image("uDst", gridTmp, GL_WRITE_ONLY);
    dispatch(smooth_, mask ? &mask->matchBlocks : nullptr, w_, h_);
    std::swap(grid, gridTmp);
  }
}

void GridStage::intersections(const gpu::Texture& field) {
  if (!intersections_) throw gpu::GlError("GridStage::intersections: not compiled for these settings");
  ScopedPass pass(timer_, "intersections");
  intersections_->set("uSpacing", static_cast<float>(params_.spacing));
  intersections_->sample("uGrid", grid);
  intersections_->sample("uField", field);
  bindWindowScale(*intersections_, params_, scale_);
  intersections_->image("uMarks", marks, GL_WRITE_ONLY);
  intersections_->dispatch2D(w_, h_);
}

void GridStage::enhance(const gpu::Texture& field) {
  if (!enhancePrime_) throw gpu::GlError("GridStage::enhance: not compiled for these settings");
  // The Voronoi cells of the intersections, over the per-pixel seeds (the grid start,
  // which floods the feature pixels into the same texture, has run by now).
  intersections(field);
  jfa(marks, 0, 1);
  const float d = static_cast<float>(params_.spacing);
  // Both passes read the cells (seeds, marks) and the window scale, and write one grid.
  auto cellPass = [&](const gpu::ComputeProgram& prog, const char* name, const gpu::Texture& dst) {
    ScopedPass pass(timer_, name);
    prog.set("uSpacing", d);
    prog.sample("uGrid", grid);
    prog.sample("uSeeds", seeds);
    prog.sample("uMarks", marks);
    bindWindowScale(prog, params_, scale_);
    prog.image("uDst", dst, GL_WRITE_ONLY);
    prog.dispatch2D(w_, h_);
  };
  enhancePrime_->sample("uField", field);
  cellPass(*enhancePrime_, "enhance-prime", prime);
  // G'': the synthesis run on G' in the grid's place, the grid itself set aside.
  std::swap(grid, saved);
  glCopyImageSubData(prime.id(), GL_TEXTURE_2D, 0, 0, 0, 0, grid.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
  stripes(0, params_.enhanceIterations, field, false, nullptr);
  stripes(1, params_.enhanceIterations, field, false, nullptr);
  phaseSmooth(field, nullptr);
  enhanceBlend_->set("uReach", params_.enhanceReach * d);
  enhanceBlend_->sample("uPrime", prime);
  cellPass(*enhanceBlend_, "enhance-blend", enhanced);
  std::swap(grid, saved);
}

void GridStage::keep() {
  glCopyImageSubData(grid.id(), GL_TEXTURE_2D, 0, 0, 0, 0, prevGrid.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
