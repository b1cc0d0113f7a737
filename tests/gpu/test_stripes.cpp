#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <glm/glm.hpp>

#include "core/grid_math.h"
#include "gpu_test.h"
#include "pipeline/pipeline.h"
#include "io/image_io.h"
#include <opencv2/imgproc.hpp>

using namespace hedcut;

namespace {

// GL's bilinear lookup with mirrored-repeat addressing (as the pipeline sets on its
// stripe textures), at pixel-space position (x, y) (texel centres at i + 0.5), of
// channel ch.
float bilinear(const cv::Mat& m, int ch, float x, float y) {
  const float fx = x - 0.5f, fy = y - 0.5f;
  const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
  const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
  auto at = [&](int xi, int yi) {
    auto mirror = [](int i, int n) {
      i = ((i % (2 * n)) + 2 * n) % (2 * n);
      return i < n ? i : 2 * n - 1 - i;
    };
    xi = mirror(xi, m.cols);
    yi = mirror(yi, m.rows);
    return m.ptr<float>(yi)[xi * m.channels() + ch];
  };
  return (1 - ay) * ((1 - ax) * at(x0, y0) + ax * at(x0 + 1, y0)) + ay * ((1 - ax) * at(x0, y0 + 1) + ax * at(x0 + 1, y0 + 1));
}

// CPU reference of one stripe update (shaders/stripe_*.comp), both window forms.
cv::Mat cpuStripeUpdate(const cv::Mat& grid, const cv::Mat& field, int pattern, int r, float d, StripeWindow window) {
  const int w = grid.cols, h = grid.rows;
  auto dirs = [&](int x, int y, glm::vec2& wDir, glm::vec2& rowDir) {
    const glm::vec2 t = test::vec2At(field, y, x), n = test::normalOf(t);
    wDir = pattern == 0 ? n : t;
    rowDir = pattern == 0 ? t : n;
  };
  cv::Mat rows(h, w, CV_32FC1);
  if (window == StripeWindow::Split)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        glm::vec2 wDir, rowDir;
        dirs(x, y, wDir, rowDir);
        const glm::vec2 c = glm::vec2(x, y) + 0.5f;
        float sum = 0;
        for (int j = -r; j <= r; ++j) {
          const glm::vec2 q = c + static_cast<float>(j) * rowDir;
          sum += bilinear(grid, pattern, q.x, q.y);
        }
        rows.at<float>(y, x) = sum / float(2 * r + 1);
      }
  cv::Mat out = grid.clone();
  std::vector<float> win(static_cast<size_t>(2 * r + 1));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      glm::vec2 wDir, rowDir;
      dirs(x, y, wDir, rowDir);
      for (int k = -r; k <= r; ++k) {
        const glm::vec2 c = glm::vec2(x, y) + 0.5f + static_cast<float>(k) * wDir;
        float v = 0;
        if (window == StripeWindow::Split) {
          v = bilinear(rows, 0, c.x, c.y);
        } else {
          for (int j = -r; j <= r; ++j) {
            const glm::vec2 q = c + static_cast<float>(j) * rowDir;
            v += bilinear(grid, pattern, q.x, q.y);
          }
          v /= float(2 * r + 1);
        }
        win[static_cast<size_t>(k + r)] = v;
      }
      out.at<cv::Vec2f>(y, x)[pattern] = core::analyticMatch(win, d).t;
    }
  return out;
}

// Orientation of the pattern: the major axis of the gradient structure tensor over the
// interior, and its coherence (1 for perfectly parallel stripes).
void stripeOrientation(const cv::Mat& grid, int ch, int margin, double& angle, double& coherence) {
  double jxx = 0, jxy = 0, jyy = 0;
  for (int y = margin; y < grid.rows - margin; ++y)
    for (int x = margin; x < grid.cols - margin; ++x) {
      const float gx = 0.5f * (grid.at<cv::Vec2f>(y, x + 1)[ch] - grid.at<cv::Vec2f>(y, x - 1)[ch]);
      const float gy = 0.5f * (grid.at<cv::Vec2f>(y + 1, x)[ch] - grid.at<cv::Vec2f>(y - 1, x)[ch]);
      jxx += gx * gx; jxy += gx * gy; jyy += gy * gy;
    }
  angle = 0.5 * std::atan2(2 * jxy, jxx - jyy);
  const double root = std::sqrt((jxx - jyy) * (jxx - jyy) + 4 * jxy * jxy);
  coherence = root / (jxx + jyy);
}

