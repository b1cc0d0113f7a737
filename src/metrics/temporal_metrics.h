#pragma once
// Temporal coherence of stylised clips, judged with a yardstick the warm start does not
// share: the warping error of Lai et al. 2018,
//   E_warp = 1/(T-1) sum_t sum_p M_t(p) e(O_t(p) - O^_{t-1}(p)) / sum_p M_t(p),
// with O^_{t-1} the output t-1 warped into frame t by optical flow computed on the
// *input* frames, M_t their non-occlusion mask (forward/backward consistency, minus
// motion boundaries), and e the absolute or the squared difference. The flow is a
// stronger one than the warm start's (DIS medium at full resolution, or Farneback as a
// cross-check), so the score sees the warm start's own flow errors. Reported on the
// raw output (dot jitter) and on the output blurred at sigma 3 px (tone flicker), next
// to the same figures of the input itself: a clip whose input changes a lot between
// frames cannot have a still output. Frame pairs at scene cuts are skipped and counted.
// Outputs are in [0, 1].
#include <opencv2/core.hpp>

#include <string>
#include <vector>

#include "motion/motion.h"

namespace hedcut::metrics {

// One frame pair's (or a mean's) errors.
struct WarpFigures {
  double maeRaw = 0.0, mseRaw = 0.0, maeBlurred = 0.0, mseBlurred = 0.0;
  // The resampling floor: what the yardstick charges an output whose frame t is exactly
  // its frame t - 1 moved along the yardstick's own flow (bicubic, sharper than the
  // bilinear warp the yardstick compares against), so no flow error and no flicker at
  // all. A sharp rendering loses detail under the bilinear warp, and that loss is scored
  // as error: no output can score much below this (docs/coherence.md, "The floor").
  double floorMaeRaw = 0.0, floorMaeBlurred = 0.0;
};

// One frame pair's figures: `cur` against `warped` (frame t - 1 moved into t), raw and
// blurred at sigma 3, over the pixels where the CV_32FC1 `mask` is 1 (the floor's left
// zero). With blurredDiff, also |blurred difference| there, zero off the mask.
WarpFigures warpFigures(const cv::Mat& cur, const cv::Mat& warped, const cv::Mat& mask, cv::Mat* blurredDiff = nullptr);

class WarpError {
 public:
  // `outputs` stylised clips are compared over the same input frames.
  explicit WarpError(motion::FlowMethod flow = motion::FlowMethod::DisMedium, int outputs = 1);

  // One frame pair: input frames as 8-bit gray, outputs as CV_32FC1 in [0, 1], one per
  // stylised clip. Returns false (and counts it) where the pair is a scene cut.
  bool add(const cv::Mat& inPrevGray, const cv::Mat& inCurGray, const std::vector<cv::Mat>& outPrev,
           const std::vector<cv::Mat>& outCur);
  bool add(const cv::Mat& inPrevGray, const cv::Mat& inCurGray, const cv::Mat& outPrev, const cv::Mat& outCur) {
    return add(inPrevGray, inCurGray, std::vector<cv::Mat>{outPrev}, std::vector<cv::Mat>{outCur});
  }

  int pairs() const { return static_cast<int>(input_.size()); }
  int sceneCuts() const { return cuts_; }
  // Means over the pairs measured.
  WarpFigures mean(int output = 0) const { return meanOf(out_[static_cast<size_t>(output)]); }
  WarpFigures inputMean() const { return meanOf(input_); }
  // Per pair, in order (scene cuts left out); frameOf gives each pair's frame index t.
  const std::vector<WarpFigures>& perPair(int output = 0) const { return out_[static_cast<size_t>(output)]; }
  const std::vector<WarpFigures>& inputPerPair() const { return input_; }
  const std::vector<int>& frameOf() const { return frames_; }

  // With keepMaps on, lastBlurredError(k) is the last pair's |blurred difference| of output
  // k, zero off the mask: where the flicker is.
  void keepMaps(bool on) { keepMaps_ = on; }
  const cv::Mat& lastBlurredError(int output = 0) const { return maps_[static_cast<size_t>(output)]; }

  // Backwards-compatible means: squared error, raw and blurred.
  double raw() const { return mean().mseRaw; }
  double blurred() const { return mean().mseBlurred; }

 private:
  static WarpFigures meanOf(const std::vector<WarpFigures>& v);
  motion::MotionEstimator flow_;
  std::vector<WarpFigures> input_;
  std::vector<std::vector<WarpFigures>> out_;
  std::vector<int> frames_;
  bool keepMaps_ = false;
  std::vector<cv::Mat> maps_;
  int cuts_ = 0, seen_ = 0;
};

// The per-pair curves as a PNG-ready 8-bit BGR image: raw error above, blurred below,
// the input's own error in grey and each output in its colour, with `labels`.
cv::Mat plotWarpCurves(const WarpError& e, const std::vector<std::string>& labels);

}  // namespace hedcut::metrics
