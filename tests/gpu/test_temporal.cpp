#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gpu_test.h"
#include "metrics/quality.h"
#include "metrics/temporal_metrics.h"
#include "pipeline/pipeline.h"
#include "motion/motion.h"

using namespace hedcut;

namespace {

// Frames of a window panned over chelsea by (2, 1) px a frame: content moves by (-2, -1).
std::vector<cv::Mat> pannedFrames(int count) {
  const cv::Mat src = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR);
  std::vector<cv::Mat> frames;
  for (int k = 0; k < count; ++k) frames.push_back(src(cv::Rect(100 + 2 * k, 60 + k, 200, 150)).clone());
  return frames;
}

// Renders the frames warm (or cold) with pure stippling.
std::vector<cv::Mat> render(const std::vector<cv::Mat>& frames, bool warm) {
  Pipeline p(PipelineParams{.sMax = 100.0f, .drawLines = false});
  motion::MotionEstimator flow;
  std::vector<cv::Mat> out;
  cv::Mat prevGray;
  for (const cv::Mat& f : frames) {
    cv::Mat gray;
    cv::cvtColor(f, gray, cv::COLOR_BGR2GRAY);
    if (warm && !prevGray.empty()) {
      const auto m = flow.estimate(prevGray, gray);
      Pipeline::Motion motion{m.backward, m.valid};
      out.push_back(p.runFrame(f, &motion));
    } else {
      p.dropPrevious();
      out.push_back(p.runFrame(f, nullptr));
    }
    prevGray = gray;
  }
  return out;
}

// Of the dots of frame t-1 away from the border, the share found in frame t within
// 1 px of where the content moved them.
double dotsFollowingContent(const cv::Mat& prev, const cv::Mat& cur, cv::Point2d shift) {
  const auto a = metrics::detectDots(prev, 6.0), b = metrics::detectDots(cur, 6.0);
  int total = 0, found = 0;
  for (const auto& p : a) {
    const cv::Point2d q = p + shift;
    if (q.x < 12 || q.y < 12 || q.x > prev.cols - 12 || q.y > prev.rows - 12) continue;
    ++total;
    double best = 1e9;
    for (const auto& r : b) best = std::min(best, cv::norm(r - q));
    if (best <= 1.0) ++found;
  }
  return total ? double(found) / total : 0.0;
}

}  // namespace

// With warm starts the dots of frame t are those of frame t-1 shifted with the content;
// cold starts re-synthesise them and they jump.
TEST(GpuTemporal, WarmDotsMoveWithTheContent) {
  const auto frames = pannedFrames(6);
  const auto warm = render(frames, true), cold = render(frames, false);
  double warmShare = 0, coldShare = 0;
  for (size_t t = 1; t < frames.size(); ++t) {
    warmShare += dotsFollowingContent(warm[t - 1], warm[t], {-2, -1});
    coldShare += dotsFollowingContent(cold[t - 1], cold[t], {-2, -1});
  }
  warmShare /= double(frames.size() - 1);
  coldShare /= double(frames.size() - 1);
  std::printf("[ temporal ] dots found where the content moved them: warm %.3f, cold %.3f\n", warmShare, coldShare);
  EXPECT_GE(warmShare, 0.85);
  EXPECT_LT(coldShare, 0.6);
}

// E_warp (Lai et al. 2018) with warm starts is at most a third of that with cold starts.
TEST(GpuTemporal, WarpErrorWarmIsAThirdOfCold) {
  const auto frames = pannedFrames(8);
  const auto warm = render(frames, true), cold = render(frames, false);
  metrics::WarpError ew, ec;
  for (size_t t = 1; t < frames.size(); ++t) {
    cv::Mat g0, g1;
    cv::cvtColor(frames[t - 1], g0, cv::COLOR_BGR2GRAY);
    cv::cvtColor(frames[t], g1, cv::COLOR_BGR2GRAY);
    ew.add(g0, g1, warm[t - 1], warm[t]);
    ec.add(g0, g1, cold[t - 1], cold[t]);
  }
  std::printf("[ temporal ] E_warp raw: warm %.5f, cold %.5f (ratio %.3f); blurred: warm %.6f, cold %.6f\n", ew.raw(),
              ec.raw(), ew.raw() / ec.raw(), ew.blurred(), ec.blurred());
  EXPECT_LE(ew.raw(), ec.raw() / 3.0);
}

