#include "metrics/temporal_metrics.h"

#include <opencv2/imgproc.hpp>

namespace hedcut::metrics {

namespace {
double maskedMse(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat d = a - b;
  const double m = cv::sum(mask)[0];
  return m > 0 ? cv::sum(d.mul(d).mul(mask))[0] / m : 0.0;
}
}  // namespace

void WarpError::add(const cv::Mat& inPrevGray, const cv::Mat& inCurGray, const cv::Mat& outPrev, const cv::Mat& outCur) {
  const temporal::MotionEstimate m = flow_.estimate(inPrevGray, inCurGray);
  cv::Mat mask = m.valid.clone();
  mask.setTo(0.0f, temporal::motionBoundaries(m.backward) > 0.5f);
  const cv::Mat warped = temporal::warpBackward(outPrev, m.backward, cv::INTER_LINEAR);
  sumRaw_ += maskedMse(outCur, warped, mask);
  cv::Mat bc, bw;
  cv::GaussianBlur(outCur, bc, cv::Size(0, 0), 3.0);
  cv::GaussianBlur(warped, bw, cv::Size(0, 0), 3.0);
  sumBlur_ += maskedMse(bc, bw, mask);
  ++pairs_;
}

}  // namespace hedcut::metrics
