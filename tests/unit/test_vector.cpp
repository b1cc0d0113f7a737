#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "still/output_size.h"
#include "vector/draw.h"
#include "vector/centreline.h"
#include "vector/plot.h"
#include "vector/svg.h"

// Marching squares: the level set of the distance from a point is one closed loop on the
// circle of that radius (to the interpolation's error), and a field with no crossing
// gives none.
TEST(VectorIsolines, CircleIsOneClosedLoop) {
  cv::Mat f(40, 50, CV_32FC1);
  const cv::Point2f c(24.3f, 19.6f);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) f.at<float>(y, x) = std::hypot(x + 0.5f - c.x, y + 0.5f - c.y);
  const auto loops = hedcut::vector::isolines(f, 10.0f);
  ASSERT_EQ(loops.size(), 1u);
  const auto& loop = loops[0];
  ASSERT_GT(loop.size(), 40u);
  EXPECT_LT(cv::norm(loop.front() - loop.back()), 1e-3);  // closed
  for (const cv::Point2f& p : loop) EXPECT_NEAR(cv::norm(p - c), 10.0, 0.05);
  EXPECT_TRUE(hedcut::vector::isolines(f, 100.0f).empty());
}

// The SVG document: the paper, and the three groups in drawing order, each shape in the
// ink colour.
// A hatching run whose width varies along it: its filled outline, drawn by cairo, inks
// the area the widths give (a trapezoid per segment, here a taper from 1 to 4 px along a
// gently curved run), holds the widths at the run's ends, and is written as one filled
// path; a pen cuts it where the count of pen strokes changes.
TEST(VectorSvg, RunsOfVaryingWidthAreFilledOutlines) {
  namespace vector = hedcut::vector;
  vector::Polyline run;
  float area = 0.0f;
  for (int k = 0; k <= 40; ++k) {
    const float t = static_cast<float>(k) / 40.0f;
    run.points.emplace_back(20.0f + 160.0f * t, 30.0f + 6.0f * std::sin(3.0f * t));
    run.widths.push_back(1.0f + 3.0f * t);
    if (k > 0) area += 0.5f * (run.widths[k - 1] + run.widths[k]) * static_cast<float>(cv::norm(run.points[k] - run.points[k - 1]));
  }
  run.width = 2.5f;
  const std::vector<cv::Point2f> o = vector::outlineOf(run);
  ASSERT_EQ(o.size(), 2 * run.points.size());
  EXPECT_NEAR(cv::norm(o.front() - o.back()), 1.0, 0.02) << "the start as wide as its width";
  EXPECT_NEAR(cv::norm(o[run.points.size() - 1] - o[run.points.size()]), 4.0, 0.05) << "the end as wide as its";
  vector::Scene scene;
  scene.width = 200;
  scene.height = 60;
  scene.hatching.push_back(run);
  const double ink = cv::sum(1.0 - vector::rasterise(scene, 2.0))[0];
  std::printf("[ svg      ] a tapered run: ink %.1f px^2 against %.1f\n", ink, static_cast<double>(area));
  EXPECT_NEAR(ink / area, 1.0, 0.02);
  const std::string svg = vector::toSvg(scene, hedcut::PipelineParams{});
  EXPECT_NE(svg.find("<path d=\"M"), std::string::npos);
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);
  // A pen of 1 px: one stroke where the run is as narrow as it (its start), three where
  // it is 2.5 px wide (its middle), four at its end.
  const auto strokes = vector::penStrokes(scene.hatching, 1.0f);
  auto over = [&](float x) {  // the pen's strokes that pass x
    size_t n = 0;
    for (const auto& pl : strokes) {
      EXPECT_FLOAT_EQ(pl.width, 1.0f);
      const auto [lo, hi] = std::minmax(pl.points.front().x, pl.points.back().x);
      n += lo <= x && x <= hi ? 1 : 0;
    }
    return n;
  };
  EXPECT_EQ(over(20.5f), 1u);
  EXPECT_EQ(over(100.5f), 3u);
  EXPECT_EQ(over(179.0f), 4u);
}

