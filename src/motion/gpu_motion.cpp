#include "motion/gpu_motion.h"

#include "gpu/shaders.h"
#include "motion/motion.h"

namespace hedcut::motion {

GpuMotion::GpuMotion(const GpuFlowParams& params, float outsideReach, bool invertForward)
    : flow_(params),
      consistency_("flow_consistency.comp", gpu::shaderSource("flow_consistency.comp")),
      invert_("flow_invert.comp", gpu::shaderSource("flow_invert.comp")),
      count_(sizeof(GLuint)),
      outsideReach_(outsideReach),
      invertForward_(invertForward) {}

void GpuMotion::setTimer(gpu::PassTimer* timer) {
  timer_ = timer;
  flow_.setTimer(timer);
}

bool GpuMotion::next(const cv::Mat& gray) {
  const int cur = current_, prev = 1 - current_;
  // A frame of another size cannot pair with the one before it.
  if (hasPrevious_ && (pyramids_[prev].width() != gray.cols || pyramids_[prev].height() != gray.rows))
    hasPrevious_ = false;
  flow_.build(gray, pyramids_[cur]);
  current_ = prev;  // this frame is the next call's previous one
  if (!hasPrevious_) {
    hasPrevious_ = true;
    return false;
  }
  const int w = gray.cols, h = gray.rows;
  gpu::ensureTexture(backward_, w, h, GL_RG32F);
  gpu::ensureTexture(valid_, w, h, GL_R32F);
  const gpu::Texture& b = flow_.compute(pyramids_[cur], pyramids_[prev]);
  glCopyImageSubData(b.id(), GL_TEXTURE_2D, 0, 0, 0, 0, backward_.id(), GL_TEXTURE_2D, 0, 0, 0, 0, w, h, 1);
  if (invertForward_) {
    gpu::ScopedPass pass(timer_, "flow-invert");
    invert_.sample("uBackward", backward_, gpu::Filter::Linear);
    for (int k = 0; k < motion::kFlowInversionSteps; ++k) {
      gpu::Texture& out = inverted_[k % 2];
      gpu::ensureTexture(out, w, h, GL_RG32F);
      invert_.set("uFirst", k == 0 ? 1 : 0);
      invert_.sample("uForward", inverted_[(k + 1) % 2]);
      invert_.image("uOut", out, GL_WRITE_ONLY);
      invert_.dispatch2D(w, h);
      forward_ = &out;
    }
  } else {
    forward_ = &flow_.compute(pyramids_[prev], pyramids_[cur]);
  }
  const gpu::Texture& f = *forward_;
  gpu::ScopedPass pass(timer_, "flow-mask");
  const GLuint zero = 0;
  count_.upload(&zero, sizeof(zero));
  consistency_.sample("uBackward", backward_);
  consistency_.sample("uForward", f, gpu::Filter::Linear);
  consistency_.set("uReach", outsideReach_);
  consistency_.image("uValid", valid_, GL_WRITE_ONLY);
  consistency_.storage("Count", count_);
  consistency_.dispatch2D(w, h);
  GLuint valid = 0;
  count_.download(&valid, sizeof(valid));  // the frame loop's cut test needs it now
  validFraction_ = static_cast<double>(valid) / (static_cast<double>(w) * h);
  return true;
}

cv::Mat GpuMotion::backwardMat() const { return readTexture(backward_, 2); }
cv::Mat GpuMotion::validMat() const { return readTexture(valid_, 1); }
cv::Mat GpuMotion::forwardMat() const { return readTexture(*forward_, 2); }

}  // namespace hedcut::motion
