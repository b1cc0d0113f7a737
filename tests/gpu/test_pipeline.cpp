#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "gpu/program_pool.h"
#include "hedcut/stylizer.h"
#include "gpu_test.h"
#include "io/image_io.h"
#include "metrics/quality.h"
#include "pipeline/pipeline.h"

using namespace hedcut;
namespace fs = std::filesystem;

namespace {
cv::Mat halfChelsea() {
  cv::Mat img = cv::imread(std::string(HEDCUT_CLIPS_DIR) + "/chelsea.png", cv::IMREAD_COLOR), small;
  cv::resize(img, small, cv::Size(img.cols / 2, img.rows / 2), 0, 0, cv::INTER_AREA);
  return small;
}
}  // namespace

TEST(GpuPipeline, OutputHasInputSizeAndRange) {
  const cv::Mat img = halfChelsea();
  Pipeline p(PipelineParams{});
  const cv::Mat out = p.run(img);
  EXPECT_EQ(out.size(), img.size());
  double lo, hi;
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_LT(lo, 0.01);  // there is ink
  EXPECT_GT(hi, 0.99);  // and paper
  EXPECT_GT(p.featureCount(), 100u);
}

TEST(GpuPipeline, DeterministicForSameSeedAndDifferentForAnother) {
  const cv::Mat img = halfChelsea();
  Pipeline a(PipelineParams{.seed = 4}), b(PipelineParams{.seed = 4}), c(PipelineParams{.seed = 5});
  const cv::Mat oa = io::toU8(a.run(img)), ob = io::toU8(b.run(img)), oc = io::toU8(c.run(img));
  EXPECT_EQ(cv::countNonZero(oa != ob), 0) << "same input, options and seed must give the same frame";
  EXPECT_GT(cv::countNonZero(oa != oc), 0) << "the seed must reach the t1 start";
}

TEST(GpuPipeline, OptionsChangeTheRendering) {
  const cv::Mat img = halfChelsea();
  Pipeline withLines(PipelineParams{});
  const cv::Mat lines = withLines.run(img);
  const cv::Mat noLines = Pipeline(PipelineParams{.drawLines = false}).run(img);
  // The line pixels are black with lines; without them they show the primitives. (The
  // mean tone stays about the same: the primitives lighten where lines add ink.)
  std::vector<cv::Mat> map;
  cv::split(withLines.download(Stage::Lines), map);
  // The map is antialiased (fdog_aa.comp): its value is a pixel's white share.
  const cv::Mat onLines = map[0] < 0.1f;
  ASSERT_GT(cv::countNonZero(onLines), 100);
  EXPECT_LT(cv::mean(lines, onLines)[0], 0.01) << "lines are drawn on top";
  EXPECT_EQ(cv::countNonZero(lines > map[0] + 1e-5f), 0) << "no pixel is lighter than the line map";
  EXPECT_GT(cv::countNonZero(map[0] > 0.1f & map[0] < 0.9f), 100) << "line edges are antialiased";
  EXPECT_GT(cv::mean(noLines, onLines)[0], 0.2) << "--no-lines must leave them out";
  EXPECT_NEAR(cv::mean(noLines)[0], cv::mean(lines)[0], 0.05) << "lines and primitives share the tone (render.comp)";
  const cv::Mat hatch = Pipeline(PipelineParams{.sMax = 0.0f, .drawLines = false}).run(img);
  EXPECT_GT(cv::countNonZero(cv::abs(hatch - noLines) > 0.5), img.total() / 20);
}