namespace {

// Median angle in degrees between two tangent fields (sign-free), over pixels where
// both are set.
double medianAngleDeg(const cv::Mat& a, const cv::Mat& b) {
  std::vector<double> d;
  for (int y = 0; y < a.rows; ++y)
    for (int x = 0; x < a.cols; ++x) {
      const cv::Vec4f u = a.at<cv::Vec4f>(y, x), v = b.at<cv::Vec4f>(y, x);
      const double nu = std::hypot(u[0], u[1]), nv = std::hypot(v[0], v[1]);
      if (nu < 0.5 || nv < 0.5) continue;
      const double c = std::min(1.0, std::abs(u[0] * v[0] + u[1] * v[1]) / (nu * nv));
      d.push_back(std::acos(c) * 180.0 / CV_PI);
    }
  if (d.empty()) return 90.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

// The ETF of a warm frame starts from the previous frame's smoothed flow (etf_warm.comp):
// on a still scene one warm iteration lands near the three-iteration field, nearer than
// one iteration from scratch does; a wrong warp or sign alignment (tangents cancelling)
// would not.
TEST(GpuTemporal, WarmEtfContinuesThePreviousFlow) {
  const cv::Mat frame = pannedFrames(1)[0];
  // Every block computed: the same frame again would carry the cold ETF (GpuCarry).
  PipelineParams params;
  params.carryTolerance = 0.0f;
  Pipeline p(params);
  p.runFrame(frame, nullptr);  // cold: 3 iterations, kept
  const cv::Mat converged = p.download(Stage::Etf);
  const Pipeline::Motion still{cv::Mat(frame.size(), CV_32FC2, cv::Scalar(0, 0)),
                               cv::Mat(frame.size(), CV_32FC1, cv::Scalar(1))};
  p.runFrame(frame, &still);  // warm: 1 iteration from the blend
  const cv::Mat warm = p.download(Stage::Etf);
  Pipeline scratch(PipelineParams{.etf = {.iterations = 1}});
  scratch.run(frame);
  const cv::Mat once = scratch.download(Stage::Etf);
  const double warmErr = medianAngleDeg(warm, converged), onceErr = medianAngleDeg(once, converged);
  std::printf("[ temporal ] ETF median angle to 3 iterations: warm start + 1: %.2f deg, 1 from scratch: %.2f deg\n",
              warmErr, onceErr);
  EXPECT_LT(warmErr, 0.6 * onceErr);
  EXPECT_LT(warmErr, 3.0);
  // The blend is the ETF's own weight (PipelineParams::etfBlend), not the field's: at 0 the
  // warm frame's one iteration starts from this frame's gradients alone, as from scratch.
  PipelineParams unblended = params;
  unblended.etfBlend = 0.0f;
  Pipeline q(unblended);
  q.runFrame(frame, nullptr);
  q.runFrame(frame, &still);
  const double unblendedErr = medianAngleDeg(q.download(Stage::Etf), converged);
  std::printf("[ temporal ] ETF median angle to 3 iterations, --etf-blend 0: %.2f deg\n", unblendedErr);
  EXPECT_GT(unblendedErr, 0.8 * onceErr);
}

namespace {

// A straight grid at `angle`, as phases, whose content sits at `origin` (stripe_common.glsl:
// x0 counts along the normal, x1 along the tangent).
cv::Mat linearPhases(int w, int h, float angle, glm::vec2 origin, float d) {
  const glm::vec2 t = test::tangentAt(angle), n = test::normalOf(t);
  cv::Mat g(h, w, CV_32FC4);
  auto fold = [d](float x) { return x - d * std::floor(x / d); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec2 q = glm::vec2(x, y) - origin;
      const float x0 = fold(glm::dot(q, n)), x1 = fold(glm::dot(q, t));
      g.at<cv::Vec4f>(y, x) = {std::min(x0, d - x0), std::min(x1, d - x1), x0, x1};
    }
  return g;
}

float wrapHalf(float v, float d) { return v - d * std::floor(v / d + 0.5f); }

}  // namespace

// The warm start warps the grid's phases (warm_merge.comp): on a straight grid moved by a
// sub-pixel flow, the warped phases equal the moved grid's to 1e-3 px everywhere (the
// period's wrap included), with the field's
// tangent sign flipped on every other column (the structure tensor leaves it open, so the
// phases there count the other way and must be turned before they are blended).
TEST(GpuTemporal, PhasesWarpExactly) {
  const int w = 96, h = 80;
  const float d = 6.0f, angle = 0.6f;
  Pipeline p(PipelineParams{});
  p.resize(w, h);
  cv::Mat field(h, w, CV_32FC2), tensor(h, w, CV_32FC4);
  const glm::vec2 t = test::tangentAt(angle);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec2 f = x % 2 ? -t : t;
      field.at<cv::Vec2f>(y, x) = {f.x, f.y};
      tensor.at<cv::Vec4f>(y, x) = {t.x * t.x, t.x * t.y, t.y * t.y, 0.0f};
    }
  cv::Mat prev = linearPhases(w, h, angle, {0.0f, 0.0f}, d);
  for (int y = 0; y < h; ++y)  // the phases of the flipped columns count the other way
    for (int x = 1; x < w; x += 2) {
      cv::Vec4f& g = prev.at<cv::Vec4f>(y, x);
      g[2] = std::fmod(d - g[2], d);
      g[3] = std::fmod(d - g[3], d);
    }
  p.setStage(Stage::Field, field);
  p.setStage(Stage::Tensor, tensor);
  p.setStage(Stage::GridPhase, prev);
  p.keepForNextFrame();
  const glm::vec2 move(1.3f, -0.6f);  // content moves by this: p came from p - move
  p.uploadMotion({cv::Mat(h, w, CV_32FC2, cv::Scalar(-move.x, -move.y)), cv::Mat(h, w, CV_32FC1, cv::Scalar(1.0f))});
  p.warmStartPass();
  const cv::Mat got = p.download(Stage::GridPhase), newField = p.download(Stage::Field);
  const cv::Mat want = linearPhases(w, h, angle, move, d);
  // Inside, and along the edges the content entered from (x < 2, y > h - 2): there the
  // source lies past the previous frame's edge and the phases are carried on from it.
  double worst = 0, worstEdge = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool entered = x < 2 || y > h - 2;
      if (!entered && (x < 4 || y < 4 || x >= w - 4 || y >= h - 4)) continue;
      const cv::Vec4f a = got.at<cv::Vec4f>(y, x), b = want.at<cv::Vec4f>(y, x);
      const float s = glm::dot(test::vec2At(newField, y, x), t) < 0 ? -1.0f : 1.0f;  // the phase counts along this pixel's field
      for (int k : {2, 3}) {
        // Across the period's wrap too: the taps are unwrapped before they are blended.
        const double e = std::abs(wrapHalf(s * a[k] - b[k], d));
        (entered ? worstEdge : worst) = std::max(entered ? worstEdge : worst, e);
      }
    }
  std::printf("[ temporal ] warped phases: worst error %.5f px inside, %.5f px where the content entered\n", worst,
              worstEdge);
  EXPECT_LT(worst, 1e-3);
  EXPECT_LT(worstEdge, 1e-3);
}

