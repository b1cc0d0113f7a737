#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <random>

#include "metrics/dot_motion.h"
#include "metrics/quality.h"
#include "metrics/temporal_metrics.h"
#include "motion/contrib_flow.h"

using hedcut::metrics::measureDots;

namespace {
cv::Mat drawDots(const std::vector<cv::Point2f>& pts, cv::Size size) {
  cv::Mat img(size, CV_32FC1, cv::Scalar(1.0f));
  for (const auto& p : pts) cv::circle(img, cv::Point(cvRound(p.x * 4), cvRound(p.y * 4)), 6, cv::Scalar(0.0f), -1,
                                       cv::LINE_8, 2);
  return img;
}
}  // namespace

// A rotated square lattice: alignment near 0 deg, spacing CV near 0.
TEST(DotMetrics, SquareLatticeIsAligned) {
  std::vector<cv::Point2f> pts;
  const float a = 0.4f, d = 6.0f;
  for (int j = -60; j < 60; ++j)
    for (int i = -60; i < 60; ++i) {
      const float x = 150 + d * (i * std::cos(a) - j * std::sin(a)), y = 150 + d * (i * std::sin(a) + j * std::cos(a));
      if (x > 3 && y > 3 && x < 297 && y < 297) pts.emplace_back(x, y);
    }
  const auto st = measureDots(drawDots(pts, {300, 300}), d);
  EXPECT_GT(st.measured, 1500u);
  EXPECT_LT(st.medianDeviationDeg, 3.0);
  EXPECT_LT(st.spacingCv, 0.06);
}

// Uniform random points with a minimum distance (a blue-noise stand-in): far from aligned.
TEST(DotMetrics, BlueNoiseIsNotAligned) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(3.0f, 297.0f);
  std::vector<cv::Point2f> pts;
  for (int tries = 0; tries < 200000 && pts.size() < 2300; ++tries) {
    cv::Point2f p(u(rng), u(rng));
    bool ok = true;
    for (const auto& q : pts)
      if (cv::norm(p - q) < 5.2) { ok = false; break; }
    if (ok) pts.push_back(p);
  }
  const auto st = measureDots(drawDots(pts, {300, 300}), 6.0);
  EXPECT_GT(st.measured, 500u);
  EXPECT_GT(st.medianDeviationDeg, 15.0);
}

TEST(BlurredPsnr, IdenticalIsHighAndNoiseIsLower) {
  cv::Mat a(64, 64, CV_32FC1, cv::Scalar(0.5f)), b = a.clone();
  EXPECT_GT(hedcut::metrics::blurredPsnr(a, b, 4.0), 100.0);
  cv::randu(b, 0.0f, 1.0f);
  const double p = hedcut::metrics::blurredPsnr(a, b, 4.0);
  EXPECT_LT(p, 60.0);
  EXPECT_GT(p, 15.0);
}

