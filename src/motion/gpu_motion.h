#pragma once
// The warm start's motion computed on the GPU: for each new frame, the backward flow
// between it and the previous frame by motion::GpuFlow, the forward flow inverted from it
// (shaders/flow_invert.comp, the GPU twin of motion::invertFlow) or computed by GpuFlow
// too (invertForward false: two flows, as the yardstick takes them), and their consistency
// mask (shaders/flow_consistency.comp, the GPU twin of motion::consistencyMask), left on
// the GPU for the pipeline's warm start (Pipeline::Motion's textures). Each frame's pyramid
// is built once and serves both its pairs, with the frame before and the frame after.
// `hedcut --warm-flow gpu` (docs/video.md).
#include <opencv2/core.hpp>

#include "motion/gpu_flow.h"

namespace hedcut::motion {

class GpuMotion {
 public:
  // outsideReach: how far past the previous frame's edge a source may lie and count as
  // valid (motion::MotionEstimator::setOutsideReach).
  explicit GpuMotion(const GpuFlowParams& params = {}, float outsideReach = 0.0f, bool invertForward = true);

  // Takes the next frame (8-bit gray). When a previous frame is kept, computes the pair's
  // flows and mask and returns true; the first frame, and the first after forget(),
  // return false.
  bool next(const cv::Mat& gray);
  // The next frame starts afresh (a scene cut: no flow across it).
  void forget() { hasPrevious_ = false; }

  // The last pair's backward flow (RG32F, current frame to previous, pixels), its mask
  // (R32F, 1 valid, 0 not) and the share of valid pixels.
  const gpu::Texture& backward() const { return backward_; }
  const gpu::Texture& valid() const { return valid_; }
  // The pair's forward flow (previous frame to current), valid until the next call.
  const gpu::Texture& forward() const { return *forward_; }
  double validFraction() const { return validFraction_; }
  // The same read back (for tests and tools).
  cv::Mat backwardMat() const;
  cv::Mat validMat() const;
  cv::Mat forwardMat() const;

  void setTimer(gpu::PassTimer* timer);

 private:
  GpuFlow flow_;
  gpu::ComputeProgram consistency_, invert_;
  gpu::Buffer count_;
  FlowPyramid pyramids_[2];
  int current_ = 0;
  bool hasPrevious_ = false;
  float outsideReach_ = 0.0f;
  bool invertForward_ = true;
  gpu::Texture backward_, valid_;
  gpu::Texture inverted_[2];               // the inversion's steps, ping-ponged
  const gpu::Texture* forward_ = nullptr;  // the flow's own output texture, or an inverted_
  double validFraction_ = 0.0;
  gpu::PassTimer* timer_ = nullptr;
};

}  // namespace hedcut::motion
