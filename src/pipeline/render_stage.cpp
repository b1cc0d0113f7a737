#include "pipeline/stages.h"

namespace hedcut::detail {

RenderStage::RenderStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer,
                         const gpu::Texture& scale)
    : params_(params),
      timer_(timer),
      scale_(scale),
      programs_(programs),
      blur_(programs["gauss_blur.comp#lines"]),
      blurY_(programs["gauss_blur.comp#lines-y"]), render_(programs["render.comp"]) {
  if (params.toneFitRounds <= 0) return;
  decimate_ = &programs["gauss_decimate.comp"];
  decimateY_ = &programs["gauss_decimate.comp#y"];
  fit_ = &programs["tone_fit.comp"];
}

void RenderStage::resize(int w, int h, bool temporal) {
  w_ = w;
  h_ = h;
  // Ink and the line shade lie in [0, 1]: 16-bit unorm (docs/benchmarks.md, memory).
  for (gpu::Texture* t : {&output, &lineShade}) gpu::ensureTexture(*t, w, h, GL_R16);
  gpu::ensureTexture(style, w, h, GL_R8);
  if (params_.toneFitRounds > 0) {
    for (gpu::Texture* t : {&fitOut, &fitTone, &toneFix}) gpu::ensureTexture(*t, (w + 1) / 2, (h + 1) / 2, GL_R32F);
  }
  if (temporal) gpu::ensureTexture(prevStyle, w, h, GL_R8);
}

void RenderStage::bindInputs(const gpu::ComputeProgram& render, const gpu::Texture& tone, const gpu::Texture& grid,
                             const gpu::Texture& lines, const gpu::Texture& field, float outScale,
                             gpu::Filter between) const {
  render.set("uSpacing", static_cast<float>(params_.spacing));
  render.set("uSMax", params_.effectiveSMax());
  render.set("uSMaxFollowsSpacing", params_.sMax < 0.0f ? 1 : 0);
  bindWindowScale(render, params_, scale_);
  render.set("uDelta", params_.delta);
  render.set("uDrawLines", params_.drawLines ? 1 : 0);
  render.set("uOutScale", outScale);
  render.set("uStyleHysteresis", params_.styleHysteresis);
  render.sample("uTone", tone, between);
  render.sample("uGrid", grid);
  render.sample("uLines", lines, between);
  render.sample("uField", field);
  render.sample("uLineShade", lineShade, between);
  if (params_.toneFitRounds > 0) render.sample("uToneFix", toneFix, gpu::Filter::Linear);
}

void RenderStage::run(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines,
                      const gpu::Texture& field, const gpu::Texture& scratch, const FrameMotion* warm) {
  // Every input bound again for each draw: the feedback's own passes take the same units.
  auto draw = [&](bool fit) {
    bindInputs(render_, tone, grid, lines, field, 1.0f, gpu::Filter::Nearest);
    if (warm) {
      render_.sample("uPrevStyle", prevStyle);
      render_.sample("uFlow", warm->flow);
      render_.sample("uValid", warm->valid);
    }
    render_.set("uWarm", warm ? 1 : 0);
    render_.set("uToneFit", fit ? 1 : 0);
    render_.image("uStyle", style, GL_WRITE_ONLY);
    render_.image("uOut", output, GL_WRITE_ONLY);
    render_.dispatch2D(w_, h_);
  };
  {
    ScopedPass pass(timer_, "render");
    if (params_.drawLines) {
      // The lines' local white share, which the primitives' tone is divided by (render.comp).
      const std::vector<float> weights = normalisedHalf(gaussianHalf(params_.lineShadeSigma()));
      blur_.set("uWeights", weights);
      blurY_.set("uWeights", weights);
      separable(blur_, blurY_, lines, scratch, lineShade, w_, h_);
    }
    draw(false);
  }
  if (params_.toneFitRounds <= 0) return;
  ScopedPass pass(timer_, "tone-fit");
  halfBlur(tone, fitTone, scratch);
  for (int round = 0; round < params_.toneFitRounds; ++round) {
    halfBlur(output, fitOut, scratch);
    fitRound(fitOut, round == 0);
    // The style comes out as the first draw's: the correction does not enter it.
    draw(true);
  }
}

// The x half goes to the left half of the tone stage's full-size scratch, free once the
// line shade is blurred: a texture of its own cost 2 bytes a pixel of peak memory
// (docs/benchmarks.md). The y half reads only that part (its x is that of its own pixel,
// its y clamped to the frame).
void RenderStage::halfBlur(const gpu::Texture& src, const gpu::Texture& dst, const gpu::Texture& scratch) const {
  const int hw = toneFix.width(), hh = toneFix.height();
  const std::vector<float> weights = halfPixelGaussian(params_.toneFitSigma());
  decimate_->set("uWeights", weights);
  decimate_->sample("uSrc", src);
  decimate_->image("uDst", scratch, GL_WRITE_ONLY);
  decimate_->dispatch2D(hw, h_);
  decimateY_->set("uWeights", weights);
  decimateY_->sample("uSrc", scratch);
  decimateY_->image("uDst", dst, GL_WRITE_ONLY);
  decimateY_->dispatch2D(hw, hh);
}

void RenderStage::fitRound(const gpu::Texture& drawnBlur, bool first) const {
  fit_->set("uLimit", params_.toneFitLimit);
  fit_->set("uFirst", first ? 1 : 0);
  fit_->sample("uOutBlur", drawnBlur);
  fit_->sample("uToneBlur", fitTone);
  fit_->image("uFix", toneFix, GL_READ_WRITE);
  fit_->dispatch2D(toneFix.width(), toneFix.height());
}

void RenderStage::refit(const gpu::Texture& drawn, const gpu::Texture& scratch) {
  if (params_.toneFitRounds <= 0) return;
  ScopedPass pass(timer_, "tone-fit-scaled");
  halfBlur(drawn, fitOut, scratch);
  fitRound(fitOut, false);
}

void RenderStage::runScaled(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines,
                            const gpu::Texture& field, gpu::Texture& out, int outW, int outH) const {
  ScopedPass pass(timer_, "render-scaled");
  gpu::ensureTexture(out, outW, outH, GL_R16);
  // One scale for both axes: the caller keeps the aspect (the width's ratio is used).
  // Bilinear where the output's pixels fall between the input's; at the input's own size
  // the frame's own lookups, so that the render is the frame's bit for bit.
  const float outScale = static_cast<float>(outW) / static_cast<float>(w_);
  const bool enlarged = outScale >= 2.0f;  // render.comp's ENLARGED program draws it
  if (enlarged && !enlarged_) enlarged_ = &programs_["render.comp#enlarged"];
  const gpu::ComputeProgram& render = enlarged ? *enlarged_ : render_;
  bindInputs(render, tone, grid, lines, field, outScale, outW == w_ ? gpu::Filter::Nearest : gpu::Filter::Linear);
  render.set("uWarm", 0);
  render.set("uToneFit", params_.toneFitRounds > 0 ? 1 : 0);
  render.image("uStyle", style, GL_WRITE_ONLY);  // (not written at a scale)
  render.image("uOut", out, GL_WRITE_ONLY);
  render.dispatch2D(outW, outH);
}

void RenderStage::keep() {
  glCopyImageSubData(style.id(), GL_TEXTURE_2D, 0, 0, 0, 0, prevStyle.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