// The line map is antialiased (fdog_aa.comp): a dark line moved across the pixels in
// 0.1 px steps keeps its ink, where a thresholded map gains or loses whole pixel columns
// (which flickers on video). The ink is the sum of (1 - white share) over the line's
// rows; the thresholded map's is its count of pixels under 0.5, measured beside it to
// show the test tells the two apart.
TEST(GpuPipeline, LinesKeepTheirInkUnderSubPixelMoves) {
  const int w = 96, h = 96;
  std::vector<double> ink, binary;
  Pipeline p(PipelineParams{});
  for (int step = 0; step <= 10; ++step) {
    const double x0 = 47.0 + 0.1 * step;
    cv::Mat img(h, w, CV_8UC3);
    for (int x = 0; x < w; ++x) {
      const double d = (x + 0.5 - x0) / 1.5;
      const int v = static_cast<int>(std::lround(255.0 * (1.0 - 0.8 * std::exp(-0.5 * d * d))));
      img.col(x).setTo(cv::Scalar(v, v, v));
    }
    p.run(img);
    std::vector<cv::Mat> map;
    cv::split(p.download(Stage::Lines), map);
    const cv::Mat rows = map[0](cv::Rect(0, 24, w, h - 48));
    ink.push_back(cv::sum(1.0 - rows)[0] / rows.rows);
    binary.push_back(static_cast<double>(cv::countNonZero(rows < 0.5f)) / rows.rows);
  }
  auto spread = [](const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return std::pair{*lo, *hi};
  };
  const auto [lo, hi] = spread(ink);
  const auto [blo, bhi] = spread(binary);
  std::printf("[ lines    ] ink per row %.3f .. %.3f px; thresholded %.3f .. %.3f px\n", lo, hi, blo, bhi);
  ASSERT_GT(lo, 1.0) << "the line must be found";
  EXPECT_LT(hi - lo, 0.05 * lo) << "a sub-pixel move must keep the line's ink";
  EXPECT_GT(bhi - blo, 2.0 * (hi - lo)) << "the thresholded map jumps by whole pixels";
}

// Golden frame-diff on a bundled still. Thresholds:
//  - mean |actual - golden| over the raw 8-bit pixels <= 1.5 levels: the same driver
//    gives 0; another llvmpipe build or GPU may round bilinear weights differently and
//    move antialiased dot edges by a level or two, which costs well under a level on
//    average, while a changed formula moves whole dots and costs several levels.
//  - max |difference| after a Gaussian blur of sigma 1.5 px <= 64 levels: one dot
//    shifted by a pixel changes the blurred image by about 40 levels; a dot or a line
//    segment that appears or vanishes changes it by 90 or more.
// Update with HEDCUT_UPDATE_GOLDEN=1.
TEST(GpuGolden, ChelseaHalfSize) {
  const fs::path golden = fs::path(HEDCUT_GOLDEN_DIR) / "chelsea_half.png";
  const cv::Mat actual = io::toU8(Pipeline(PipelineParams{}).run(halfChelsea()));
  if (std::getenv("HEDCUT_UPDATE_GOLDEN")) {
    io::writeImageAtomic(golden.string(), actual);
    GTEST_SKIP() << "golden updated: " << golden;
  }
  const cv::Mat expected = cv::imread(golden.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(expected.empty()) << "missing golden " << golden << " (run with HEDCUT_UPDATE_GOLDEN=1)";
  ASSERT_EQ(expected.size(), actual.size());
  cv::Mat diff;
  cv::absdiff(actual, expected, diff);
  const double mean = cv::mean(diff)[0];
  cv::Mat ba, be, bdiff;
  cv::GaussianBlur(actual, ba, cv::Size(0, 0), 1.5);
  cv::GaussianBlur(expected, be, cv::Size(0, 0), 1.5);
  cv::absdiff(ba, be, bdiff);
  double maxBlurred;
  cv::minMaxLoc(bdiff, nullptr, &maxBlurred);
  const bool ok = mean <= 1.5 && maxBlurred <= 64.0;
  if (!ok) {
    const fs::path out = fs::path(HEDCUT_TEST_OUT_DIR) / "golden";
    fs::create_directories(out);
    io::writeImageAtomic((out / "actual.png").string(), actual);
    cv::Mat vis;
    diff.convertTo(vis, CV_8U, 4.0);
    io::writeImageAtomic((out / "diff.png").string(), 255 - vis);
    ADD_FAILURE() << "golden mismatch: mean " << mean << " (<= 1.5), blurred max " << maxBlurred
                  << " (<= 64); wrote " << (out / "actual.png") << " and " << (out / "diff.png");
  }
  std::printf("[ golden   ] mean %.3f levels, blurred max %.1f levels\n", mean, maxBlurred);
}

// Textures and buffers are bound by the names the shader declares, to the units its
// layout(binding = N) gives (gpu::ComputeProgram::unitOf): a declared name the driver
// dropped as unused binds nothing, an undeclared one throws, and a bound texture is what
// the shader reads.
TEST(GpuProgram, BindsByTheShadersNames) {
  const gpu::ComputeProgram prog("names.comp", R"(#version 450
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 3) uniform sampler2D uSrc;
layout(binding = 5) uniform sampler2D uUnused;
layout(r32f, binding = 2) uniform writeonly image2D uDst;
layout(std430, binding = 4) buffer Scale { float scale; };
void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  imageStore(uDst, p, vec4(scale * texelFetch(uSrc, p, 0).r));
}
)");
  EXPECT_EQ(prog.unitOf("uSrc"), 3);
  EXPECT_EQ(prog.unitOf("uDst"), 2);
  EXPECT_EQ(prog.unitOf("Scale"), 4);
  const GLint unused = prog.unitOf("uUnused");
  EXPECT_TRUE(unused == -1 || unused == 5) << unused;
  EXPECT_THROW(prog.unitOf("uSource"), gpu::GlError);
  EXPECT_THROW(prog.sample("uSr", gpu::Texture(4, 4, GL_R32F)), gpu::GlError);

  gpu::Texture src(8, 8, GL_R32F), dst(8, 8, GL_R32F);
  std::vector<float> values(64);
  for (size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i);
  src.upload(values.data(), 1);
  const float scale = 0.5f;
  gpu::Buffer buf(sizeof scale, &scale);
  // Something else on unit 0, where a by-hand binding of "the first sampler" would go.
  glBindTextureUnit(0, dst.id());
  prog.sample("uSrc", src);
  prog.image("uDst", dst, GL_WRITE_ONLY);
  prog.storage("Scale", buf);
  prog.dispatch2D(8, 8);
  const std::vector<float> out = dst.download(1);
  for (size_t i = 0; i < out.size(); ++i) ASSERT_FLOAT_EQ(out[i], 0.5f * static_cast<float>(i)) << i;
}