// The feature lines of a large picture: one path would hold more than an XML reader takes
// (libxml2 fails past 10 MB of large elements), so the loops are split over paths of about
// 100 KB, each line's hole in its outline's path (the even-odd fill cuts it out there only).
TEST(VectorSvg, LargeLinePathsAreSplitWithTheirHoles) {
  namespace vector = hedcut::vector;
  vector::Scene scene;
  scene.width = 1200;
  scene.height = 1000;
  auto circle = [](float cx, float cy, float r) {
    std::vector<cv::Point2f> loop;
    for (int k = 0; k <= 60; ++k) {
      const float a = 2.0f * static_cast<float>(CV_PI) * static_cast<float>(k % 60) / 60.0f;
      loop.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
    }
    return loop;
  };
  for (int j = 0; j < 50; ++j)
    for (int i = 0; i < 60; ++i) {  // a ring: its outline, then (further down the list) its hole
      scene.lineLoops.push_back(circle(10.0f + 20.0f * i, 10.0f + 20.0f * j, 8.0f));
    }
  for (int j = 0; j < 50; ++j)
    for (int i = 0; i < 60; ++i) scene.lineLoops.push_back(circle(10.0f + 20.0f * i, 10.0f + 20.0f * j, 4.0f));
  const std::string svg = vector::toSvg(scene, hedcut::PipelineParams{});
  std::vector<std::string> paths;
  for (size_t at = svg.find("<path d=\""); at != std::string::npos; at = svg.find("<path d=\"", at + 1))
    paths.push_back(svg.substr(at, svg.find("/>", at) - at));
  ASSERT_GT(paths.size(), 1u) << "split";
  size_t loops = 0;
  for (const auto& p : paths) {
    EXPECT_LT(p.size(), 200'000u);
    for (size_t at = p.find('M'); at != std::string::npos; at = p.find('M', at + 1)) ++loops;
  }
  EXPECT_EQ(loops, scene.lineLoops.size());
  for (int j = 0; j < 50; j += 7)
    for (int i = 0; i < 60; i += 7) {
      const std::string outer = "M" + std::to_string(18 + 20 * i) + "," + std::to_string(10 + 20 * j) + " ";
      const std::string hole = "M" + std::to_string(14 + 20 * i) + "," + std::to_string(10 + 20 * j) + " ";
      const auto holder = std::find_if(paths.begin(), paths.end(), [&](const std::string& p) { return p.find(outer) != std::string::npos; });
      ASSERT_NE(holder, paths.end()) << outer;
      EXPECT_NE(holder->find(hole), std::string::npos) << "ring " << i << ", " << j << ": its hole in another path";
    }
  // A few lines stay one path.
  scene.lineLoops.resize(10);
  const std::string small = vector::toSvg(scene, hedcut::PipelineParams{});
  EXPECT_EQ(small.find("<path d=\"", small.find("<path d=\"") + 1), std::string::npos);
}

TEST(VectorSvg, WritesTheGroupsInOrder) {
  hedcut::vector::Scene s;
  s.width = 20;
  s.height = 10;
  s.dots = {{5.0f, 5.0f, 1.5f}, {11.0f, 5.0f, 2.0f}};
  s.hatching = {{{{0.0f, 1.0f}, {20.0f, 1.0f}}, 1.25f}};
  s.lineLoops = {{{1.0f, 1.0f}, {3.0f, 1.0f}, {3.0f, 3.0f}, {1.0f, 1.0f}}};
  hedcut::PipelineParams p;
  p.ink = {0x12, 0x34, 0x56};
  const std::string svg = hedcut::vector::toSvg(s, p);
  // Inkscape layers, labelled in pen order, the paper first in a layer of its own.
  const size_t paper = svg.find("<g id=\"paper\" inkscape:groupmode=\"layer\" inkscape:label=\"%paper\""),
               dots = svg.find("<g id=\"dots\" inkscape:groupmode=\"layer\" inkscape:label=\"1-dots\""),
               hatching = svg.find("<g id=\"hatching\" inkscape:groupmode=\"layer\" inkscape:label=\"2-hatching\""),
               lines = svg.find("<g id=\"lines\" inkscape:groupmode=\"layer\" inkscape:label=\"3-lines\"");
  ASSERT_NE(paper, std::string::npos);
  ASSERT_NE(hatching, std::string::npos);
  ASSERT_NE(dots, std::string::npos);
  ASSERT_NE(lines, std::string::npos);
  EXPECT_NE(svg.find("xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\""), std::string::npos);
  EXPECT_LT(paper, dots);
  EXPECT_LT(dots, hatching);
  EXPECT_LT(hatching, lines);  // the feature lines on top
  EXPECT_NE(svg.find("viewBox=\"0 0 20 10\""), std::string::npos);
  EXPECT_NE(svg.find("<circle cx=\"11\" cy=\"5\" r=\"2\"/>"), std::string::npos);
  EXPECT_NE(svg.find("stroke-width=\"1.25\" points=\"0,1 20,1\""), std::string::npos);
  EXPECT_NE(svg.find("#123456"), std::string::npos);
  size_t circles = 0;
  for (size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(circles, 2u);
}

// The paper leaves with --paper none or the layers' choice, and any layer can be left
// out; on a sheet the viewBox reaches the sheet's edges around the picture.
TEST(VectorSvg, LayersAndSheet) {
  hedcut::vector::Scene s;
  s.width = 20;
  s.height = 10;
  s.dots = {{5.0f, 5.0f, 1.5f}};
  s.hatching = {{{{0.0f, 1.0f}, {20.0f, 1.0f}}, 1.25f}};
  hedcut::PipelineParams p;
  p.paperNone = true;
  EXPECT_EQ(hedcut::vector::toSvg(s, p).find("<rect"), std::string::npos);
  p.paperNone = false;
  const std::string some = hedcut::vector::toSvg(s, p, {}, {.paper = false, .dots = true, .hatching = false, .lines = true});
  EXPECT_EQ(some.find("<rect"), std::string::npos);
  EXPECT_EQ(some.find("id=\"hatching\""), std::string::npos);
  EXPECT_EQ(some.find("<polyline"), std::string::npos);
  EXPECT_NE(some.find("<circle"), std::string::npos);
  // A 100 x 50 mm picture on a 200 x 100 mm sheet, its corner at (50, 25) mm: 5 mm a pixel.
  hedcut::vector::Page sheet{20, 10, 100, 50, 200, 100, 50, 25};
  const std::string on = hedcut::vector::toSvg(s, p, sheet);
  EXPECT_NE(on.find("width=\"200mm\" height=\"100mm\" viewBox=\"-10 -5 40 20\""), std::string::npos) << on.substr(0, 300);
  EXPECT_NE(on.find("<rect x=\"-10\" y=\"-5\" width=\"40\" height=\"20\""), std::string::npos);
}

// A line's centre, stroked at its width: a bar 5 px wide is one stroke along its middle,
// about 5 px wide; a ring is one closed stroke round its middle; a blank map none.
TEST(VectorCentreline, TracesTheRidgeAtTheLinesWidth) {
  cv::Mat bar(40, 60, CV_32FC1, cv::Scalar(1.0f));
  bar(cv::Rect(10, 18, 40, 5)).setTo(0.0f);  // rows 18..22: centre y = 20.5
  const auto strokes = hedcut::vector::centrelines(bar);
  ASSERT_EQ(strokes.size(), 1u);
  const auto& p = strokes[0].points;
  ASSERT_GT(p.size(), 20u);
  for (const auto& q : p) EXPECT_NEAR(q.y, 20.5f, 0.6f);
  EXPECT_NEAR(strokes[0].width, 5.0f, 1.0f);
  const float length = std::abs(p.back().x - p.front().x);
  EXPECT_GT(length, 30.0f);
  EXPECT_LT(length, 41.0f);
  cv::Mat ring(60, 60, CV_32FC1, cv::Scalar(1.0f));
  cv::circle(ring, {30, 30}, 20, cv::Scalar(0.0f), 3);
  const auto loops = hedcut::vector::centrelines(ring);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_LT(cv::norm(loops[0].points.front() - loops[0].points.back()), 1e-3);
  for (const auto& q : loops[0].points) EXPECT_NEAR(cv::norm(q - cv::Point2f(30.5f, 30.5f)), 20.0, 1.5);
  EXPECT_TRUE(hedcut::vector::centrelines(cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f))).empty());
}

