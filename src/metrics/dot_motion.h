#pragma once
// Coherence against a *known* motion: for clips made from a still by hedcut-make-clip
// --motion, whose every frame is the still under a known affine map, the truest yardstick
// there is (no flow at all, so none of a flow's errors in it):
//  - the warping error with the exact motion: output t against output t - 1 moved by the
//    frame-to-frame map (bilinear), raw and blurred at sigma 3 px, over the pixels whose
//    source lies well inside the previous frame;
//  - each dot's own motion: dots are found in output t - 1, carried by the map, and
//    matched to the nearest dot of output t; the residual (how far a dot lands from where
//    the picture took it) and the relative change of its ink, as percentiles. A
//    structure grid's dots should all move with the picture and keep their ink; the
//    percentiles tell a few dots that jump or morph (lattice defects, refinement pops)
//    from all of them drifting a little, which a mean cannot.
// Outputs are CV_32FC1 in [0, 1], ink dark.
#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace hedcut::metrics {

// The motion file of hedcut-make-clip --motion: per frame, the 2 x 3 source-to-frame map.
struct KnownMotion {
  int width = 0, height = 0;
  std::vector<cv::Matx23d> sourceToFrame;
  // The map that takes frame t - 1's pixels to frame t's (t >= 1).
  cv::Matx23d pairMap(size_t t) const;
};
// Reads it; throws std::runtime_error naming the file and the reason.
KnownMotion readKnownMotion(const std::string& path);

struct Percentiles {
  double mean = 0.0, p50 = 0.0, p90 = 0.0, p99 = 0.0;
};

struct DotMotion {
  size_t tracked = 0;          // dot pairs matched over all frame pairs
  double lostShare = 0.0;      // share of the dots of t - 1 with no dot of t within d / 3
  Percentiles residualPx;      // |where the dot is - where the motion took it|, pixels
  Percentiles inkChange;       // |ink_t - ink_t-1| / ink_t-1 of the matched dots
  double maeRaw = 0.0, maeBlurred = 0.0;  // the warping error with the exact motion
};

// Dots of a rendering: the connected cores of ink above one half, no larger than 0.8 d^2
// and no wider than d + 2, each centred on its ink within d / 2 of itself (the ink
// centroid, refined three times), with that ink as its mass.
struct TrackedDot {
  cv::Point2d centre;
  double ink = 0.0;
};
std::vector<TrackedDot> findTrackedDots(const cv::Mat& render, double spacing);

class DotMotionMeter {
 public:
  // trackDots false: the warping error alone (for the input, which has no dots).
  explicit DotMotionMeter(double spacing, bool trackDots = true) : spacing_(spacing), trackDots_(trackDots) {}
  // One frame pair: `map` takes the previous frame's pixels to the current one's.
  void add(const cv::Mat& prev, const cv::Mat& cur, const cv::Matx23d& map);
  DotMotion result() const;

 private:
  double spacing_;
  bool trackDots_;
  std::vector<double> residuals_, inkChanges_;
  size_t candidates_ = 0;
  double rawSum_ = 0.0, blurredSum_ = 0.0;
  int pairs_ = 0;
};

}  // namespace hedcut::metrics