// Warm frames keep the warped grid where the warp did not spoil it (refine_flags.comp):
// on a still scene with valid zero flow nothing is refined and the grid stays bit for
// bit; with the slow refresh on, only its share of blocks is, and the rest stays.
TEST(GpuTemporal, StillSceneKeepsItsGrid) {
  const cv::Mat frame = pannedFrames(1)[0];
  const Pipeline::Motion still{cv::Mat(frame.size(), CV_32FC2, cv::Scalar(0, 0)),
                               cv::Mat(frame.size(), CV_32FC1, cv::Scalar(1))};
  for (int period : {0, 16}) {
    Pipeline p(PipelineParams{.refreshPeriod = period});
    p.runFrame(frame, nullptr);
    const cv::Mat before = p.download(Stage::GridPhase);
    p.runFrame(frame, &still);
    const cv::Mat after = p.download(Stage::GridPhase), dist = p.download(Stage::Refine);
    int changedKept = 0, kept = 0;
    for (int y = 0; y < before.rows; ++y)
      for (int x = 0; x < before.cols; ++x) {
        if (dist.at<float>(y / 4, x / 4) <= 1.0f) continue;  // refined or its margin
        ++kept;
        if (before.at<cv::Vec4f>(y, x) != after.at<cv::Vec4f>(y, x)) ++changedKept;
      }
    std::printf("[ temporal ] still scene, refresh period %d: refined %.3f of the blocks, %d of %d kept pixels changed\n",
                period, p.refineShares().flagged, changedKept, kept);
    EXPECT_EQ(changedKept, 0);
    if (period == 0) EXPECT_EQ(p.refineShares().flagged, 0.0);
    else EXPECT_NEAR(p.refineShares().flagged, 1.0 / period, 0.03);
    EXPECT_GT(kept, static_cast<int>(frame.total() / 2));
  }
}