// --- pen-plotter order and pens (vector/plot.h) ------------------------------------------

namespace hedcut {
namespace {

// A scene of n dots and m short strokes at pseudo-random places (a fixed LCG, so the
// test is the same every run), in the given (scan) order.
vector::Scene scatteredScene(int n, int m, unsigned seed) {
  vector::Scene s;
  s.width = 400;
  s.height = 300;
  auto next = [&]() {
    seed = seed * 1664525u + 1013904223u;
    return static_cast<float>(seed >> 8) / 16777216.0f;
  };
  for (int i = 0; i < n; ++i) s.dots.emplace_back(next() * 400.0f, next() * 300.0f, 2.0f);
  for (int i = 0; i < m; ++i) {
    const cv::Point2f a(next() * 400.0f, next() * 300.0f);
    s.hatching.push_back({{a, a + cv::Point2f(next() * 20.0f - 10.0f, next() * 20.0f - 10.0f)}, 1.5f});
  }
  return s;
}

}  // namespace

// The order never lengthens the pen-up travel, on scattered shapes, on shapes already in
// a good order (a row-by-row scan: nothing to gain there but it must not lose), and on one
// shape; the reported travel is the scene's.
TEST(VectorPlot, OrderNeverMakesTheTravelLonger) {
  for (unsigned seed : {1u, 2u, 3u}) {
    vector::Scene s = scatteredScene(2000, 300, seed);
    const double before = vector::penUpTravel(s);
    const auto report = vector::orderForPlotter(s);
    const double after = vector::penUpTravel(s);
    double sumBefore = 0, sumAfter = 0;
    for (const auto& r : report) sumBefore += r.before, sumAfter += r.after;
    EXPECT_NEAR(sumBefore, before, 1e-3 * before);
    EXPECT_NEAR(sumAfter, after, 1e-3 * before);
    EXPECT_LE(after, before);
    // Scattered points: a good tour is several times shorter than the given order.
    EXPECT_LT(after, 0.25 * before) << "seed " << seed;
    EXPECT_EQ(s.dots.size(), 2000u);
    EXPECT_EQ(s.hatching.size(), 300u);
  }
  vector::Scene grid;
  grid.width = grid.height = 100;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) grid.dots.emplace_back(10.0f * (y % 2 ? 9 - x : x) + 5.0f, 10.0f * y + 5.0f, 2.0f);
  const double snake = vector::penUpTravel(grid);
  vector::orderForPlotter(grid);
  EXPECT_LE(vector::penUpTravel(grid), snake + 1e-3);
  vector::Scene one;
  one.dots.emplace_back(3.0f, 4.0f, 1.0f);
  vector::orderForPlotter(one);
  EXPECT_DOUBLE_EQ(vector::penUpTravel(one), 5.0);
}