// A pipeline gives its programs back to the pool and the next one on the context takes
// them (gpu/program_pool.h): one holder at a time, and what comes out is what a fresh link
// leaves, every uniform of the default block zero.
TEST(GpuProgram, PooledProgramsComeBackAsFreshlyLinked) {
  const std::string source = R"(#version 450
layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Out { float v[8]; };
uniform float uA;
uniform int uB;
uniform uint uC;
uniform vec2 uD[2];
uniform float uW[3];
void main() {
  v[0] = uA; v[1] = float(uB); v[2] = float(uC); v[3] = uD[0].x; v[4] = uD[1].y; v[5] = uW[0]; v[6] = uW[2]; v[7] = 1.0;
}
)";
  gpu::ProgramPool::clearCurrent();
  ASSERT_EQ(gpu::ProgramPool::pooledForCurrent(), 0);
  auto read = [](const gpu::ComputeProgram& prog) {
    const std::vector<float> zeros(8, -1.0f);
    gpu::Buffer buf(sizeof(float) * 8, zeros.data());
    prog.storage("Out", buf);
    prog.use();
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> out(8);
    glGetNamedBufferSubData(buf.id(), 0, sizeof(float) * 8, out.data());
    return out;
  };
  GLuint first = 0;
  {
    auto h = gpu::ProgramPool::take("pool-test", source);
    first = h->id();
    h->set("uA", 2.5f);
    h->set("uB", 7);
    h->set("uC", 9u);
    glProgramUniform2f(h->id(), glGetUniformLocation(h->id(), "uD[1]"), 3.0f, 4.0f);
    glProgramUniform2f(h->id(), glGetUniformLocation(h->id(), "uD[0]"), 5.0f, 6.0f);
    h->set("uW", std::vector<float>{1.0f, 2.0f, 3.0f});
    const std::vector<float> set = read(*h);
    EXPECT_EQ(set, (std::vector<float>{2.5f, 7.0f, 9.0f, 5.0f, 4.0f, 1.0f, 3.0f, 1.0f}));
  }
  EXPECT_EQ(gpu::ProgramPool::pooledForCurrent(), 1);
  {
    auto again = gpu::ProgramPool::take("pool-test", source);
    EXPECT_EQ(again->id(), first) << "the pooled program is taken, not compiled again";
    EXPECT_EQ(gpu::ProgramPool::pooledForCurrent(), 0);
    EXPECT_EQ(read(*again), (std::vector<float>{0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1.0f}));
    // Held: a second holder gets a program of its own.
    auto other = gpu::ProgramPool::take("pool-test", source);
    EXPECT_NE(other->id(), again->id());
    // Another label is another program, even for the same source.
    auto renamed = gpu::ProgramPool::take("pool-test-2", source);
    EXPECT_NE(renamed->id(), again->id());
    EXPECT_NE(renamed->id(), other->id());
  }
  EXPECT_EQ(gpu::ProgramPool::pooledForCurrent(), 3);
  gpu::ProgramPool::clearCurrent();
  EXPECT_EQ(gpu::ProgramPool::pooledForCurrent(), 0);
}