// A strip whose source lies past the previous frame's edge takes the grid continued
// there and is refined (damped, as a rise is): with the content moving right by 1.5 px,
// every block of the first column is flagged, and nothing else is at the edges the
// content left.
TEST(GpuTemporal, StripPastTheEdgeIsRefined) {
  const cv::Mat frame = pannedFrames(1)[0];
  const Pipeline::Motion move{cv::Mat(frame.size(), CV_32FC2, cv::Scalar(-1.5, 0)),
                              cv::Mat(frame.size(), CV_32FC1, cv::Scalar(1))};
  Pipeline p(PipelineParams{.refineThreshold = 10.0f, .refreshPeriod = 0});
  p.runFrame(frame, nullptr);
  p.runFrame(frame, &move);
  const cv::Mat dist = p.download(Stage::Refine);
  int firstFlagged = 0, lastFlagged = 0;
  for (int by = 0; by < dist.rows; ++by) {
    firstFlagged += dist.at<float>(by, 0) < 0.5f;
    lastFlagged += dist.at<float>(by, dist.cols - 1) < 0.5f;
  }
  std::printf("[ temporal ] content moved 1.5 px right: %d of %d blocks of the first column refined, %d of the last\n",
              firstFlagged, dist.rows, lastFlagged);
  EXPECT_EQ(firstFlagged, dist.rows);
  EXPECT_EQ(lastFlagged, 0);
}

// Dots and hatching switch with hysteresis on warm frames (render.comp): where the
// previous frame hatched, a tone whose dot radius is just under s_max still hatches; a
// cold frame draws dots there.
TEST(GpuTemporal, StyleSwitchHasHysteresis) {
  const int w = 64, h = 64;
  const float d = 6.0f, s = 2.95f;  // just under s_max = 3
  const float bMid = 1.0f - 3.14159265f * s * s / (d * d), bDark = 0.1f;
  // A straight grid, no lines, flat tone b.
  const auto scene = [&](Pipeline& pl, float b) {
    pl.resize(w, h);
    pl.setStage(Stage::Field, test::constantField(w, h, 0.3f));
    pl.setStage(Stage::GridPhase, linearPhases(w, h, 0.3f, {0.4f, 0.2f}, d));
    pl.setStage(Stage::Lines, cv::Mat(h, w, CV_32FC2, cv::Scalar(1.0f, 0.0f)));
    pl.setStage(Stage::Tone, cv::Mat(h, w, CV_32FC1, cv::Scalar(b)));
  };
  Pipeline p(PipelineParams{.sMax = 3.0f, .drawLines = false});
  scene(p, bDark);
  p.renderPass();  // hatches everywhere
  p.keepForNextFrame();
  p.uploadMotion({cv::Mat(h, w, CV_32FC2, cv::Scalar(0, 0)), cv::Mat(h, w, CV_32FC1, cv::Scalar(1.0f))});
  p.setStage(Stage::Tone, cv::Mat(h, w, CV_32FC1, cv::Scalar(bMid)));
  p.renderPass(true);
  const cv::Mat warm = p.download(Stage::Output);
  p.renderPass(false);
  const cv::Mat cold = p.download(Stage::Output);
  Pipeline q(PipelineParams{.sMax = 0.0f, .drawLines = false});  // pure hatching
  scene(q, bMid);
  q.renderPass();
  const cv::Mat hatched = q.download(Stage::Output);
  double warmVsHatch = 0, coldVsHatch = 0;
  cv::minMaxLoc(cv::abs(warm - hatched), nullptr, &warmVsHatch);
  cv::minMaxLoc(cv::abs(cold - hatched), nullptr, &coldVsHatch);
  EXPECT_LT(warmVsHatch, 1e-5) << "a hatched region keeps hatching just under s_max";
  EXPECT_GT(coldVsHatch, 0.3) << "a cold frame draws dots there";
}
