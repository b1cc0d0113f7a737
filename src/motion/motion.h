#pragma once
// The temporal part of video: optical flow between consecutive input frames (OpenCV's
// DIS), the forward/backward consistency mask, and scene-cut detection. Knows nothing of
// the pipeline; the frame loop hands its result to Pipeline::runFrame.
#include <opencv2/core.hpp>

#include <memory>

namespace cv {
class DISOpticalFlow;
}

namespace hedcut::motion {

struct MotionEstimate {
  cv::Mat forward;        // CV_32FC2: previous frame -> current
  cv::Mat backward;       // CV_32FC2: current frame -> previous (what the warp samples)
  cv::Mat valid;          // CV_32FC1: 1 where backward and forward agree, else 0
  double validFraction = 0.0;
  float largest = 0.0f;   // the largest |backward| over the frame, px
};

// The largest length of a CV_32FC2 flow's vectors, px.
float largestMotion(const cv::Mat& flow);

// Occlusion test of Lai et al. 2018 on the backward flow B and the forward flow F
// sampled where B points: valid where |B + F(p + B)|^2 <= 0.01 (|B|^2 + |F(p + B)|^2) + 0.5.
// A pixel whose source p + B lies outside the previous frame is invalid, unless it lies
// within `outsideReach` pixels of it (F then sampled at the nearest edge pixel): the warm
// start continues its grid's phases that far past the edge (shaders/warm_merge.comp),
// so content entering at a frame's edge slides in with the grid around it.
cv::Mat consistencyMask(const cv::Mat& backward, const cv::Mat& forward, float outsideReach = 0.0f);

// The forward flow (previous frame -> current) of a backward flow B (current -> previous)
// by inverting its map: F(y) = -B(y + F(y)), solved by `iterations` fixed-point steps from
// F = -B, each a bilinear lookup of B. It converges where the backward map is one to one
// and smooth (a contraction wherever |grad B| < 1), so that consistencyMask(B, F) then
// passes exactly there, and fails where two pixels of the current frame take their picture
// from the same place of the previous one (a disocclusion's guessed flow, a fold) or the
// steps have not settled (a motion boundary). The warm start's mask takes it in place of a
// second optical flow the other way (docs/video.md item 2): on the coherence suite it
// marks as much as needs refining, and not the places where two flows of the same method
// merely disagree by their noise, at half the flow's cost (docs/coherence.md).
cv::Mat invertFlow(const cv::Mat& backward, int iterations);
inline constexpr int kFlowInversionSteps = 3;

// Motion boundaries (Lai et al.): |grad F|^2 > 0.01 |F|^2 + 0.002, as a 0/1 CV_32FC1 map.
cv::Mat motionBoundaries(const cv::Mat& flow);

// The backward flow of a frame moved by the affine map `m` (a point p of the previous
// frame goes to m p in this one): x -> m^-1 x - x, at every pixel of `size`. The exact
// motion of a clip rendered from a still (metrics::KnownMotion::pairMap), for judging a
// flow.
cv::Mat affineBackwardFlow(const cv::Matx23d& m, cv::Size size);
// The mean end-point error |a - b| of two flows over the pixels `margin` or more inside.
double meanEndPointError(const cv::Mat& a, const cv::Mat& b, int margin);

// Warps `image` (any type) of the previous frame into the current one along `backward`.
cv::Mat warpBackward(const cv::Mat& image, const cv::Mat& backward, int interpolation);

// DIS (Kroeger et al. 2016) at OpenCV's fast or medium preset, or Farneback (2003): the
// warm start uses DIS; `hedcut metrics` a stronger or a different flow, so that its
// yardstick does not share the warm start's errors.
// DisFine is DIS past the medium preset: patches down to full resolution, a denser patch
// grid and more iterations; too slow for the frame loop, meant for the yardstick.
// DisMediumFull is the medium preset with its patches searched down to full resolution (the
// preset stops at half resolution and upsamples the flow).
// DeepFlow and TvL1 are of another family than every DIS setting of the warm start, so a
// yardstick with them favours none of those settings (motion/contrib_flow.h: loaded at
// first use, from OpenCV's contrib module).
enum class FlowMethod { DisFast, DisMedium, DisMediumFull, DisFine, Farneback, DeepFlow, TvL1 };

class MotionEstimator {
 public:
  // scale < 1 computes the flow on frames downscaled by it (INTER_AREA) and scales the
  // vectors back up: a quarter of the work at 0.5, for a flow that is smooth anyway.
  explicit MotionEstimator(double scale = 1.0, FlowMethod method = FlowMethod::DisFast);
  ~MotionEstimator();
  // Flow both ways between two 8-bit gray frames of the same size.
  MotionEstimate estimate(const cv::Mat& prevGray, const cv::Mat& curGray);
  // How far past the previous frame's edge a source may lie and count as valid
  // (consistencyMask); 0, the default, is the yardstick's strict test.
  void setOutsideReach(float px) { outsideReach_ = px; }
  // estimate()'s forward flow inverted from its backward one (invertFlow) instead of a
  // second flow computed the other way: the warm start's mask; the yardstick keeps two.
  void setForwardByInversion(bool on) { invertForward_ = on; }
  // One direction: the flow u with from(x) ~ to(x + u), at full resolution whatever the
  // scale (the GPU flow's benchmark compares the methods one flow at a time).
  void flow(const cv::Mat& from, const cv::Mat& to, cv::Mat& out) { calc(from, to, out); }

 private:
  void calc(const cv::Mat& from, const cv::Mat& to, cv::Mat& flow);
  cv::Ptr<cv::DISOpticalFlow> dis_;
  double scale_ = 1.0;
  float outsideReach_ = 0.0f;
  bool invertForward_ = false;
  FlowMethod method_ = FlowMethod::DisFast;
};

// Below this share of pixels with consistent flow, a frame pair is a scene cut.
inline constexpr double kMinValidShare = 0.3;

// A scene cut: the gray histograms differ by more than `histogramThreshold` (half the
// L1 distance of the normalised 64-bin histograms, 0..1), or less than `minValid` of the
// pixels have consistent flow.
bool isSceneCut(const cv::Mat& prevGray, const cv::Mat& curGray, double validFraction,
                double histogramThreshold = 0.5, double minValid = kMinValidShare);

}  // namespace hedcut::motion