// What one pipeline set in its programs does not reach the next that takes them: a still
// drawn after a video pipeline ran warm frames on the same programs (the warm paths set
// uniforms a still never does) is the still drawn on freshly compiled ones, bit for bit.
TEST(GpuPipeline, ReusedProgramsDrawAsFreshOnes) {
  const cv::Mat img = halfChelsea();
  const PipelineParams params{};
  gpu::ProgramPool::clearCurrent();
  cv::Mat fresh;
  { fresh = Pipeline(params).run(img).clone(); }
  const int pooled = gpu::ProgramPool::pooledForCurrent();
  EXPECT_GT(pooled, 10);
  {
    Pipeline video(params);
    video.runFrame(img, nullptr);
    const cv::Mat flow(img.size(), CV_32FC2, cv::Scalar(0.3, -0.2)), valid(img.size(), CV_32F, cv::Scalar(1.0));
    const Pipeline::Motion motion{flow, valid};
    video.runFrame(img, &motion);
    video.runFrame(img, &motion);
  }
  cv::Mat reused;
  { reused = Pipeline(params).run(img).clone(); }
  EXPECT_GE(gpu::ProgramPool::pooledForCurrent(), pooled);
  ASSERT_EQ(fresh.size(), reused.size());
  EXPECT_EQ(cv::norm(fresh, reused, cv::NORM_INF), 0.0);
}

// A frame the GPU cannot hold is the input's fault, told apart from a GPU failure
// (Stylizer turns it into std::invalid_argument, the CLI into a line naming the file).
TEST(GpuPipeline, FramesTheGpuCannotHoldAreASizeError) {
  Pipeline p(PipelineParams{});
  GLint maxSide = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSide);
  EXPECT_THROW(p.resize(maxSide + 1, 4), gpu::FrameSizeError);
  EXPECT_THROW(p.resize(0, 4), gpu::FrameSizeError);
  EXPECT_NO_THROW(p.resize(16, 8));
}

namespace {
// A horizontal tone ramp from black to white, w x h, as BGR.
cv::Mat toneRamp(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  for (int x = 0; x < w; ++x) img.col(x).setTo(cv::Scalar::all(std::round(255.0 * x / (w - 1))));
  return img;
}
double hatchShare(const PipelineParams& params, const cv::Mat& img) {
  Pipeline p(params);
  p.run(img);
  return cv::mean(p.download(Stage::Style))[0];
}
// The share of line pixels (line map below 0.5) on a black disc of radius r on white.
double lineShare(const PipelineParams& params, int size, int r) {
  cv::Mat img(size, size, CV_8UC3, cv::Scalar::all(255));
  cv::circle(img, {size / 2, size / 2}, r, cv::Scalar::all(0), cv::FILLED, cv::LINE_AA);
  Pipeline p(params);
  p.run(img);
  cv::Mat lines = p.download(Stage::Lines), ch;
  cv::extractChannel(lines, ch, 0);
  return cv::mean(ch < 0.5f)[0] / 255.0;
}
}  // namespace

// s_max relative to the spacing (the default, s_max = d / 2): the same picture at twice
// the size and twice the spacing hatches the same share of a tone ramp, within 0.02; an
// absolute s_max of 3 px at d = 12 hatches far more (what made a portrait at -d 12 turn
// to cross-hatching), so the check can tell.
TEST(GpuPipeline, RelativeStyleHatchesTheSameShareAtEverySpacing) {
  const double at6 = hatchShare(PipelineParams{.spacing = 6, .drawLines = false}, toneRamp(360, 96));
  const double at12 = hatchShare(PipelineParams{.spacing = 12, .drawLines = false}, toneRamp(720, 192));
  const double at16 = hatchShare(PipelineParams{.spacing = 16, .drawLines = false}, toneRamp(960, 256));
  const double absolute12 = hatchShare(PipelineParams{.spacing = 12, .sMax = 3.0f, .drawLines = false}, toneRamp(720, 192));
  std::printf("[ style    ] hatched share of a tone ramp: d 6 %.3f, d 12 %.3f, d 16 %.3f; d 12 with s_max 3 px %.3f\n",
              at6, at12, at16, absolute12);
  EXPECT_GT(at6, 0.1);
  EXPECT_NEAR(at12, at6, 0.02);
  EXPECT_NEAR(at16, at6, 0.02);
  EXPECT_GT(absolute12, at6 + 0.2);
}

