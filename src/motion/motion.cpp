#include "motion/motion.h"

#include "motion/contrib_flow.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace hedcut::motion {

MotionEstimator::MotionEstimator(double scale, FlowMethod method) : scale_(scale), method_(method) {
  if (method != FlowMethod::Farneback && method != FlowMethod::DeepFlow && method != FlowMethod::TvL1)
    dis_ = cv::DISOpticalFlow::create(method == FlowMethod::DisFast ? cv::DISOpticalFlow::PRESET_FAST
                                                                    : cv::DISOpticalFlow::PRESET_MEDIUM);
  // The medium preset searches its patches down to half resolution only and upsamples the
  // flow bilinearly; the warm start's kept grid moves with that flow's errors, so its
  // search goes on to full resolution (docs/video.md item 1), as the yardstick's does.
  if (method == FlowMethod::DisMediumFull || method == FlowMethod::DisFine) dis_->setFinestScale(0);
  if (method == FlowMethod::DisFine) {
    dis_->setPatchStride(2);
    dis_->setGradientDescentIterations(40);
    dis_->setVariationalRefinementIterations(10);
  }
}
MotionEstimator::~MotionEstimator() = default;

cv::Mat warpBackward(const cv::Mat& image, const cv::Mat& backward, int interpolation) {
  cv::Mat map(backward.size(), CV_32FC2);
  for (int y = 0; y < backward.rows; ++y) {
    const cv::Vec2f* b = backward.ptr<cv::Vec2f>(y);
    cv::Vec2f* m = map.ptr<cv::Vec2f>(y);
    for (int x = 0; x < backward.cols; ++x) m[x] = {static_cast<float>(x) + b[x][0], static_cast<float>(y) + b[x][1]};
  }
  cv::Mat out;
  cv::remap(image, out, map, cv::noArray(), interpolation, cv::BORDER_REPLICATE);
  return out;
}

cv::Mat affineBackwardFlow(const cv::Matx23d& m, cv::Size size) {
  cv::Matx23d inv;
  cv::invertAffineTransform(m, inv);
  cv::Mat flow(size, CV_32FC2);
  for (int y = 0; y < size.height; ++y) {
    cv::Vec2f* f = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < size.width; ++x)
      f[x] = {static_cast<float>(inv(0, 0) * x + inv(0, 1) * y + inv(0, 2) - x),
              static_cast<float>(inv(1, 0) * x + inv(1, 1) * y + inv(1, 2) - y)};
  }
  return flow;
}