// The period of the pattern along `dir`: the period P in [3, 10] whose Fourier component
// along dir is strongest over the interior.
double stripePeriod(const cv::Mat& grid, int ch, glm::vec2 dir, int margin) {
  double mean = 0;
  int n = 0;
  for (int y = margin; y < grid.rows - margin; ++y)
    for (int x = margin; x < grid.cols - margin; ++x) { mean += grid.at<cv::Vec2f>(y, x)[ch]; ++n; }
  mean /= n;
  double bestP = 0, bestMag = -1;
  for (double P = 3.0; P <= 10.0; P += 0.02) {
    double re = 0, im = 0;
    for (int y = margin; y < grid.rows - margin; ++y)
      for (int x = margin; x < grid.cols - margin; ++x) {
        const double ph = 2 * 3.14159265358979 * (dir.x * x + dir.y * y) / P;
        const double v = grid.at<cv::Vec2f>(y, x)[ch] - mean;
        re += v * std::cos(ph); im += v * std::sin(ph);
      }
    const double mag = re * re + im * im;
    if (mag > bestMag) { bestMag = mag; bestP = P; }
  }
  return bestP;
}

double angleBetweenAxes(double a, double b) {
  double d = std::fmod(std::abs(a - b), 3.14159265358979);
  return std::min(d, 3.14159265358979 - d) * 180.0 / 3.14159265358979;
}

}  // namespace

// §5.2 on a constant field from a random start: straight stripes of period d, across the
// flow for t0 and along it for t1.
TEST(GpuStripes, ConstantFieldGivesStraightStripesOfPeriodD) {
  const int w = 160, h = 128;
  const float angle = 0.5f, d = 6.0f;
  for (StripeWindow window : {StripeWindow::Split, StripeWindow::Paper}) {
    Pipeline p(PipelineParams{.spacing = 6, .window = window});
    p.resize(w, h);
    p.setStage(Stage::Field, test::constantField(w, h, angle));
    p.setStage(Stage::Grid, test::randomGrid(w, h, 0.0f, 3.0f, 5));
    p.stripePass(0, 30);
    p.stripePass(1, 30);
    const cv::Mat g = p.download(Stage::Grid);
    const glm::vec2 t = test::tangentAt(angle), n = test::normalOf(t);
    for (int ch : {0, 1}) {
      const glm::vec2 across = ch == 0 ? n : t;  // the direction the values change in
      double ang, coh;
      stripeOrientation(g, ch, 8, ang, coh);
      const double period = stripePeriod(g, ch, across, 8);
      const double off = angleBetweenAxes(ang, std::atan2(across.y, across.x));
      std::printf("[ stripes  ] window %d t%d: gradient axis %.2f deg off, coherence %.3f, period %.2f px\n",
                  int(window), ch, off, coh, period);
      EXPECT_LT(off, 4.0) << "t" << ch << " stripes are not oriented by the field";
      EXPECT_GT(coh, 0.85) << "t" << ch << " stripes are not straight";
      EXPECT_NEAR(period, d, 0.3) << "t" << ch << " stripes do not have period d";
      // The estimators can tell: the random start has no direction and no period.
      if (window == StripeWindow::Split) {
        const cv::Mat start = test::randomGrid(w, h, 0.0f, 3.0f, 5);
        double a0, c0;
        stripeOrientation(start, ch, 8, a0, c0);
        EXPECT_LT(c0, 0.2);
      }
    }
  }
}

// One GPU stripe update equals the CPU reference on a small input, both windows, both
// patterns. Tolerance: the hardware's bilinear weights may be rounded (1/256 steps on
// some GPUs), which moves w by ~1e-3 and, where two subranges nearly tie, can flip the
// choice; so almost every pixel must agree to 2e-3.
TEST(GpuStripes, OneUpdateEqualsCpuReference) {
  const int w = 40, h = 32, r = 6;
  const float d = 6.0f;
  cv::Mat field(h, w, CV_32FC2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float a = 0.3f + 0.02f * x + 0.015f * y;
      field.at<cv::Vec2f>(y, x) = {std::cos(a), std::sin(a)};
    }
  const cv::Mat grid = test::randomGrid(w, h, 0.0f, 3.0f, 9);
  for (StripeWindow window : {StripeWindow::Split, StripeWindow::Paper})
    for (int pattern : {0, 1}) {
      Pipeline p(PipelineParams{.spacing = 6, .radius = r, .window = window});
      p.resize(w, h);
      p.setStage(Stage::Field, field);
      p.setStage(Stage::Grid, grid);
      p.stripePass(pattern, 1);
      const cv::Mat gpu = p.download(Stage::Grid);
      const cv::Mat cpu = cpuStripeUpdate(grid, field, pattern, r, d, window);
      int agree = 0;
      double sumDiff = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const float a = gpu.at<cv::Vec2f>(y, x)[pattern], b = cpu.at<cv::Vec2f>(y, x)[pattern];
          sumDiff += std::abs(a - b);
          if (std::abs(a - b) < 2e-3f) ++agree;
          EXPECT_EQ(gpu.at<cv::Vec2f>(y, x)[1 - pattern], grid.at<cv::Vec2f>(y, x)[1 - pattern]);
        }
      EXPECT_GE(agree, static_cast<int>(0.99 * w * h)) << "window " << int(window) << " pattern " << pattern;
      EXPECT_LT(sumDiff / (w * h), 2e-3) << "window " << int(window) << " pattern " << pattern;
    }
}

