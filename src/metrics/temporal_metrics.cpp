#include "metrics/temporal_metrics.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

namespace hedcut::metrics {

WarpFigures warpFigures(const cv::Mat& cur, const cv::Mat& warped, const cv::Mat& mask, cv::Mat* blurredDiff) {
  WarpFigures f;
  const double m = cv::sum(mask)[0];
  if (m <= 0) return f;
  auto one = [&](const cv::Mat& a, const cv::Mat& b, double& mae, double& mse) {
    cv::Mat d = a - b;
    mae = cv::sum(cv::abs(d).mul(mask))[0] / m;
    mse = cv::sum(d.mul(d).mul(mask))[0] / m;
  };
  one(cur, warped, f.maeRaw, f.mseRaw);
  cv::Mat bc, bw;
  cv::GaussianBlur(cur, bc, cv::Size(0, 0), 3.0);
  cv::GaussianBlur(warped, bw, cv::Size(0, 0), 3.0);
  one(bc, bw, f.maeBlurred, f.mseBlurred);
  if (blurredDiff) *blurredDiff = cv::abs(bc - bw).mul(mask);
  return f;
}

WarpError::WarpError(motion::FlowMethod flow, int outputs)
    : flow_(1.0, flow), out_(static_cast<size_t>(std::max(outputs, 1))) {}

bool WarpError::add(const cv::Mat& inPrevGray, const cv::Mat& inCurGray, const std::vector<cv::Mat>& outPrev,
                    const std::vector<cv::Mat>& outCur) {
  ++seen_;
  const motion::MotionEstimate m = flow_.estimate(inPrevGray, inCurGray);
  if (motion::isSceneCut(inPrevGray, inCurGray, m.validFraction)) {
    ++cuts_;
    return false;
  }
  cv::Mat mask = m.valid.clone();
  mask.setTo(0.0f, motion::motionBoundaries(m.backward) > 0.5f);
  cv::Mat p32, c32;
  inPrevGray.convertTo(p32, CV_32F, 1.0 / 255.0);
  inCurGray.convertTo(c32, CV_32F, 1.0 / 255.0);
  input_.push_back(warpFigures(c32, motion::warpBackward(p32, m.backward, cv::INTER_LINEAR), mask));
  maps_.resize(out_.size());
  for (size_t k = 0; k < out_.size() && k < outPrev.size() && k < outCur.size(); ++k) {
    const cv::Mat warped = motion::warpBackward(outPrev[k], m.backward, cv::INTER_LINEAR);
    WarpFigures f = warpFigures(outCur[k], warped, mask, keepMaps_ ? &maps_[k] : nullptr);
    const WarpFigures floor = warpFigures(motion::warpBackward(outPrev[k], m.backward, cv::INTER_CUBIC), warped, mask);
    f.floorMaeRaw = floor.maeRaw;
    f.floorMaeBlurred = floor.maeBlurred;
    out_[k].push_back(f);
  }
  frames_.push_back(seen_);
  return true;
}

WarpFigures WarpError::meanOf(const std::vector<WarpFigures>& v) {
  WarpFigures s;
  for (const auto& f : v) {
    s.maeRaw += f.maeRaw;
    s.mseRaw += f.mseRaw;
    s.maeBlurred += f.maeBlurred;
    s.mseBlurred += f.mseBlurred;
    s.floorMaeRaw += f.floorMaeRaw;
    s.floorMaeBlurred += f.floorMaeBlurred;
  }
  if (!v.empty()) {
    const double n = static_cast<double>(v.size());
    s.maeRaw /= n;
    s.mseRaw /= n;
    s.maeBlurred /= n;
    s.mseBlurred /= n;
    s.floorMaeRaw /= n;
    s.floorMaeBlurred /= n;
  }
  return s;
}

cv::Mat plotWarpCurves(const WarpError& e, const std::vector<std::string>& labels) {
  const int w = 960, panelH = 260, left = 70, right = 20, top = 30, bottom = 30;
  cv::Mat img(2 * panelH, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar colours[] = {{200, 80, 0}, {0, 90, 220}, {40, 160, 40}, {160, 40, 160}};
  const cv::Scalar grey(150, 150, 150);
  const std::vector<int>& frames = e.frameOf();
  const int lastFrame = frames.empty() ? 1 : std::max(frames.back(), 1);
  for (int panel = 0; panel < 2; ++panel) {
    auto value = [&](const WarpFigures& f) { return panel == 0 ? f.maeRaw : f.maeBlurred; };
    double ymax = 1e-9;
    for (const auto& f : e.inputPerPair()) ymax = std::max(ymax, value(f));
    for (int k = 0; k < static_cast<int>(labels.size()); ++k)
      for (const auto& f : e.perPair(k)) ymax = std::max(ymax, value(f));
    ymax *= 1.1;
    const int y0 = panel * panelH + top, y1 = (panel + 1) * panelH - bottom;
    auto px = [&](int frame) { return left + (w - left - right) * frame / lastFrame; };
    auto py = [&](double v) { return y1 - static_cast<int>((y1 - y0) * v / ymax); };
    cv::rectangle(img, {left, y0}, {w - right, y1}, cv::Scalar(0, 0, 0), 1);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.4g", ymax);
    cv::putText(img, buf, {4, y0 + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, "0", {left - 14, y1}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    std::snprintf(buf, sizeof buf, "frame %d", lastFrame);
    cv::putText(img, buf, {w - right - 70, y1 + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(img, panel == 0 ? "warping error, raw (mean abs)" : "warping error, blurred sigma 3 (mean abs)",
                {left + 6, y0 - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    auto curve = [&](const std::vector<WarpFigures>& v, const cv::Scalar& c) {
      for (size_t i = 1; i < v.size(); ++i)
        cv::line(img, {px(frames[i - 1]), py(value(v[i - 1]))}, {px(frames[i]), py(value(v[i]))}, c, 2, cv::LINE_AA);
    };
    // The legend, right-aligned above the panel: the input in grey, then each output.
    std::vector<std::pair<std::string, cv::Scalar>> legend{{"input", grey}};
    curve(e.inputPerPair(), grey);
    for (int k = 0; k < static_cast<int>(labels.size()); ++k) {
      curve(e.perPair(k), colours[k % 4]);
      legend.emplace_back(labels[static_cast<size_t>(k)], colours[k % 4]);
    }
    int lx = w - right;
    for (auto it = legend.rbegin(); it != legend.rend(); ++it) {
      lx -= cv::getTextSize(it->first, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr).width + 16;
      cv::putText(img, it->first, {lx, y0 - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, it->second, 1, cv::LINE_AA);
    }
  }
  return img;
}

}  // namespace hedcut::metrics