// Feature lines follow the spacing (lineScale 0: FDoG's sigmas x d / 6): a disc at twice
// the size and twice the spacing has the same share of line pixels within 25 %; with the
// sigmas fixed (lineScale 1) the lines stay thin and the share halves.
TEST(GpuPipeline, LinesKeepTheirWeightAtEverySpacing) {
  const double at6 = lineShare(PipelineParams{.spacing = 6}, 200, 50);
  const double at12 = lineShare(PipelineParams{.spacing = 12}, 400, 100);
  const double fixed12 = lineShare(PipelineParams{.spacing = 12, .lineScale = 1.0f}, 400, 100);
  std::printf("[ lines    ] line pixels: d 6 %.4f, d 12 %.4f, d 12 with fixed sigmas %.4f\n", at6, at12, fixed12);
  EXPECT_GT(at6, 0.005);
  EXPECT_NEAR(at12 / at6, 1.0, 0.25);
  EXPECT_LT(fixed12 / at6, 0.75);
}

// Dot-shape enhancement (§6.4) on concentric rings, whose flow circles a singular point at
// the centre: over the picture the dots' spacing CV and alignment are kept or improved
// (the issue's test; the figures near the singularity are printed beside them), and the
// grid a video frame keeps for the next is the synthesised one, not the enhanced one.
TEST(GpuPipeline, DotEnhancementKeepsTheSpacingWithASingularity) {
  cv::Mat img(192, 192, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const double r = std::hypot(x - 96.0, y - 96.0);
      img.at<cv::Vec3b>(y, x) = cv::Vec3b::all(cv::saturate_cast<uchar>(255.0 * (0.55 + 0.25 * std::cos(2.0 * CV_PI * r / 24.0))));
    }
  const PipelineParams plainParams{.sMax = 100.0f, .drawLines = false};
  PipelineParams enhancedParams = plainParams;
  enhancedParams.enhanceDots = true;
  Pipeline plain(plainParams), enhanced(enhancedParams);
  const cv::Mat a = plain.run(img), b = enhanced.run(img);
  const auto sa = metrics::measureDots(a, 6.0), sb = metrics::measureDots(b, 6.0);
  const auto singular = metrics::fieldSingularities(plain.download(Stage::Field));
  const auto na = metrics::dotsNear(sa, singular, 18.0), nb = metrics::dotsNear(sb, singular, 18.0);
  std::printf("[ enhance  ] spacing CV %.4f -> %.4f, alignment %.2f -> %.2f deg (%zu, %zu dots); within 3 d of %zu "
              "singular points: CV %.4f -> %.4f, alignment %.2f -> %.2f deg (%zu, %zu dots)\n",
              sa.spacingCv, sb.spacingCv, sa.medianDeviationDeg, sb.medianDeviationDeg, sa.measured, sb.measured,
              singular.size(), na.spacingCv, nb.spacingCv, na.medianDeviationDeg, nb.medianDeviationDeg, na.measured,
              nb.measured);
  EXPECT_FALSE(singular.empty());
  EXPECT_GT(sb.measured, 200u);
  EXPECT_LE(sb.spacingCv, sa.spacingCv + 0.002);
  EXPECT_LE(sb.medianDeviationDeg, sa.medianDeviationDeg + 0.2);
  EXPECT_GT(cv::norm(a, b, cv::NORM_L1) / a.total(), 0.01);  // it did something
  const cv::Mat ga = plain.download(Stage::GridPhase), gb = enhanced.download(Stage::GridPhase);
  EXPECT_EQ(cv::norm(ga, gb, cv::NORM_INF), 0.0);
}