namespace {
// A smooth random texture, 8-bit gray.
cv::Mat texture(cv::Size size, unsigned seed) {
  cv::Mat n(size, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(n, n, cv::Size(0, 0), 3.0);
  cv::normalize(n, n, 20, 235, cv::NORM_MINMAX);
  cv::Mat g;
  n.convertTo(g, CV_8U);
  return g;
}
}  // namespace

// The coherence yardstick: an output that moves with the input scores like the input
// (near zero), one that changes on its own scores higher, and a scene cut is skipped and
// counted instead of measured.
TEST(WarpError, FollowsContentSkipsCutsAndReportsTheInputsOwnError) {
  using hedcut::metrics::WarpError;
  for (auto flow : {hedcut::motion::FlowMethod::DisMedium, hedcut::motion::FlowMethod::Farneback}) {
    const cv::Mat big = texture({260, 200}, 3);
    const cv::Mat a = big(cv::Rect(20, 20, 200, 150)).clone(), b = big(cv::Rect(22, 21, 200, 150)).clone();
    cv::Mat fa, fb, noisy;
    a.convertTo(fa, CV_32F, 1.0 / 255.0);
    b.convertTo(fb, CV_32F, 1.0 / 255.0);
    noisy = fb.clone();
    cv::RNG rng(5);
    cv::Mat n(noisy.size(), CV_32FC1);
    rng.fill(n, cv::RNG::UNIFORM, -0.2, 0.2);
    noisy += n;
    WarpError e(flow, 2);
    EXPECT_TRUE(e.add(a, b, std::vector<cv::Mat>{fa, fa}, std::vector<cv::Mat>{fb, noisy}));
    EXPECT_LT(e.inputMean().maeRaw, 0.02);
    EXPECT_LT(e.mean(0).maeRaw, 0.02);                  // moved with the content
    EXPECT_GT(e.mean(1).maeRaw, 3 * e.mean(0).maeRaw);  // changed on its own
    EXPECT_GT(e.mean(1).mseRaw, e.mean(0).mseRaw);
    EXPECT_LT(e.mean(1).maeBlurred, e.mean(1).maeRaw);  // the noise blurs away
    cv::Mat other = texture({200, 150}, 99) / 5;  // another, dark scene: the histograms differ
    EXPECT_FALSE(e.add(b, other, std::vector<cv::Mat>{fb, fb}, std::vector<cv::Mat>{fb, fb}));
    EXPECT_EQ(e.sceneCuts(), 1);
    EXPECT_EQ(e.pairs(), 1);
    const cv::Mat plot = hedcut::metrics::plotWarpCurves(e, {"a", "b"});
    EXPECT_EQ(plot.type(), CV_8UC3);
    EXPECT_GT(plot.total(), 0u);
  }
}

// The resampling floor: a sharp (binary) output that moves exactly with the content is
// still charged by the yardstick's bilinear warp where the move is sub-pixel, and the
// floor says how much; a smooth output, or a whole-pixel move, has almost none.
TEST(WarpError, ReportsTheResamplingFloorOfSharpOutputs) {
  using hedcut::metrics::WarpError;
  const cv::Mat big = texture({260, 200}, 7);
  auto shifted = [&](double dx, double dy) {
    cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, -20 - dx, 0, 1, -20 - dy), out;
    cv::warpAffine(big, out, m, {200, 150}, cv::INTER_CUBIC, cv::BORDER_REFLECT);
    return out;
  };
  auto sharp = [](const cv::Mat& g) {
    cv::Mat f;
    cv::threshold(g, f, 128, 1.0, cv::THRESH_BINARY);
    f.convertTo(f, CV_32F);
    return f;
  };
  auto smooth = [](const cv::Mat& g) {
    cv::Mat f;
    g.convertTo(f, CV_32F, 1.0 / 255.0);
    return f;
  };
  for (auto [dx, dy] : {std::pair{0.5, 0.25}, std::pair{2.0, 1.0}}) {
    const cv::Mat a = shifted(0, 0), b = shifted(dx, dy);
    WarpError e(hedcut::motion::FlowMethod::DisMedium, 2);
    ASSERT_TRUE(e.add(a, b, std::vector<cv::Mat>{sharp(a), smooth(a)}, std::vector<cv::Mat>{sharp(b), smooth(b)}));
    const auto s = e.mean(0), m = e.mean(1);
    EXPECT_LE(s.floorMaeRaw, s.maeRaw * 1.5 + 1e-3);  // a floor, not above the error itself
    EXPECT_LT(m.floorMaeRaw, 0.005);                   // smooth outputs resample well
    if (dx == 0.5) {
      EXPECT_GT(s.floorMaeRaw, 0.01);
      EXPECT_GT(s.floorMaeRaw, 4 * m.floorMaeRaw);
    } else {
      EXPECT_LT(s.floorMaeRaw, 0.01);  // whole pixels: both interpolations copy
    }
  }
}

