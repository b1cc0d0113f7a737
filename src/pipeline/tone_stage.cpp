#include "pipeline/stages.h"

namespace hedcut::detail {

ToneStage::ToneStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer)
    : params_(params), timer_(timer), luminance_(programs["luminance.comp"]), blur_(programs["gauss_blur.comp"]) {}

void ToneStage::resize(int w, int h) {
  w_ = w;
  h_ = h;
  gpu::ensureTexture(rgb, w, h, GL_RGBA8);
  for (gpu::Texture* t : {&lum, &tone, &scratch}) gpu::ensureTexture(*t, w, h, GL_R32F);
}

void ToneStage::upload(const cv::Mat& bgr) {
  cv::Mat c = bgr.isContinuous() ? bgr : bgr.clone();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(rgb.id(), 0, 0, 0, w_, h_, GL_BGR, GL_UNSIGNED_BYTE, c.data);
  gpu::checkGl("upload frame");
}

void ToneStage::run() {
  ScopedPass pass(timer_, "tone");
  luminance_.sample("uRgb", rgb);
  luminance_.image("uLum", lum, GL_WRITE_ONLY);
  luminance_.dispatch2D(w_, h_);
  // T: separable Gaussian, x then y.
  blur_.set("uWeights", normalisedHalf(gaussianHalf(params_.toneSigma)));
  separable(blur_, blur_, lum, scratch, tone, w_, h_);
}

}  // namespace hedcut::detail
