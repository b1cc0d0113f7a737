#include "pipeline/stages.h"

namespace hedcut::detail {

RenderStage::RenderStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer,
                         const gpu::Texture& scale)
    : params_(params), timer_(timer), scale_(scale), blur_(programs["gauss_blur.comp#lines"]), render_(programs["render.comp"]) {}

void RenderStage::resize(int w, int h, bool temporal) {
  w_ = w;
  h_ = h;
  for (gpu::Texture* t : {&output, &lineShade, &style}) gpu::ensureTexture(*t, w, h, GL_R32F);
  if (temporal) gpu::ensureTexture(prevStyle, w, h, GL_R32F);
}

void RenderStage::bindInputs(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines,
                             const gpu::Texture& field, float outScale, gpu::Filter between) const {
  render_.set("uSpacing", static_cast<float>(params_.spacing));
  render_.set("uSMax", params_.effectiveSMax());
  render_.set("uSMaxFollowsSpacing", params_.sMax < 0.0f ? 1 : 0);
  bindWindowScale(render_, params_, scale_);
  render_.set("uDelta", params_.delta);
  render_.set("uDotModel", params_.dotModel == DotModel::Exact ? 1 : 0);
  render_.set("uDrawLines", params_.drawLines ? 1 : 0);
  render_.set("uOutScale", outScale);
  render_.set("uStyleHysteresis", params_.styleHysteresis);
  render_.sample("uTone", tone, between);
  render_.sample("uGrid", grid);
  render_.sample("uLines", lines, between);
  render_.sample("uField", field);
  render_.sample("uLineShade", lineShade, between);
}

void RenderStage::run(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines,
                      const gpu::Texture& field, const gpu::Texture& scratch, const FrameMotion* warm) {
  ScopedPass pass(timer_, "render");
  if (params_.drawLines) {
    // The lines' local white share, which the primitives' tone is divided by (render.comp).
    blur_.set("uWeights", normalisedHalf(gaussianHalf(params_.lineShadeSigma())));
    separable(blur_, blur_, lines, scratch, lineShade, w_, h_);
  }
  bindInputs(tone, grid, lines, field, 1.0f, gpu::Filter::Nearest);
  if (warm) {
    render_.sample("uPrevStyle", prevStyle);
    render_.sample("uFlow", warm->flow);
    render_.sample("uValid", warm->valid);
  }
  render_.set("uWarm", warm ? 1 : 0);
  render_.image("uStyle", style, GL_WRITE_ONLY);
  render_.image("uOut", output, GL_WRITE_ONLY);
  render_.dispatch2D(w_, h_);
}

void RenderStage::runScaled(const gpu::Texture& tone, const gpu::Texture& grid, const gpu::Texture& lines,
                            const gpu::Texture& field, gpu::Texture& out, int outW, int outH) {
  ScopedPass pass(timer_, "render-scaled");
  gpu::ensureTexture(out, outW, outH, GL_R32F);
  // One scale for both axes: the caller keeps the aspect (the width's ratio is used).
  // Bilinear where the output's pixels fall between the input's; at the input's own size
  // the frame's own lookups, so that the render is the frame's bit for bit.
  bindInputs(tone, grid, lines, field, static_cast<float>(outW) / static_cast<float>(w_),
             outW == w_ ? gpu::Filter::Nearest : gpu::Filter::Linear);
  render_.set("uWarm", 0);
  render_.image("uStyle", style, GL_WRITE_ONLY);  // (not written at a scale)
  render_.image("uOut", out, GL_WRITE_ONLY);
  render_.dispatch2D(outW, outH);
}

void RenderStage::keep() {
  glCopyImageSubData(style.id(), GL_TEXTURE_2D, 0, 0, 0, 0, prevStyle.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w_, h_, 1);
}

}  // namespace hedcut::detail