// Singular points of a line field: none in a uniform or a gently turning field; one
// where the tangent turns by half a turn around a point (index 1/2, a fork of the flow
// lines), found within a pixel of it; and the sign of the tangent does not matter.
TEST(FieldSingularities, FindsHalfTurnsAndNothingElse) {
  cv::Mat uniform(40, 50, CV_32FC2, cv::Scalar(0.6f, 0.8f));
  EXPECT_TRUE(hedcut::metrics::fieldSingularities(uniform).empty());
  cv::Mat turning(40, 50, CV_32FC2), fork(40, 50, CV_32FC2);
  const double cx = 20.5, cy = 15.5;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 50; ++x) {
      const double a = 0.05 * x + 0.02 * y;
      turning.at<cv::Vec2f>(y, x) = {static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a))};
      const double phi = 0.5 * std::atan2(y - cy, x - cx);
      const float sign = (x + y) % 2 ? 1.0f : -1.0f;  // tangents' signs are free
      fork.at<cv::Vec2f>(y, x) = {sign * static_cast<float>(std::cos(phi)), sign * static_cast<float>(std::sin(phi))};
    }
  EXPECT_TRUE(hedcut::metrics::fieldSingularities(turning).empty());
  const auto s = hedcut::metrics::fieldSingularities(fork);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(s[0].x, cx, 1.0);
  EXPECT_NEAR(s[0].y, cy, 1.0);
}

// dotsNear keeps only the measured dots within the radius, and its figures are theirs.
TEST(FieldSingularities, DotsNearKeepsTheDotsWithinTheRadius) {
  hedcut::metrics::DotStats all;
  all.samples = {{10, 10, 2.0, 6.0}, {12, 10, 4.0, 5.0}, {40, 40, 30.0, 9.0}};
  const auto near = hedcut::metrics::dotsNear(all, {{11, 11}}, 5.0);
  EXPECT_EQ(near.measured, 2u);
  EXPECT_NEAR(near.spacingMean, 5.5, 1e-9);
  EXPECT_NEAR(near.spacingCv, 0.5 / 5.5, 1e-9);
  EXPECT_LE(near.medianDeviationDeg, 4.0);
  EXPECT_EQ(hedcut::metrics::dotsNear(all, {}, 5.0).measured, 0u);
}

// The occlusion test: a source past the previous frame's edge is invalid, unless the warm
// start asked for a reach past it (its grid is carried on that far); inside the frame
// the reach changes nothing.
TEST(ConsistencyMask, SourcesPastTheEdgeCountOnlyWithinTheReach) {
  const cv::Size size(40, 30);
  const cv::Mat backward(size, CV_32FC2, cv::Scalar(-1.5f, 0.0f)), forward(size, CV_32FC2, cv::Scalar(1.5f, 0.0f));
  const cv::Mat strict = hedcut::motion::consistencyMask(backward, forward);
  const cv::Mat one = hedcut::motion::consistencyMask(backward, forward, 1.0f);
  const cv::Mat two = hedcut::motion::consistencyMask(backward, forward, 2.0f);
  for (int y = 0; y < size.height; ++y) {
    EXPECT_EQ(strict.at<float>(y, 0), 0.0f);  // its source at x = -1.5
    EXPECT_EQ(strict.at<float>(y, 1), 0.0f);  // at -0.5
    EXPECT_EQ(one.at<float>(y, 0), 0.0f);
    EXPECT_EQ(one.at<float>(y, 1), 1.0f);
    EXPECT_EQ(two.at<float>(y, 0), 1.0f);
    for (int x = 2; x < size.width; ++x) EXPECT_EQ(strict.at<float>(y, x), 1.0f);
  }
  // An inconsistent pair stays invalid however far the reach.
  const cv::Mat wrong(size, CV_32FC2, cv::Scalar(-1.5f, 3.0f));
  EXPECT_EQ(cv::countNonZero(hedcut::motion::consistencyMask(wrong, forward, 2.0f)), 0);
}