// Ordering moves and reverses strokes, and loses none.
TEST(VectorPlot, OrderKeepsEveryShapeAndReversesStrokes) {
  vector::Scene s = scatteredScene(0, 200, 7);
  std::vector<std::pair<cv::Point2f, cv::Point2f>> ends;
  for (const auto& p : s.hatching) ends.emplace_back(p.points.front(), p.points.back());
  vector::orderForPlotter(s);
  // Every stroke is still there, drawn one way or the other.
  for (const auto& [a, b] : ends) {
    const bool found = std::any_of(s.hatching.begin(), s.hatching.end(), [&](const vector::Polyline& p) {
      return (p.points.front() == a && p.points.back() == b) || (p.points.front() == b && p.points.back() == a);
    });
    EXPECT_TRUE(found);
  }
}

// Strokes of one width whose ends meet within the tolerance become one, the second
// reversed where its end is the near one; other widths and farther ends stay apart, and
// no point is lost.
TEST(VectorPlot, MergeJoinsStrokesWhoseEndsMeet) {
  using vector::Polyline;
  std::vector<Polyline> s{
      {{{0, 0}, {10, 0}}, 1.0f},
      {{{20, 0}, {10.4f, 0.2f}}, 1.0f},  // its end meets the first's end: joined reversed
      {{{20.5f, 0}, {30, 0}}, 1.0f},     // then its start meets that one's end
      {{{30.2f, 0}, {40, 0}}, 2.0f},     // another width: apart
      {{{0, 5}, {10, 5}}, 1.0f},         // 5 px away: apart
  };
  const size_t points = 10;
  EXPECT_EQ(vector::mergeStrokes(s, 0.75f), 2u);
  ASSERT_EQ(s.size(), 3u);
  size_t total = 0;
  for (const auto& p : s) total += p.points.size();
  EXPECT_EQ(total, points);
  const Polyline& joined = s[0];
  ASSERT_EQ(joined.points.size(), 6u);
  EXPECT_EQ(joined.points.front(), cv::Point2f(0, 0));
  EXPECT_EQ(joined.points[2], cv::Point2f(10.4f, 0.2f));
  EXPECT_EQ(joined.points.back(), cv::Point2f(30, 0));
  EXPECT_FLOAT_EQ(s[1].width, 2.0f);
  std::vector<Polyline> again = {{{{0, 0}, {10, 0}}, 1.0f}, {{{20, 0}, {10.4f, 0.2f}}, 1.0f}};
  EXPECT_EQ(vector::mergeStrokes(again, 0.1f), 0u);  // beyond the tolerance
  // Runs whose width varies along them: joined where the widths at the meeting ends agree,
  // their widths carried along (reversed with a reversed run); a run of one width apart.
  std::vector<Polyline> runs{
      {{{0, 0}, {10, 0}}, 1.5f, {1.0f, 2.0f}},
      {{{20, 0}, {10.2f, 0}}, 2.5f, {3.0f, 2.1f}},  // its end meets the first's: reversed
      {{{20.3f, 0}, {30, 0}}, 1.5f, {1.0f, 2.0f}},  // its start is 1 px narrower than 3.0
      {{{30.2f, 0}, {40, 0}}, 2.0f},                // one width: apart
  };
  EXPECT_EQ(vector::mergeStrokes(runs, 0.75f), 1u);
  ASSERT_EQ(runs.size(), 3u);
  ASSERT_EQ(runs[0].points.size(), 4u);
  ASSERT_EQ(runs[0].widths.size(), 4u);
  EXPECT_EQ(runs[0].widths, (std::vector<float>{1.0f, 2.0f, 2.1f, 3.0f}));
  EXPECT_EQ(runs[0].points.back(), cv::Point2f(20, 0));
  EXPECT_FLOAT_EQ(runs[0].width, 2.025f);
}