double meanEndPointError(const cv::Mat& a, const cv::Mat& b, int margin) {
  CV_Assert(a.size() == b.size() && a.type() == CV_32FC2 && b.type() == CV_32FC2);
  double sum = 0.0;
  int64_t n = 0;
  for (int y = margin; y < a.rows - margin; ++y) {
    const cv::Vec2f *pa = a.ptr<cv::Vec2f>(y), *pb = b.ptr<cv::Vec2f>(y);
    for (int x = margin; x < a.cols - margin; ++x) {
      const cv::Vec2f d = pa[x] - pb[x];
      sum += std::sqrt(static_cast<double>(d.dot(d)));
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

namespace {

// A CV_32FC2 map's bilinear value at (x, y), in pixel units, with the frame's edge
// replicated: cv::remap's INTER_LINEAR and BORDER_REPLICATE, without its weights rounded
// to 1/32 px and without building a full-frame map for each lookup pass, which cost the
// frame loop's flow thread more than the lookups (docs/benchmarks.md, "Runs of pixels in
// the separable passes"). A position past the frame, or not a number, reads the edge.
cv::Vec2f bilinearAt(const cv::Mat& m, float x, float y) {
  const float w = static_cast<float>(m.cols), h = static_cast<float>(m.rows);
  if (!(x > -1.0f)) x = -1.0f;
  if (!(x < w)) x = w;
  if (!(y > -1.0f)) y = -1.0f;
  if (!(y < h)) y = h;
  const float fx = std::floor(x), fy = std::floor(y), ax = x - fx, ay = y - fy;
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int xa = std::clamp(x0, 0, m.cols - 1), xb = std::clamp(x0 + 1, 0, m.cols - 1);
  const cv::Vec2f* ra = m.ptr<cv::Vec2f>(std::clamp(y0, 0, m.rows - 1));
  const cv::Vec2f* rb = m.ptr<cv::Vec2f>(std::clamp(y0 + 1, 0, m.rows - 1));
  const cv::Vec2f top = ra[xa] * (1.0f - ax) + ra[xb] * ax, bottom = rb[xa] * (1.0f - ax) + rb[xb] * ax;
  return top * (1.0f - ay) + bottom * ay;
}

}  // namespace

cv::Mat consistencyMask(const cv::Mat& backward, const cv::Mat& forward, float outsideReach) {
  CV_Assert(backward.type() == CV_32FC2 && forward.type() == CV_32FC2 && backward.size() == forward.size());
  cv::Mat valid(backward.size(), CV_32FC1);
  for (int y = 0; y < backward.rows; ++y) {
    const cv::Vec2f* b = backward.ptr<cv::Vec2f>(y);
    float* v = valid.ptr<float>(y);
    for (int x = 0; x < backward.cols; ++x) {
      const float px = static_cast<float>(x) + b[x][0], py = static_cast<float>(y) + b[x][1];
      const cv::Vec2f f = bilinearAt(forward, px, py);  // F at where p came from
      const float sx = b[x][0] + f[0], sy = b[x][1] + f[1];
      const float nb = b[x].dot(b[x]), nf = f.dot(f);
      const float r = outsideReach;
      const bool inside = px >= -r && py >= -r && px <= static_cast<float>(backward.cols - 1) + r &&
                          py <= static_cast<float>(backward.rows - 1) + r;
      v[x] = inside && sx * sx + sy * sy <= 0.01f * (nb + nf) + 0.5f ? 1.0f : 0.0f;
    }
  }
  return valid;
}

cv::Mat invertFlow(const cv::Mat& backward, int iterations) {
  CV_Assert(backward.type() == CV_32FC2);
  cv::Mat forward = -backward, next(backward.size(), CV_32FC2);
  for (int k = 0; k < iterations; ++k) {
    for (int y = 0; y < backward.rows; ++y) {
      const cv::Vec2f* f = forward.ptr<cv::Vec2f>(y);
      cv::Vec2f* n = next.ptr<cv::Vec2f>(y);
      for (int x = 0; x < backward.cols; ++x)
        n[x] = -bilinearAt(backward, static_cast<float>(x) + f[x][0], static_cast<float>(y) + f[x][1]);
    }
    std::swap(forward, next);
  }
  return forward;
}

cv::Mat motionBoundaries(const cv::Mat& flow) {
  std::vector<cv::Mat> ch;
  cv::split(flow, ch);
  cv::Mat ux, uy, vx, vy;
  cv::Sobel(ch[0], ux, CV_32F, 1, 0, 1, 0.5);
  cv::Sobel(ch[0], uy, CV_32F, 0, 1, 1, 0.5);
  cv::Sobel(ch[1], vx, CV_32F, 1, 0, 1, 0.5);
  cv::Sobel(ch[1], vy, CV_32F, 0, 1, 1, 0.5);
  cv::Mat grad2 = ux.mul(ux) + uy.mul(uy) + vx.mul(vx) + vy.mul(vy);
  cv::Mat mag2 = ch[0].mul(ch[0]) + ch[1].mul(ch[1]);
  cv::Mat boundary = grad2 > 0.01 * mag2 + 0.002;
  cv::Mat out;
  boundary.convertTo(out, CV_32F, 1.0 / 255.0);
  return out;
}

void MotionEstimator::calc(const cv::Mat& from, const cv::Mat& to, cv::Mat& flow) {
  if (dis_) dis_->calc(from, to, flow);
  else if (method_ == FlowMethod::DeepFlow) contribFlow(ContribFlow::DeepFlow, from, to, flow);
  else if (method_ == FlowMethod::TvL1) contribFlow(ContribFlow::TvL1, from, to, flow);
  // Farneback with a 5-level pyramid and a 15 px window: OpenCV's sample settings.
  else cv::calcOpticalFlowFarneback(from, to, flow, 0.5, 5, 15, 3, 7, 1.5, 0);
}

MotionEstimate MotionEstimator::estimate(const cv::Mat& prevGray, const cv::Mat& curGray) {
  MotionEstimate m;
  if (scale_ < 1.0) {
    cv::Mat p, c, b, f;
    cv::resize(prevGray, p, cv::Size(), scale_, scale_, cv::INTER_AREA);
    cv::resize(curGray, c, cv::Size(), scale_, scale_, cv::INTER_AREA);
    calc(c, p, b);
    if (invertForward_) f = invertFlow(b, kFlowInversionSteps);
    else calc(p, c, f);
    cv::resize(b, m.backward, curGray.size(), 0, 0, cv::INTER_LINEAR);
    cv::resize(f, m.forward, curGray.size(), 0, 0, cv::INTER_LINEAR);
    m.backward *= 1.0 / scale_;
    m.forward *= 1.0 / scale_;
  } else {
    calc(curGray, prevGray, m.backward);
    if (invertForward_) m.forward = invertFlow(m.backward, kFlowInversionSteps);
    else calc(prevGray, curGray, m.forward);
  }
  m.valid = consistencyMask(m.backward, m.forward, outsideReach_);
  m.validFraction = cv::mean(m.valid)[0];
  m.largest = largestMotion(m.backward);
  return m;
}

float largestMotion(const cv::Mat& flow) {
  float best = 0.0f;
  for (int y = 0; y < flow.rows; ++y) {
    const cv::Vec2f* row = flow.ptr<cv::Vec2f>(y);
    for (int x = 0; x < flow.cols; ++x) best = std::max(best, row[x][0] * row[x][0] + row[x][1] * row[x][1]);
  }
  return std::sqrt(best);
}

bool isSceneCut(const cv::Mat& prevGray, const cv::Mat& curGray, double validFraction, double histogramThreshold,
                double minValid) {
  auto hist = [](const cv::Mat& g) {
    cv::Mat h;
    const int bins = 64;
    const float range[] = {0, 256};
    const float* ranges[] = {range};
    cv::calcHist(&g, 1, nullptr, cv::Mat(), h, 1, &bins, ranges);
    return h / static_cast<double>(g.total());
  };
  const double l1 = cv::norm(hist(prevGray), hist(curGray), cv::NORM_L1) * 0.5;
  return l1 > histogramThreshold || validFraction < minValid;
}

}  // namespace hedcut::motion