// Tone-adaptive spacing: two flat patches, dark and light, get grids of the spacing
// d x (min + (max - min) b), measured from the dots' nearest-neighbour distances, within
// 10 %; with the fixed spacing both are d.
TEST(GpuPipeline, AdaptiveSpacingFollowsTheTone) {
  const int side = 144;
  cv::Mat img(side, 2 * side, CV_8UC3);
  const double dark = 0.3, light = 0.9;
  img(cv::Rect(0, 0, side, side)).setTo(cv::Scalar::all(std::lround(dark * 255)));
  img(cv::Rect(side, 0, side, side)).setTo(cv::Scalar::all(std::lround(light * 255)));
  auto spacings = [&](const PipelineParams& p) {
    const cv::Mat out = Pipeline(p).run(img);
    const cv::Rect inner(36, 36, side - 72, side - 72);
    auto at = [&](int x0, double b) {
      const double expect = p.adaptive.enabled ? 6.0 * (p.adaptive.minScale + (p.adaptive.maxScale - p.adaptive.minScale) * b) : 6.0;
      return metrics::measureDots(out(inner + cv::Point(x0, 0)).clone(), expect).spacingMean / expect;
    };
    return std::pair{at(0, dark), at(side, light)};
  };
  const auto fixed = spacings(PipelineParams{.sMax = 100.0f, .drawLines = false});
  const auto adaptive = spacings(PipelineParams{.adaptive = {.enabled = true}, .sMax = 100.0f, .drawLines = false});
  std::printf("[ adaptive ] measured / expected spacing: dark %.3f, light %.3f (fixed spacing: %.3f, %.3f)\n",
              adaptive.first, adaptive.second, fixed.first, fixed.second);
  for (double r : {fixed.first, fixed.second, adaptive.first, adaptive.second}) EXPECT_NEAR(r, 1.0, 0.1);
}

// --background paper: a flat grey region becomes white paper, while a dark disc inside
// it keeps its ink and its outline (the feature lines) is still drawn; with keep, the
// same region is a field of dots.
TEST(GpuPipeline, PaperBackgroundLeavesFlatRegionsWhite) {
  cv::Mat img(240, 240, CV_8UC3, cv::Scalar::all(150));
  cv::circle(img, {120, 120}, 40, cv::Scalar::all(20), cv::FILLED, cv::LINE_AA);
  PipelineParams paper;
  paper.tone.background = Background::Paper;
  const cv::Mat outPaper = Pipeline(paper).run(img), outKeep = Pipeline(PipelineParams{}).run(img);
  const cv::Rect corner(10, 10, 50, 50), inside(105, 105, 30, 30);
  const double cornerPaper = cv::mean(outPaper(corner))[0], cornerKeep = cv::mean(outKeep(corner))[0];
  const double insidePaper = cv::mean(outPaper(inside))[0];
  // The outline: the darkest output on a ring just inside the disc's edge.
  double ringMin = 1.0;
  for (int a = 0; a < 360; a += 5) {
    const double r = 38.0, t = a * 3.14159265358979 / 180.0;
    ringMin = std::min(ringMin, static_cast<double>(outPaper.at<float>(static_cast<int>(120 + r * std::sin(t)),
                                                                        static_cast<int>(120 + r * std::cos(t)))));
  }
  std::printf("[ paper    ] flat region %.3f (keep: %.3f), dark disc %.3f, darkest on its outline %.3f\n", cornerPaper,
              cornerKeep, insidePaper, ringMin);
  EXPECT_GT(cornerPaper, 0.99);
  EXPECT_LT(cornerKeep, 0.8);
  EXPECT_LT(insidePaper, 0.3);
  EXPECT_LT(ringMin, 0.2);
}