// A closed stroke and a line loop begin where the pen arrives; the counts add up.
TEST(VectorPlot, ReloopStartsClosedShapesWhereThePenArrives) {
  vector::Scene s;
  s.width = s.height = 100;
  s.dotStrokes = {{{{10, 10}, {20, 10}}, 1.0f},                                     // ends at (20, 10)
                  {{{30, 30}, {40, 30}, {40, 40}, {30, 40}, {30, 30}}, 1.0f}};  // closed
  s.lineLoops = {{{60, 60}, {70, 60}, {70, 70}, {60, 60}}};
  const vector::PenStats before = vector::penStats(s);
  EXPECT_EQ(before.penDowns, 3u);
  vector::reloop(s);
  const auto& ring = s.dotStrokes[1].points;
  ASSERT_EQ(ring.size(), 5u);
  EXPECT_EQ(ring.front(), cv::Point2f(30, 30));  // nearest (20, 10) already
  EXPECT_EQ(ring.back(), ring.front());
  vector::Scene t = s;
  t.dotStrokes[0].points = {{10, 10}, {45, 45}};  // now (40, 40) is nearest
  vector::reloop(t);
  EXPECT_EQ(t.dotStrokes[1].points.front(), cv::Point2f(40, 40));
  EXPECT_EQ(t.dotStrokes[1].points.back(), cv::Point2f(40, 40));
  EXPECT_EQ(t.dotStrokes[1].points.size(), 5u);
  const vector::PenStats after = vector::penStats(t);
  EXPECT_EQ(after.penDowns, 3u);
  EXPECT_NEAR(after.downLength, std::sqrt(2.0) * 35 + 40 + (10 + 10 + std::sqrt(200.0)), 1e-3);
}