// The forward flow inverted from a backward one is the map's own inverse where the map is
// one to one: a turn with a shift, checked against the map's forward flow.
TEST(InvertFlow, InvertsAnAffineMap) {
  const cv::Size size(64, 48);
  cv::Matx23d m(cv::getRotationMatrix2D(cv::Point2f(30, 20), 1.5, 1.0));
  m(0, 2) += 2.5;
  m(1, 2) -= 1.5;
  const cv::Mat backward = hedcut::motion::affineBackwardFlow(m, size);
  cv::Mat forward(size, CV_32FC2);  // y -> m y - y
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      forward.at<cv::Vec2f>(y, x) = {static_cast<float>(m(0, 0) * x + m(0, 1) * y + m(0, 2) - x),
                                     static_cast<float>(m(1, 0) * x + m(1, 1) * y + m(1, 2) - y)};
  // The start, -B taken at the wrong pixel, is off by the map's change over the motion.
  EXPECT_GT(hedcut::motion::meanEndPointError(-backward, forward, 4), 0.05);
  EXPECT_LT(hedcut::motion::meanEndPointError(hedcut::motion::invertFlow(backward, 3), forward, 4), 1e-3);
  // With its inverse the map passes the consistency test everywhere its sources lie inside.
  const cv::Mat valid = hedcut::motion::consistencyMask(backward, hedcut::motion::invertFlow(backward, 3));
  EXPECT_EQ(cv::countNonZero(valid(cv::Rect(8, 8, size.width - 16, size.height - 16))), (size.width - 16) * (size.height - 16));
}

// invertFlow's and consistencyMask's own bilinear lookups read what cv::remap (linear,
// the edge replicated) reads, to its weights' 1/32 px, also where a source lies past the
// frame's edge (a flow pointing 5 px out on the left).
TEST(InvertFlow, LooksUpAsRemapDoes) {
  const cv::Size size(41, 23);
  cv::Mat backward(size, CV_32FC2);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      backward.at<cv::Vec2f>(y, x) = {-5.0f + 0.07f * static_cast<float>(x) + 0.3f * std::sin(0.4f * static_cast<float>(y)),
                                      1.5f * std::cos(0.3f * static_cast<float>(x)) - 0.05f * static_cast<float>(y)};
  const cv::Mat once = hedcut::motion::invertFlow(backward, 1);
  const cv::Mat byRemap = -hedcut::motion::warpBackward(backward, -backward, cv::INTER_LINEAR);
  double worst = 0.0;
  const cv::Mat diff = cv::abs(once - byRemap);
  cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
  EXPECT_LT(worst, 0.02);
  EXPECT_LT(hedcut::motion::meanEndPointError(once, byRemap, 0), 0.005);
  EXPECT_GT(hedcut::motion::meanEndPointError(once, -backward, 0), 0.05);  // the lookup moved
}

// Where two pixels of the current frame take their picture from the same place of the
// previous one (the right half slid 6 px over the left's edge), the inverse can serve
// only one of them: the other fails the test, as it would against a forward flow.
TEST(InvertFlow, ACollisionFailsTheTest) {
  const cv::Size size(60, 20);
  cv::Mat backward(size, CV_32FC2, cv::Scalar(0.0f, 0.0f));
  backward(cv::Rect(30, 0, 30, size.height)).setTo(cv::Scalar(-6.0f, 0.0f));
  const cv::Mat valid = hedcut::motion::consistencyMask(backward, hedcut::motion::invertFlow(backward, 3));
  for (int y = 0; y < size.height; ++y) {
    int invalid = 0;
    for (int x = 0; x < size.width; ++x) invalid += valid.at<float>(y, x) == 0.0f;
    // x 24..29 (static) and 30..35 (moved) both map onto 24..29 of the previous frame.
    EXPECT_GE(invalid, 5) << "row " << y;
    EXPECT_LE(invalid, 8) << "row " << y;
    for (int x = 0; x < 22; ++x) EXPECT_EQ(valid.at<float>(y, x), 1.0f);
    for (int x = 38; x < size.width; ++x) EXPECT_EQ(valid.at<float>(y, x), 1.0f);
  }
}