// Tile mosaics (§7.3): one tile per Voronoi cell of the grid intersections, about one per
// d x d cell; no two neighbouring tiles (squares of side sqrt(N) - s about their seeds,
// turned to the field there) overlap, by the separating-axis test; and each tile has its
// cell's mean input colour.
TEST(GpuPipeline, MosaicTilesDoNotOverlapAndTakeTheInputsColours) {
  const cv::Mat img = halfChelsea();
  PipelineParams params{.style = Style::Mosaic, .tileGap = 1.0f};
  Pipeline p(params);
  const cv::Mat out = p.run(img);
  ASSERT_EQ(out.type(), CV_32FC3);
  const cv::Mat seeds = p.download(Stage::Seeds), field = p.download(Stage::Field);
  const int w = img.cols, h = img.rows;
  struct Cell {
    int n = 0;
    cv::Vec3d sum{0, 0, 0};
  };
  std::map<std::pair<int, int>, Cell> cells;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const cv::Vec2f s = seeds.at<cv::Vec2f>(y, x);
      ASSERT_GE(s[0], 0.0f) << "a pixel without a cell";
      Cell& c = cells[{static_cast<int>(s[0]), static_cast<int>(s[1])}];
      ++c.n;
      const cv::Vec3b v = img.at<cv::Vec3b>(y, x);
      c.sum += cv::Vec3d(v[0], v[1], v[2]);
    }
  const double perCell = static_cast<double>(w) * h / static_cast<double>(cells.size());
  std::printf("[ mosaic   ] %zu tiles, %.1f px a cell (d^2 = 36)\n", cells.size(), perCell);
  EXPECT_NEAR(perCell, 36.0, 9.0);
  // Each tile has its cell's mean input colour: at the seed, where the tile is centred,
  // the output is that colour, or (a small tile covering the pixel in part) a mix of it
  // with the paper, so paper minus output is a multiple of paper minus the mean.
  int wrongColour = 0, fullyCovered = 0;
  for (const auto& [seed, c] : cells) {
    const cv::Vec3f got = out.at<cv::Vec3f>(seed.second, seed.first);
    const cv::Vec3d m = cv::Vec3d(1, 1, 1) - c.sum / (255.0 * c.n);
    const cv::Vec3d v = cv::Vec3d(1, 1, 1) - cv::Vec3d(got[0], got[1], got[2]);
    const double k = m.dot(m) > 1e-6 ? v.dot(m) / m.dot(m) : 1.0;
    wrongColour += cv::norm(v - k * m) > 2.0 / 255.0;
    fullyCovered += k > 0.999;
  }
  std::printf("[ mosaic   ] tile colours: %d of %zu off their cell's mean, %d cover their seed's pixel whole\n",
              wrongColour, cells.size(), fullyCovered);
  EXPECT_EQ(wrongColour, 0);
  EXPECT_GT(fullyCovered, static_cast<int>(cells.size() * 3 / 4));
  // Tiles do not overlap or touch: read from the output alone, wherever two 4-adjacent
  // pixels lie in different cells, at least one of them is mostly gap (its colour nearer
  // the paper than its cell's tile colour), for cells whose colour stands out from the
  // paper.
  auto tileShare = [&](int x, int y) {
    const cv::Vec2f s = seeds.at<cv::Vec2f>(y, x);
    const Cell& c = cells[{static_cast<int>(s[0]), static_cast<int>(s[1])}];
    const cv::Vec3d mean = c.sum / (255.0 * c.n);
    const cv::Vec3f v = out.at<cv::Vec3f>(y, x);
    double num = 0, den = 0;
    for (int k = 0; k < 3; ++k) {
      num += (1.0 - v[k]) * (1.0 - mean[k]);
      den += (1.0 - mean[k]) * (1.0 - mean[k]);
    }
    return den > 0.04 ? num / den : -1.0;  // projection onto the tile colour; -1: too pale to tell
  };
  int borders = 0, touching = 0;
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x)
      for (const cv::Point q : {cv::Point(x + 1, y), cv::Point(x, y + 1)}) {
        if (seeds.at<cv::Vec2f>(y, x) == seeds.at<cv::Vec2f>(q.y, q.x)) continue;
        const double a = tileShare(x, y), b = tileShare(q.x, q.y);
        if (a < 0.0 || b < 0.0) continue;
        ++borders;
        touching += a > 0.5 && b > 0.5;
      }
  std::printf("[ mosaic   ] %d cell borders between coloured cells, %d where the tiles touch\n", borders, touching);
  EXPECT_GT(borders, static_cast<int>(cells.size()));
  EXPECT_LE(touching, borders / 100);  // at most 1 %
}

// A library caller's parameters are checked before any program is made from them.
TEST(GpuPipeline, RefusesParametersItCannotDraw) {
  try {
    Pipeline p(PipelineParams{.spacing = 0});
    FAIL() << "a spacing of 0 was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "PipelineParams: spacing: 0 is not in 2 to 64");
  }
  PipelineParams nan;
  nan.toneSigma = std::nanf("");
  EXPECT_THROW(Pipeline{nan}, std::invalid_argument);
}