// The single-line style: every dot's centre on one stroke, in an order shorter than the
// given one; with loops each dot wider than the stroke is a closed loop round its centre
// at its radius less half the stroke; without, the centres alone.
TEST(VectorPlot, SingleLineDotsVisitsEveryCentreOnce) {
  vector::Scene s = scatteredScene(300, 0, 5);
  const std::vector<cv::Vec3f> dots = s.dots;
  double given = 0.0;
  for (size_t i = 1; i < dots.size(); ++i) given += cv::norm(cv::Point2f(dots[i][0], dots[i][1]) - cv::Point2f(dots[i - 1][0], dots[i - 1][1]));
  vector::Scene bare = s;
  vector::singleLineDots(bare, 1.0f, false);
  ASSERT_TRUE(bare.dots.empty());
  ASSERT_EQ(bare.dotStrokes.size(), 1u);
  const auto& path = bare.dotStrokes[0].points;
  ASSERT_EQ(path.size(), dots.size());
  for (const cv::Vec3f& d : dots)
    EXPECT_NE(std::find(path.begin(), path.end(), cv::Point2f(d[0], d[1])), path.end());
  double tour = 0.0;
  for (size_t i = 1; i < path.size(); ++i) tour += cv::norm(path[i] - path[i - 1]);
  EXPECT_LT(tour, 0.5 * given);
  vector::Scene looped = s;
  vector::singleLineDots(looped, 1.0f, true);
  ASSERT_EQ(looped.dotStrokes.size(), 1u);
  EXPECT_GT(looped.dotStrokes[0].points.size(), 10 * dots.size());  // loops of many points
  EXPECT_FLOAT_EQ(looped.dotStrokes[0].width, 1.0f);
}

// The ink budget: dark dots that ink most of a dark patch are trimmed until the patch's
// ink is at most the cap, as the pen draws them; light areas and a cap already kept are
// left alone.
TEST(VectorPlot, CapInkTrimsTheDarkShapesToTheBudget) {
  vector::Scene s;
  s.width = 60;
  s.height = 30;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 10; ++x) s.dots.emplace_back(3.0f + 6.0f * x, 3.0f + 6.0f * y, 3.2f);  // merged, nearly solid
  cv::Mat tone(30, 60, CV_32FC1, cv::Scalar(0.9f));
  tone(cv::Rect(0, 0, 30, 30)).setTo(0.05f);  // the left half dark
  const auto pen = [](vector::Scene& sc) { vector::applyPen(sc, vector::DotStyle::Circle, 1.0f); };
  vector::Scene kept = s;
  EXPECT_DOUBLE_EQ(vector::capInk(kept, tone, 1.0, pen), 1.0);
  const double full = vector::inkShare(kept, tone).dark;
  EXPECT_GT(full, 0.8);
  EXPECT_NEAR(vector::inkShare(kept, tone).area, 0.5, 0.02);
  vector::Scene capped = s;
  const double k = vector::capInk(capped, tone, 0.6, pen);
  EXPECT_LT(k, 1.0);
  EXPECT_GT(k, 0.2);
  const double after = vector::inkShare(capped, tone).dark;
  EXPECT_LE(after, 0.6);
  EXPECT_GT(after, 0.5);  // as much as the budget allows, to the bisection's step
  EXPECT_TRUE(capped.dots.empty());  // drawn by the pen
  // The light half's dots keep their size: its ink is unchanged.
  cv::Mat light = 1.0f - tone;
  light.setTo(0.05f, tone > 0.5f);
  light.setTo(0.9f, tone < 0.5f);
  EXPECT_NEAR(vector::inkShare(capped, light).dark, vector::inkShare(kept, light).dark, 0.01);
}