namespace {
// Discs of radius s at `centres`, antialiased by their covered area (16 x 16 samples a
// pixel), ink dark on white: the sub-pixel position lives in the rim, as in hedcut's render.
cv::Mat areaDiscs(const std::vector<cv::Point2d>& centres, const std::vector<double>& radii, cv::Size size) {
  cv::Mat img(size, CV_32FC1, cv::Scalar(1.0f));
  for (size_t i = 0; i < centres.size(); ++i) {
    const cv::Point2d c = centres[i];
    const double s = radii[i];
    for (int y = static_cast<int>(c.y - s) - 1; y <= static_cast<int>(c.y + s) + 1; ++y)
      for (int x = static_cast<int>(c.x - s) - 1; x <= static_cast<int>(c.x + s) + 1; ++x) {
        if (x < 0 || y < 0 || x >= size.width || y >= size.height) continue;
        int in = 0;
        for (int v = 0; v < 16; ++v)
          for (int u = 0; u < 16; ++u) {
            const double px = x - 0.5 + (u + 0.5) / 16.0, py = y - 0.5 + (v + 0.5) / 16.0;
            in += (px - c.x) * (px - c.x) + (py - c.y) * (py - c.y) <= s * s;
          }
        img.at<float>(y, x) -= static_cast<float>(in) / 256.0f;
      }
  }
  return img;
}
cv::Point2d apply(const cv::Matx23d& m, cv::Point2d p) {
  return {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
}
}  // namespace

// Dots that move exactly with a known map (a turn and a sub-pixel shift) are found where
// the map took them, with their ink; measured against a wrong map they are not, and a
// dot that jumps or loses ink shows in the top percentiles, not in the median.
TEST(DotMotion, DotsCarriedByTheMapStayPutAndOutliersShowInTheTail) {
  const double d = 6.0, s = 1.8;
  const cv::Size size(160, 120);
  std::vector<cv::Point2d> a;
  for (int j = -20; j < 20; ++j)
    for (int i = -20; i < 20; ++i) {
      const cv::Point2d p(80 + d * (i * std::cos(0.3) - j * std::sin(0.3)), 60 + d * (i * std::sin(0.3) + j * std::cos(0.3)));
      if (p.x > 4 && p.y > 4 && p.x < size.width - 5 && p.y < size.height - 5) a.push_back(p);
    }
  const double th = 2.0 * CV_PI / 180.0;
  const cv::Matx23d map(std::cos(th), -std::sin(th), 0.37 + 80 * (1 - std::cos(th)) + 60 * std::sin(th), std::sin(th),
                        std::cos(th), -0.21 + 60 * (1 - std::cos(th)) - 80 * std::sin(th));
  std::vector<cv::Point2d> b;
  for (const auto& p : a) b.push_back(apply(map, p));
  const std::vector<double> radii(a.size(), s);
  const cv::Mat prev = areaDiscs(a, radii, size), cur = areaDiscs(b, radii, size);

  const auto found = hedcut::metrics::findTrackedDots(prev, d);
  ASSERT_GT(found.size(), a.size() * 9 / 10);

  hedcut::metrics::DotMotionMeter exact(d);
  exact.add(prev, cur, map);
  const auto r = exact.result();
  EXPECT_GT(r.tracked, a.size() * 8 / 10);
  EXPECT_LT(r.lostShare, 0.05);
  EXPECT_LT(r.residualPx.p50, 0.03);
  EXPECT_LT(r.residualPx.p99, 0.1);
  EXPECT_LT(r.inkChange.p50, 0.01);
  EXPECT_LT(r.maeBlurred, 0.002);

  // The identity instead of the map: every dot is off by the shift and the turn.
  hedcut::metrics::DotMotionMeter wrong(d);
  wrong.add(prev, cur, cv::Matx23d(1, 0, 0, 0, 1, 0));
  const auto w = wrong.result();
  EXPECT_GT(w.residualPx.p50, 0.25);
  EXPECT_GT(w.maeBlurred, 3.0 * r.maeBlurred);

  // One dot in twenty jumps by 0.8 px and one in twenty loses a third of its radius.
  std::vector<cv::Point2d> c = b;
  std::vector<double> rc = radii;
  for (size_t i = 0; i < c.size(); i += 20) c[i].x += 0.8;
  for (size_t i = 10; i < rc.size(); i += 20) rc[i] = s * 2.0 / 3.0;
  hedcut::metrics::DotMotionMeter pops(d);
  pops.add(prev, areaDiscs(c, rc, size), map);
  const auto p = pops.result();
  EXPECT_LT(p.residualPx.p50, 0.03);
  EXPECT_GT(p.residualPx.p99, 0.5);
  EXPECT_LT(p.inkChange.p50, 0.01);
  EXPECT_GT(p.inkChange.p99, 0.4);
}

// The exact flow of an affine motion and the end-point error that judges a flow by it:
// a shift's flow is minus the shift everywhere, a turn's is zero at its centre and grows
// with the distance from it, and a flow off by (3, 4) everywhere is off by 5.
TEST(FlowError, AffineFlowAndEndPointError) {
  const cv::Size size(40, 30);
  const cv::Mat shift = hedcut::motion::affineBackwardFlow(cv::Matx23d(1, 0, 2.5, 0, 1, -1.5), size);
  EXPECT_FLOAT_EQ(shift.at<cv::Vec2f>(7, 11)[0], -2.5f);
  EXPECT_FLOAT_EQ(shift.at<cv::Vec2f>(7, 11)[1], 1.5f);
  const cv::Mat r = cv::getRotationMatrix2D(cv::Point2f(20, 15), 10.0, 1.0);
  const cv::Mat turn = hedcut::motion::affineBackwardFlow(cv::Matx23d(r), size);
  EXPECT_NEAR(cv::norm(turn.at<cv::Vec2f>(15, 20)), 0.0, 1e-4);
  // A turn by 10 degrees moves a point 10 px from the centre by 2 * 10 * sin(5 deg).
  EXPECT_NEAR(cv::norm(turn.at<cv::Vec2f>(15, 30)), 20.0 * std::sin(5.0 * CV_PI / 180.0), 1e-4);
  EXPECT_DOUBLE_EQ(hedcut::motion::meanEndPointError(turn, turn, 0), 0.0);
  const cv::Mat off = shift + cv::Scalar(3.0, 4.0);
  EXPECT_NEAR(hedcut::motion::meanEndPointError(off, shift, 2), 5.0, 1e-6);
}

// The yardstick's flows of another family (DeepFlow, TV-L1) recover a known sub-pixel
// shift of a textured frame; the module that holds them is SKIP where it was not built.
TEST(ContribFlow, RecoversAShift) {
  std::string why;
  if (!hedcut::motion::contribFlowAvailable(&why)) GTEST_SKIP() << why;
  cv::Mat a(96, 128, CV_8UC1), b;
  cv::RNG rng(5);
  rng.fill(a, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(a, a, cv::Size(0, 0), 2.0);
  cv::normalize(a, a, 0, 255, cv::NORM_MINMAX);
  // b(x) = a(x - s): the flow from a to b is +s everywhere.
  const cv::Matx23d shift(1, 0, 1.4, 0, 1, -0.6);
  cv::warpAffine(a, b, shift, a.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  for (auto method : {hedcut::motion::FlowMethod::DeepFlow, hedcut::motion::FlowMethod::TvL1}) {
    hedcut::motion::MotionEstimator est(1.0, method);
    const hedcut::motion::MotionEstimate m = est.estimate(a, b);
    const cv::Mat expected(a.size(), CV_32FC2, cv::Scalar(1.4f, -0.6f));
    EXPECT_LT(hedcut::motion::meanEndPointError(m.forward, expected, 12), 0.15) << static_cast<int>(method);
    EXPECT_LT(hedcut::motion::meanEndPointError(m.backward, -expected, 12), 0.15) << static_cast<int>(method);
  }
}