// Several contexts in one process, on one EGL display: one that ends must not end the
// display under the others (one eglTerminate ends it for all), and a Stylizer used after
// another was made or ended is current again.
TEST(GpuPipeline, StylizersOutliveEachOther) {
  const cv::Mat img = halfChelsea();
  cv::Mat first, again;
  {
    Stylizer a;
    first = a.stylize(img);
    {
      Stylizer b(PipelineParams{.spacing = 8});
      EXPECT_GT(cv::norm(b.stylize(img), first, cv::NORM_L1), 0.0);
    }
    again = a.stylize(img);
  }
  EXPECT_EQ(cv::norm(first, again, cv::NORM_INF), 0.0);
  // The suite's own context, made first, is still whole.
  test::context().makeCurrent();
  Pipeline p(PipelineParams{});
  cv::Mat out;
  p.run(img).convertTo(out, CV_8U, 255.0);
  EXPECT_EQ(out.size(), img.size());
}

// A drawing at another size, area-averaged back to the frame's size, against the frame's
// own render: the rms of their difference blurred at sigma 6 px, where the dots merge into
// tone.
static double toneRmsAgainstTheFrame(Pipeline& p, const cv::Mat& drawn, cv::Size frame) {
  const cv::Mat own = p.renderAt(frame.width, frame.height);
  cv::Mat small, a, b;
  cv::resize(drawn, small, own.size(), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(small, a, cv::Size(), 6, 6);
  cv::GaussianBlur(own, b, cv::Size(), 6, 6);
  return cv::norm(a, b, cv::NORM_L2) / std::sqrt(static_cast<double>(a.total()));
}

// A frame drawn at k times its size (the working size's render, --width): each output
// pixel's primitives come from the input pixels about it, so the ink has no steps at the
// input pixels' edges. Drawn from the containing pixel's phases alone, every dot edge
// stepped there (the next pixel places the lattice a little elsewhere) and a defect of
// the lattice came out as a square block k pixels wide. Measured as the mean ink change
// between output neighbours that straddle an input pixel's edge, over the same mean
// between neighbours inside one input pixel: 1 where edges fall anywhere.
TEST(GpuPipeline, ScaledRenderHasNoStepsAtTheInputPixels) {
  const cv::Mat img = halfChelsea();
  Pipeline p(PipelineParams{});
  p.run(img);
  constexpr int k = 6;
  const cv::Mat out = p.renderAt(img.cols * k, img.rows * k);
  double across[2] = {0, 0}, within[2] = {0, 0};
  for (int y = 0; y + 1 < out.rows; ++y) {
    for (int x = 0; x + 1 < out.cols; ++x) {
      const float v = out.at<float>(y, x);
      const double dx = std::abs(out.at<float>(y, x + 1) - v), dy = std::abs(out.at<float>(y + 1, x) - v);
      ((x + 1) % k == 0 ? across : within)[0] += dx;
      ((x + 1) % k == 0 ? across : within)[1] += 1;
      ((y + 1) % k == 0 ? across : within)[0] += dy;
      ((y + 1) % k == 0 ? across : within)[1] += 1;
    }
  }
  const double ratio = (across[0] / across[1]) / (within[0] / within[1]);
  std::printf("ink change across input pixels' edges / within them: %.3f\n", ratio);
  EXPECT_LT(ratio, 1.15);
  // Still the frame's drawing: its tone, blurred where the dots merge, is the frame's.
  EXPECT_LT(toneRmsAgainstTheFrame(p, out, img.size()), 0.02);
}

// The enlarged drawing is a program of its own (render.comp#enlarged): every setting the
// frame's render takes must reach it too. With tone-adaptive spacing its window scale
// comes from a uniform range, unset on that program it had drawn nothing the frame's does.
TEST(GpuPipeline, EnlargedRenderTakesTheFramesSettings) {
  const cv::Mat img = halfChelsea();
  PipelineParams params;
  params.adaptive.enabled = true;
  params.dotModel = DotModel::Exact;
  Pipeline p(params);
  p.run(img);
  constexpr int k = 3;
  const cv::Mat out = p.renderAt(img.cols * k, img.rows * k);
  double lo = 0.0, hi = 0.0;
  ASSERT_TRUE(cv::checkRange(out));  // no NaN or infinity
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  const double rms = toneRmsAgainstTheFrame(p, out, img.size());
  std::printf("enlarged %dx with adaptive spacing and the exact dot model: tone rms against the frame's %.4f\n", k, rms);
  EXPECT_LT(rms, 0.02);
}