// A pen of width w covers each dot's disc: the strokes drawn (cairo) ink the same area
// as the filled circles within 15 % for every style, and a dot smaller than the pen is
// one touch of it.
TEST(VectorPlot, PenStylesCoverTheDots) {
  for (auto style : {vector::DotStyle::Circle, vector::DotStyle::Spiral, vector::DotStyle::Hatch}) {
    vector::Scene filled;
    filled.width = 200;
    filled.height = 60;
    for (int i = 0; i < 5; ++i) filled.dots.emplace_back(20.0f + 40.0f * i, 30.0f, 4.0f + 3.0f * i);
    vector::Scene pen = filled;
    vector::applyPen(pen, style, 1.0f);
    EXPECT_TRUE(pen.dots.empty());
    EXPECT_GE(pen.dotStrokes.size(), 5u);
    const double a = cv::sum(1.0 - vector::rasterise(filled))[0], b = cv::sum(1.0 - vector::rasterise(pen))[0];
    std::printf("[ pen      ] style %d: ink %.3f of the filled circles\n", static_cast<int>(style), b / a);
    EXPECT_NEAR(b / a, 1.0, 0.15) << "style " << static_cast<int>(style);
  }
  // Hatching runs: strokes of the pen side by side, inking the run's width.
  vector::Scene runs;
  runs.width = 200;
  runs.height = 60;
  for (int i = 0; i < 4; ++i) {
    vector::Polyline pl{{}, 0.6f + 1.3f * static_cast<float>(i)};
    for (int k = 0; k <= 20; ++k)
      pl.points.emplace_back(10.0f + 8.0f * static_cast<float>(k), 10.0f + 12.0f * static_cast<float>(i) + 2.0f * std::sin(0.3f * static_cast<float>(k)));
    runs.hatching.push_back(pl);
  }
  vector::Scene penRuns = runs;
  vector::applyPen(penRuns, vector::DotStyle::Circle, 1.0f);
  EXPECT_EQ(penRuns.hatching.size(), 1u + 2u + 4u + 5u);  // ceil(width / pen) for 0.6, 1.9, 3.2, 4.5
  for (const auto& pl : penRuns.hatching) EXPECT_FLOAT_EQ(pl.width, 1.0f);
  const double runInk = cv::sum(1.0 - vector::rasterise(runs))[0], penInk = cv::sum(1.0 - vector::rasterise(penRuns))[0];
  std::printf("[ pen      ] hatching runs: ink %.3f of the stroked runs'\n", penInk / runInk);
  EXPECT_NEAR(penInk / runInk, 1.0, 0.1);
  vector::Scene tiny;
  tiny.width = tiny.height = 10;
  tiny.dots.emplace_back(5.0f, 5.0f, 0.3f);
  vector::applyPen(tiny, vector::DotStyle::Spiral, 1.0f);
  ASSERT_EQ(tiny.dotStrokes.size(), 1u);
  EXPECT_EQ(tiny.dotStrokes[0].points.size(), 1u);
}

// --- output size (still/output_size.h) ---------------------------------------------------

TEST(OutputSize, ResolvesPixelsAndPages) {
  using still::OutputSizeOptions;
  auto r = still::resolveOutputSize(400, 300, OutputSizeOptions{.width = 1200}, false);
  EXPECT_EQ(r.width, 1200);
  EXPECT_EQ(r.height, 900);
  EXPECT_DOUBLE_EQ(r.scale, 3.0);
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.width = 1200, .height = 600}, false);  // fits inside
  EXPECT_EQ(r.width, 800);
  EXPECT_EQ(r.height, 600);
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.dpi = 254, .printSize = "10cm"}, false);
  EXPECT_EQ(r.width, 1000);  // 100 mm at 10 px/mm
  EXPECT_EQ(r.height, 750);
  EXPECT_DOUBLE_EQ(r.heightMm, 75.0);
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.printSize = "200x100mm"}, true);  // a page: pixels kept
  EXPECT_EQ(r.width, 400);
  EXPECT_NEAR(r.widthMm, 133.33, 0.01);
  EXPECT_DOUBLE_EQ(r.heightMm, 100.0);
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.printSize = "4in"}, false);  // 300 dpi by default
  EXPECT_EQ(r.width, 1200);
  EXPECT_NEAR(still::penWidthInputPx(OutputSizeOptions{.printSize = "4in", .penWidth = "0.254mm"}, r, 400), 1.0, 1e-4);
  EXPECT_NEAR(still::penWidthInputPx(OutputSizeOptions{.penWidth = "3"}, r, 400), 1.0, 1e-6);  // output px
  // A named sheet as the print size: the largest inside it, the sheet turned to the picture.
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.printSize = "a4"}, true);
  EXPECT_DOUBLE_EQ(r.widthMm, 280.0);  // landscape A4 is 297 x 210: the height limits
  EXPECT_DOUBLE_EQ(r.heightMm, 210.0);
  r = still::resolveOutputSize(300, 400, OutputSizeOptions{.printSize = "A4"}, true);
  EXPECT_DOUBLE_EQ(r.widthMm, 210.0);  // portrait: the width limits
  EXPECT_DOUBLE_EQ(r.heightMm, 280.0);
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.dpi = 100, .printSize = "Letter"}, false);
  EXPECT_EQ(r.width, 1100);  // 279.4 mm at 100 dpi: 11 in
}

