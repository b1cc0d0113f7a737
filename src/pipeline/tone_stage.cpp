#include "pipeline/stages.h"

namespace hedcut::detail {

ToneStage::ToneStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer)
    : params_(params),
      timer_(timer),
      luminance_(programs["luminance.comp"]),
      blur_(programs["gauss_blur.comp"]),
      blurY_(programs["gauss_blur.comp#y"]) {
  if (params.adaptive.enabled) {
    spacingBlur_ = &programs["gauss_blur.comp#spacing"];
    spacingBlurY_ = &programs["gauss_blur.comp#spacing-y"];
  }
  if (params.tone.background != Background::Paper) return;
  statsFirst_ = &programs["background_stats.comp#first"];
  stats_ = &programs["background_stats.comp"];
  background_ = &programs["background.comp"];
}

void ToneStage::resize(int w, int h) {
  w_ = w;
  h_ = h;
  gpu::ensureTexture(rgb, w, h, GL_RGBA8);
  // Luminance and T lie in [0, 1]: 16-bit unorm keeps them to 1.5e-5 (8 bits would band
  // the dots' sizes); the scratch also holds the signed DoG.
  for (gpu::Texture* t : {&lum, &tone}) gpu::ensureTexture(*t, w, h, GL_R16);
  gpu::ensureTexture(scratch, w, h, GL_R32F);
  if (spacingBlur_) gpu::ensureTexture(spacing, w, h, GL_R32F);
  if (params_.tone.background == Background::Paper)
    for (gpu::Texture* t : {&bgStats, &bgTmp}) gpu::ensureTexture(*t, w, h, GL_RG32F);
}

void ToneStage::upload(const cv::Mat& bgr) {
  cv::Mat c = bgr.isContinuous() ? bgr : bgr.clone();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(rgb.id(), 0, 0, 0, w_, h_, GL_BGR, GL_UNSIGNED_BYTE, c.data);
  gpu::checkGl("upload frame");
}

void ToneStage::run(const core::Levels& levels) {
  ScopedPass pass(timer_, "tone");
  const ToneParams& tp = params_.tone;
  const float exponent = levels.exponent / tp.gamma;
  luminance_.set("uAdjust", levels.identity() && tp.gamma == 1.0f && tp.contrast == 1.0f ? 0 : 1);
  luminance_.set("uBlack", levels.black);
  luminance_.set("uWhite", levels.white);
  luminance_.set("uExponent", exponent);
  luminance_.set("uContrast", tp.contrast);
  luminance_.sample("uRgb", rgb);
  luminance_.image("uLum", lum, GL_WRITE_ONLY);
  luminance_.dispatch2D(w_, h_);
  // T: separable Gaussian, x then y.
  const std::vector<float> weights = normalisedHalf(gaussianHalf(params_.toneSigma));
  blur_.set("uWeights", weights);
  blurY_.set("uWeights", weights);
  separable(blur_, blurY_, lum, scratch, tone, w_, h_);
  if (spacingBlur_) {
    // The tone the window's scale follows, smooth at the scale of the grid (sigma = d),
    // so the spacing changes over several cells instead of from pixel to pixel.
    const std::vector<float> w = normalisedHalf(gaussianHalf(static_cast<float>(params_.spacing)));
    spacingBlur_->set("uWeights", w);
    spacingBlurY_->set("uWeights", w);
    separable(*spacingBlur_, *spacingBlurY_, tone, scratch, spacing, w_, h_);
  }
}

void ToneStage::background() {
  if (params_.tone.background != Background::Paper) return;
  ScopedPass pass(timer_, "background");
  // Local mean and mean square at sigma = d: the x pass squares, the y pass blurs both.
  const std::vector<float> wts = normalisedHalf(gaussianHalf(static_cast<float>(params_.spacing)));
  statsFirst_->set("uWeights", wts);
  stats_->set("uWeights", wts);
  separable(*statsFirst_, *stats_, lum, bgTmp, bgStats, w_, h_);
  background_->sample("uStats", bgStats);
  background_->image("uTone", tone, GL_READ_WRITE);
  background_->dispatch2D(w_, h_);
}

}  // namespace hedcut::detail