// The phase smoothing after synthesis (shaders/phase_smooth.comp) is a mean of unwrapped
// phases, exact on a linear phase: straight stripes stay where they are to 1e-4 px, also
// across wrap seams and where the tangent's sign flips (every other column here, which
// negates the stored phases). On top of that straight grid, pixel-scale noise of
// +-0.5 px is cut to under half its RMS.
TEST(GpuStripes, PhaseSmoothingKeepsStraightStripesAndRemovesNoise) {
  const int w = 48, h = 40;
  const float angle = 0.4f, d = 6.0f;
  const glm::vec2 t = test::tangentAt(angle), n = test::normalOf(t);
  cv::Mat field(h, w, CV_32FC2);
  cv::Mat truth(h, w, CV_32FC2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float sign = x % 2 ? -1.0f : 1.0f;  // the stored tangent, and what the phases count along
      field.at<cv::Vec2f>(y, x) = {sign * t.x, sign * t.y};
      const glm::vec2 p(static_cast<float>(x), static_cast<float>(y));
      truth.at<cv::Vec2f>(y, x) = {sign * (glm::dot(p, n) + 1.3f), sign * (glm::dot(p, t) - 0.7f)};
    }
  auto wrap = [d](float v) { return v - d * std::floor(v / d); };
  auto gridOf = [&](float noise) {
    cv::Mat g(h, w, CV_32FC4);
    cv::RNG rng(7);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const cv::Vec2f tr = truth.at<cv::Vec2f>(y, x);
        const float x0 = wrap(tr[0] + noise * static_cast<float>(rng.uniform(-1.0, 1.0)));
        const float x1 = wrap(tr[1] + noise * static_cast<float>(rng.uniform(-1.0, 1.0)));
        g.at<cv::Vec4f>(y, x) = {core::periodicS(x0, d), core::periodicS(x1, d), x0, x1};
      }
    return g;
  };
  // RMS distance of the interior phases to the truth, wrapped, and the worst one.
  auto errors = [&](const cv::Mat& g, double& rms, double& worst) {
    double sum = 0.0;
    int count = 0;
    worst = 0.0;
    for (int y = 1; y < h - 1; ++y)
      for (int x = 1; x < w - 1; ++x)
        for (int c = 0; c < 2; ++c) {
          float e = g.at<cv::Vec4f>(y, x)[2 + c] - truth.at<cv::Vec2f>(y, x)[c];
          e -= d * std::floor(e / d + 0.5f);
          sum += double(e) * e;
          worst = std::max(worst, double(std::fabs(e)));
          ++count;
        }
    rms = std::sqrt(sum / count);
  };
  Pipeline p(PipelineParams{.spacing = 6, .phaseSmoothing = 1});
  p.resize(w, h);
  p.setStage(Stage::Field, field);
  p.setStage(Stage::GridPhase, gridOf(0.0f));
  p.phaseSmoothPass();
  double rms, worst;
  errors(p.download(Stage::GridPhase), rms, worst);
  EXPECT_LT(worst, 1e-4) << "the smoothing moved straight stripes";
  const cv::Mat noisy = gridOf(0.5f);
  double rmsBefore, worstBefore;
  errors(noisy, rmsBefore, worstBefore);
  p.setStage(Stage::GridPhase, noisy);
  p.phaseSmoothPass();
  errors(p.download(Stage::GridPhase), rms, worst);
  std::printf("[ smooth   ] phase noise RMS %.3f -> %.3f px\n", rmsBefore, rms);
  EXPECT_LT(rms, 0.5 * rmsBefore);
  // t follows the smoothed phase.
  const cv::Mat g = p.download(Stage::GridPhase);
  for (int y = 0; y < h; y += 7)
    for (int x = 0; x < w; x += 5) {
      const cv::Vec4f v = g.at<cv::Vec4f>(y, x);
      EXPECT_NEAR(v[0], core::periodicS(v[2], d), 1e-5);
      EXPECT_NEAR(v[1], core::periodicS(v[3], d), 1e-5);
    }
}