// A page: the picture centred inside the margins, its aspect kept; turned with landscape;
// a print size is the picture's own and must fit.
TEST(OutputSize, PagesCentreThePicture) {
  using still::OutputSizeOptions;
  auto r = still::resolveOutputSize(400, 300, OutputSizeOptions{.page = "A4"}, true);
  EXPECT_DOUBLE_EQ(r.sheetWidthMm, 210.0);
  EXPECT_DOUBLE_EQ(r.sheetHeightMm, 297.0);
  EXPECT_DOUBLE_EQ(r.widthMm, 190.0);  // 10 mm margins, the width limits
  EXPECT_DOUBLE_EQ(r.heightMm, 142.5);
  EXPECT_DOUBLE_EQ(r.offsetXMm, 10.0);
  EXPECT_DOUBLE_EQ(r.offsetYMm, (297.0 - 142.5) / 2);
  r = still::resolveOutputSize(300, 400, OutputSizeOptions{.page = "a4", .margin = "2cm", .landscape = true}, true);
  EXPECT_DOUBLE_EQ(r.sheetWidthMm, 297.0);
  EXPECT_DOUBLE_EQ(r.heightMm, 170.0);  // 210 - 40, the height limits
  EXPECT_DOUBLE_EQ(r.widthMm, 127.5);
  EXPECT_DOUBLE_EQ(r.offsetYMm, 20.0);
  r = still::resolveOutputSize(400, 300, OutputSizeOptions{.printSize = "10cm", .page = "8.5x11in"}, true);
  EXPECT_DOUBLE_EQ(r.widthMm, 100.0);
  EXPECT_NEAR(r.sheetWidthMm, 215.9, 1e-9);
  EXPECT_NEAR(r.offsetXMm, (215.9 - 100.0) / 2, 1e-9);
  auto refused = [](const OutputSizeOptions& o, bool vector = true) {
    try {
      still::resolveOutputSize(400, 300, o, vector);
    } catch (const still::OutputSizeError& e) {
      return e.field;
    }
    return std::string("none");
  };
  EXPECT_EQ(refused({.page = "B9"}), "size.page");
  EXPECT_EQ(refused({.page = "A4"}, false), "size.page");  // a raster
  EXPECT_EQ(refused({.margin = "1cm"}), "size.margin");     // no page
  EXPECT_EQ(refused({.landscape = true}), "size.landscape");
  EXPECT_EQ(refused({.page = "A5", .margin = "80mm"}), "size.margin");
  EXPECT_EQ(refused({.printSize = "20cm", .page = "A5"}), "size.printSize");  // does not fit
}

TEST(OutputSize, BadSizesNameTheirField) {
  using still::OutputSizeOptions;
  auto option = [](const OutputSizeOptions& o) {
    try {
      const auto r = still::resolveOutputSize(400, 300, o, false);
      still::penWidthInputPx(o, r, 400);
    } catch (const still::OutputSizeError& e) {
      return e.field;
    }
    return std::string("none");
  };
  EXPECT_EQ(option({.printSize = "10"}), "size.printSize");       // no unit
  EXPECT_EQ(option({.printSize = "10furlongs"}), "size.printSize");
  EXPECT_EQ(option({.printSize = "-3cm"}), "size.printSize");
  EXPECT_EQ(option({.dpi = 300}), "size.dpi");                      // no print size
  EXPECT_EQ(option({.width = 100, .dpi = 300, .printSize = "1in"}), "size.dpi");
  EXPECT_EQ(option({.penWidth = "0.3mm"}), "size.penWidth");       // mm without a print size
  EXPECT_EQ(option({.penWidth = "0"}), "size.penWidth");
  EXPECT_EQ(option({.printSize = "10cm", .penWidth = "0.3mm"}), "none");
}

}  // namespace hedcut
