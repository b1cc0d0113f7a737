#pragma once
// Temporal coherence of a stylised clip: the warping error of Lai et al. 2018,
//   E_warp = 1/(T-1) sum_t sum_p M_t(p) |O_t(p) - O^_{t-1}(p)|^2 / sum_p M_t(p),
// with O^_{t-1} the output t-1 warped into frame t by optical flow computed on the
// *input* frames, and M_t their non-occlusion mask (forward/backward consistency, minus
// motion boundaries). Reported on the raw output (dot jitter) and on the output blurred
// at sigma 3 px (tone flicker). Outputs are in [0, 1].
#include <opencv2/core.hpp>

#include "temporal/motion.h"

namespace hedcut::metrics {

class WarpError {
 public:
  // One frame pair: input frames as 8-bit gray, outputs as CV_32FC1 in [0, 1].
  void add(const cv::Mat& inPrevGray, const cv::Mat& inCurGray, const cv::Mat& outPrev, const cv::Mat& outCur);
  double raw() const { return pairs_ ? sumRaw_ / pairs_ : 0.0; }
  double blurred() const { return pairs_ ? sumBlur_ / pairs_ : 0.0; }
  int pairs() const { return pairs_; }

 private:
  temporal::MotionEstimator flow_;
  double sumRaw_ = 0.0, sumBlur_ = 0.0;
  int pairs_ = 0;
};

}  // namespace hedcut::metrics
