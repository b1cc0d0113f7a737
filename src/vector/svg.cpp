#include "vector/svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "core/grid_math.h"
#include "pipeline/pipeline.h"
#include "vector/draw.h"

namespace hedcut::vector {
namespace {

float wrapHalf(float v, float d) { return v - d * std::floor(v / d + 0.5f); }

// Marching squares over the cells of pixel centres: `cell(x, y, v)` fills the values at
// (x, y), (x + 1, y), (x + 1, y + 1), (x, y + 1) and returns false to skip the cell. The
// segments are chained through their shared end points.
using CellValues = std::function<bool(int, int, float*)>;

std::vector<std::vector<cv::Point2f>> trace(int w, int h, float level, const CellValues& cell) {
  std::vector<std::pair<cv::Point2f, cv::Point2f>> segs;
  const cv::Point2f corner[4] = {{0.5f, 0.5f}, {1.5f, 0.5f}, {1.5f, 1.5f}, {0.5f, 1.5f}};
  float v[4];
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      if (!cell(x, y, v)) continue;
      int mask = 0;
      for (int k = 0; k < 4; ++k)
        if (v[k] > level) mask |= 1 << k;
      if (mask == 0 || mask == 15) continue;
      const cv::Point2f o(static_cast<float>(x), static_cast<float>(y));
      auto at = [&](int e) {  // the crossing on edge e, from corner e to corner e + 1
        const int a = e, b = (e + 1) % 4;
        const float t = (level - v[a]) / (v[b] - v[a]);
        return o + corner[a] + t * (corner[b] - corner[a]);
      };
      std::vector<int> edges;
      for (int e = 0; e < 4; ++e)
        if (((mask >> e) & 1) != ((mask >> ((e + 1) % 4)) & 1)) edges.push_back(e);
      if (edges.size() == 2) {
        segs.emplace_back(at(edges[0]), at(edges[1]));
      } else {  // a saddle: the mean decides which corners join
        const bool centreAbove = (v[0] + v[1] + v[2] + v[3]) * 0.25f > level;
        const bool c0Above = v[0] > level;
        if (centreAbove == c0Above) {
          segs.emplace_back(at(0), at(1));
          segs.emplace_back(at(2), at(3));
        } else {
          segs.emplace_back(at(3), at(0));
          segs.emplace_back(at(1), at(2));
        }
      }
    }
  // Chain: end points meet exactly where two cells share an edge (both interpolate the
  // same two values), up to rounding.
  auto key = [](cv::Point2f p) {
    return (static_cast<long long>(std::lround(p.x * 1024.0f)) << 32) ^ static_cast<long long>(std::lround(p.y * 1024.0f));
  };
  std::unordered_multimap<long long, size_t> ends;
  for (size_t i = 0; i < segs.size(); ++i) {
    ends.emplace(key(segs[i].first), i);
    ends.emplace(key(segs[i].second), i);
  }
  std::vector<char> used(segs.size(), 0);
  auto next = [&](cv::Point2f p, size_t from) -> long {
    auto [lo, hi] = ends.equal_range(key(p));
    for (auto it = lo; it != hi; ++it)
      if (it->second != from && !used[it->second]) return static_cast<long>(it->second);
    return -1;
  };
  std::vector<std::vector<cv::Point2f>> out;
  for (size_t i = 0; i < segs.size(); ++i) {
    if (used[i]) continue;
    used[i] = 1;
    std::vector<cv::Point2f> line{segs[i].first, segs[i].second};
    for (int dir = 0; dir < 2; ++dir) {  // grow from the back, then from the front
      size_t cur = i;
      for (;;) {
        const cv::Point2f tip = line.back();
        const long j = next(tip, cur);
        if (j < 0) break;
        used[static_cast<size_t>(j)] = 1;
        const auto& s = segs[static_cast<size_t>(j)];
        line.push_back(key(s.first) == key(tip) ? s.second : s.first);
        cur = static_cast<size_t>(j);
      }
      std::reverse(line.begin(), line.end());
    }
    out.push_back(std::move(line));
  }
  return out;
}

// Points bucketed in square cells of `cell` px, for the neighbours within two cells of a
// place: the Voronoi assignment and the circles' overlaps both ask that.
class PointBuckets {
 public:
  PointBuckets(int w, int h, float cell)
      : cell_(cell),
        gw_(static_cast<int>(static_cast<float>(w) / cell) + 1),
        gh_(static_cast<int>(static_cast<float>(h) / cell) + 1),
        b_(static_cast<size_t>(gw_) * static_cast<size_t>(gh_)) {}
  void add(cv::Point2f p, int id) { b_[index(bucketOf(p))].push_back(id); }
  // f(id) for every point in the 5 x 5 buckets about p.
  template <class F>
  void near(cv::Point2f p, F&& f) const {
    const cv::Point2i c = bucketOf(p);
    for (int j = c.y - 2; j <= c.y + 2; ++j)
      for (int i = c.x - 2; i <= c.x + 2; ++i) {
        if (i < 0 || j < 0 || i >= gw_ || j >= gh_) continue;
        for (int id : b_[index({i, j})]) f(id);
      }
  }

 private:
  cv::Point2i bucketOf(cv::Point2f p) const {
    return {std::clamp(static_cast<int>(p.x / cell_), 0, gw_ - 1), std::clamp(static_cast<int>(p.y / cell_), 0, gh_ - 1)};
  }
  size_t index(cv::Point2i c) const { return static_cast<size_t>(c.y) * static_cast<size_t>(gw_) + static_cast<size_t>(c.x); }
  float cell_;
  int gw_, gh_;
  std::vector<std::vector<int>> b_;
};

float bilinear(const cv::Mat& m, cv::Point2f p) {
  const float x = std::clamp(p.x - 0.5f, 0.0f, static_cast<float>(m.cols - 1));
  const float y = std::clamp(p.y - 0.5f, 0.0f, static_cast<float>(m.rows - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const int x1 = std::min(x0 + 1, m.cols - 1), y1 = std::min(y0 + 1, m.rows - 1);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  return (1 - fy) * ((1 - fx) * m.at<float>(y0, x0) + fx * m.at<float>(y0, x1)) +
         fy * ((1 - fx) * m.at<float>(y1, x0) + fx * m.at<float>(y1, x1));
}

// Drops the points of a run that a straight segment between their neighbours, its width
// interpolated along it, reproduces within `tol` px in place and in width: the trace has
// a point at every pixel edge it crosses, where a stroke needs few.
void simplifyRun(Polyline& run, float tol) {
  const size_t n = run.points.size();
  if (n < 3 || !run.variesInWidth()) return;
  constexpr size_t kSpan = 64;  // the longest segment tried, in points
  auto fits = [&](size_t a, size_t b) {
    const cv::Point2f pa = run.points[a], ab = run.points[b] - pa;
    const float len2 = ab.dot(ab);
    for (size_t k = a + 1; k < b; ++k) {
      const cv::Point2f v = run.points[k] - pa;
      const float t = len2 > 1e-12f ? std::clamp(v.dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
      const cv::Point2f off = v - t * ab;
      if (off.dot(off) > tol * tol) return false;
      const float wk = run.widths[a] + t * (run.widths[b] - run.widths[a]);
      if (std::abs(wk - run.widths[k]) > tol) return false;
    }
    return true;
  };
  std::vector<cv::Point2f> points{run.points[0]};
  std::vector<float> widths{run.widths[0]};
  for (size_t a = 0; a + 1 < n;) {
    size_t b = a + 1;
    while (b + 1 < n && b + 1 - a <= kSpan && fits(a, b + 1)) ++b;
    points.push_back(run.points[b]);
    widths.push_back(run.widths[b]);
    a = b;
  }
  run.points = std::move(points);
  run.widths = std::move(widths);
}

// The outlines of a line map at half ink, the map padded with paper so that lines at the
// border close too; each closed one smoothed.
std::vector<std::vector<cv::Point2f>> lineOutlines(const cv::Mat& lineMap) {
  cv::Mat padded;
  cv::copyMakeBorder(lineMap, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(1.0f));
  std::vector<std::vector<cv::Point2f>> out;
  for (auto& loop : isolines(padded, 0.5f)) {
    for (auto& p : loop) p -= cv::Point2f(1.0f, 1.0f);
    if (loop.size() < 3) continue;
    if (isClosedPolyline(loop)) smoothPolyline(loop);
    out.push_back(std::move(loop));
  }
  return out;
}

// The largest circle the tone fit draws, in spacings: past it a dot would cover its
// neighbours' cells.
constexpr float kMaxDotRadius = 0.75f;

// A dot at each local maximum of `shortfall` (the raster's blurred ink less the scene's)
// of `least` or more, keeping those at least d from a larger one, of the area the
// shortfall asks over a d x d cell.
void addHoleDots(Scene& scene, const cv::Mat& shortfall, float d, float least) {
  struct Peak {
    float v;
    int x, y;
  };
  std::vector<Peak> peaks;
  const int w = shortfall.cols, h = shortfall.rows;
  for (int y = 1; y + 1 < h; ++y)
    for (int x = 1; x + 1 < w; ++x) {
      const float v = shortfall.at<float>(y, x);
      if (v < least) continue;
      bool top = true;
      for (int j = -1; j <= 1 && top; ++j)
        for (int i = -1; i <= 1; ++i)
          if ((i || j) && shortfall.at<float>(y + j, x + i) > v) top = false;
      if (top) peaks.push_back({v, x, y});
    }
  std::sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) { return a.v > b.v; });
  std::vector<cv::Point2f> kept;
  PointBuckets buckets(w, h, d);
  for (const Peak& p : peaks) {
    const cv::Point2f c(static_cast<float>(p.x) + 0.5f, static_cast<float>(p.y) + 0.5f);
    bool near = false;
    buckets.near(c, [&](int k) { near = near || cv::norm(kept[static_cast<size_t>(k)] - c) < d; });
    if (near) continue;
    buckets.add(c, static_cast<int>(kept.size()));
    kept.push_back(c);
    scene.dots.push_back({c.x, c.y, std::min(d * std::sqrt(std::min(p.v, 1.0f) / static_cast<float>(CV_PI)), kMaxDotRadius * d)});
  }
}

// The shapes' sizes fitted to the raster renderer's tone. The circles and strokes sized
// above agree with the raster over flat tone, but not where the grid is deformed: at
// dark, merged dots and lattice defects the raster's per-pixel test inks what separate
// circles leave as paper, and where dots meet hatching the two overlap. So the scene is
// drawn (cairo, as librsvg would), both it and the raster blurred at d/2, and each
// circle's area and each run's ink at each of its points scaled by the ratio of the
// raster's local ink to the scene's there; several rounds, since overlapping shapes share
// their gain. The shapes never move here (extractScene placed each dot at its cell's ink).
//
// The feature lines take part too. The raster draws a line as its map's grey (the minimum
// of it and the primitives); an outline at half ink has the map's shape but not its ink:
// a faint line's map never reaches one half, and a soft edge or ink already under a line
// makes one outline too wide, another too narrow. So each round the map (`lineMap`, empty:
// no lines) is shifted by the ratio and its outlines traced again.
//
// Where the lattice breaks (no intersection for a dot, no zero set for a run: a defect in
// a dark patch) no shape is within reach of the raster's ink, and the rounds cannot close
// the gap. After the second and fourth rounds, a dot is added at each place the scene
// still lacks kHoleInk or more of the raster's ink (local maxima of the shortfall, at
// least d apart), sized to the ink missing over a cell, and the rounds go on over every
// shape (docs/vector.md).
void fitTone(Scene& scene, const cv::Mat& render, const cv::Mat& lineMap, float d, bool along) {
  cv::Mat lineShift, paper;  // what the line map is shifted by before its outlines are traced
  if (!lineMap.empty()) {
    lineShift = cv::Mat::zeros(lineMap.size(), CV_32F);
    paper = lineMap >= 0.999f;  // stays paper whatever the shift
  }
  const double sigma = 0.5 * d;
  cv::Mat targetInk = 1.0 - render, target;
  cv::GaussianBlur(targetInk, target, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
  constexpr float kFloor = 0.01f;  // ink below which paper is paper: no ratio of noise
  constexpr float kHoleInk = 0.04f;
  constexpr int kRounds = 8;
  std::array<cv::Point2f, 8> rim;  // unit steps to eight points on a circle's rim
  for (size_t k = 0; k < rim.size(); ++k) {
    const float a = static_cast<float>(k) * static_cast<float>(CV_PI) / 4.0f;
    rim[k] = {std::cos(a), std::sin(a)};
  }
  for (int round = 0; round < kRounds; ++round) {
    cv::Mat inkNow = 1.0 - rasterise(scene), now;
    cv::GaussianBlur(inkNow, now, cv::Size(), sigma, sigma, cv::BORDER_REFLECT);
    if (round == 2 || round == 4) addHoleDots(scene, target - now, d, kHoleInk);
    cv::Mat ratio = (target + kFloor) / (now + kFloor);
    if (!lineMap.empty() && round + 1 < kRounds) {
      // The lines' outlines follow the ratio too: the map lowered where the scene lacks
      // ink (a wider outline), raised where it has too much, by the ratio's distance
      // from one a round, within [-0.3, 0.15] in all (a line is thinned by less than
      // it is widened, so that a faint one is not lost), and traced again.
      cv::Mat r = cv::min(cv::max(ratio, 0.5f), 2.0f);
      lineShift -= r - 1.0f;
      lineShift = cv::min(cv::max(lineShift, -0.3f), 0.15f);
      cv::Mat shifted = cv::min(cv::max(lineMap + lineShift, 0.0f), 1.0f);
      lineMap.copyTo(shifted, paper);
      scene.lineLoops = lineOutlines(shifted);
    }
    auto ratioAt = [&](cv::Point2f p) { return std::clamp(bilinear(ratio, p), 0.5f, 2.0f); };
    // A circle's gain is the ratio over its footprint (its centre and eight points on its
    // rim), not at its centre alone: a dot beside a tone edge or a line, which the raster
    // draws cut off where the tone lightens, shrinks instead of spilling across it.
    for (cv::Vec3f& c : scene.dots) {
      const cv::Point2f centre(c[0], c[1]);
      float f = ratioAt(centre);
      for (const cv::Point2f& u : rim) f += ratioAt(centre + c[2] * u) / static_cast<float>(rim.size());
      c[2] = std::min(c[2] * std::sqrt(0.5f * f), kMaxDotRadius * d);
    }
    // Each point of a run takes the ratio where it lies, so that the run's strip widens
    // and narrows with the raster's along it.
    for (Polyline& pl : scene.hatching) {
      for (size_t i = 0; i < pl.points.size(); ++i) {
        const float f = ratioAt(pl.points[i]);
        float& wi = pl.widths[i];
        // A run's family and the crossing one ink 1 - (1 - h/d)^2 together; scale that.
        // Along the flow, one family inks h/d.
        if (along) {
          wi = d * std::clamp(wi / d * f, 0.0f, 0.99f);
        } else {
          const float a = 1.0f - wi / d;
          const float ink = std::clamp((1.0f - a * a) * f, 0.0f, 0.99f);
          wi = d * (1.0f - std::sqrt(1.0f - ink));
        }
      }
      pl.meanOfWidths();
    }
  }
}

// The bytes a line path's `d` holds at most before it is split (toSvg), about 16 a point.
// libxml2 (which librsvg and Inkscape read with) stops at 10 MB of input it has not let
// go of, and after elements of 500 KB or more it lets go of too little: a layer of such
// paths failed ("Huge input lookup") past 10 MB, one of 200 KB paths read at 55 MB.
constexpr size_t kMaxPathBytes = 100'000;

// The loops' indices in groups of at most `points` points (0: one group of all), a loop
// whose bounds lie inside another's always in that one's group (found by union over a grid
// of 64 px cells: a loop's container covers the cell of its bounds' centre). In the
// loops' order within a group, the groups in the order of their first loop.
std::vector<std::vector<size_t>> loopGroups(const std::vector<std::vector<cv::Point2f>>& loops, size_t points) {
  const size_t n = loops.size();
  std::vector<std::vector<size_t>> out;
  if (n == 0) return out;
  if (points == 0) {
    out.emplace_back(n);
    for (size_t i = 0; i < n; ++i) out[0][i] = i;
    return out;
  }
  std::vector<cv::Rect2f> box(n);
  for (size_t i = 0; i < n; ++i) {
    float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
    for (const cv::Point2f& p : loops[i]) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    box[i] = {x0, y0, x1 - x0, y1 - y0};
  }
  std::vector<size_t> parent(n);
  for (size_t i = 0; i < n; ++i) parent[i] = i;
  auto root = [&](size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];  // halving the path as it goes
    return i;
  };
  constexpr float kCell = 64.0f;
  std::unordered_map<long long, std::vector<size_t>> cells;
  auto key = [](long long cx, long long cy) { return (cx << 32) ^ (cy & 0xffffffffLL); };
  for (size_t i = 0; i < n; ++i)
    for (long long cy = static_cast<long long>(std::floor(box[i].y / kCell)); cy <= static_cast<long long>(std::floor((box[i].y + box[i].height) / kCell)); ++cy)
      for (long long cx = static_cast<long long>(std::floor(box[i].x / kCell)); cx <= static_cast<long long>(std::floor((box[i].x + box[i].width) / kCell)); ++cx)
        cells[key(cx, cy)].push_back(i);
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f c(box[i].x + 0.5f * box[i].width, box[i].y + 0.5f * box[i].height);
    const auto it = cells.find(key(static_cast<long long>(std::floor(c.x / kCell)), static_cast<long long>(std::floor(c.y / kCell))));
    if (it == cells.end()) continue;
    for (const size_t j : it->second) {
      if (j == i) continue;
      const cv::Rect2f& a = box[i];
      const cv::Rect2f& b = box[j];
      if (a.x >= b.x && a.y >= b.y && a.x + a.width <= b.x + b.width && a.y + a.height <= b.y + b.height)
        parent[root(i)] = root(j);
    }
  }
  // Whole families, in the order of their first loop, packed into groups of the size.
  std::unordered_map<size_t, std::vector<size_t>> family;
  std::vector<size_t> order;
  for (size_t i = 0; i < n; ++i) {
    auto& f = family[root(i)];
    if (f.empty()) order.push_back(root(i));
    f.push_back(i);
  }
  size_t inGroup = 0;
  for (const size_t r : order) {
    size_t size = 0;
    for (const size_t i : family[r]) size += loops[i].size();
    if (out.empty() || (inGroup > 0 && inGroup + size > points)) {
      out.emplace_back();
      inGroup = 0;
    }
    out.back().insert(out.back().end(), family[r].begin(), family[r].end());
    inGroup += size;
  }
  return out;
}

}  // namespace

std::vector<cv::Point2f> outlineOf(const Polyline& run) {
  const size_t n = run.points.size();
  std::vector<cv::Point2f> left, right;
  if (n < 2) return left;
  const bool closed = isClosedPolyline(run.points), varies = run.variesInWidth();
  auto unit = [](cv::Point2f v) {
    const float len = std::sqrt(v.dot(v));
    return len > 1e-6f ? v * (1.0f / len) : cv::Point2f(0.0f, 0.0f);
  };
  auto normalOf = [&](size_t a, size_t b) {  // of the segment a -> b, to its left
    const cv::Point2f t = unit(run.points[b] - run.points[a]);
    return cv::Point2f(-t.y, t.x);
  };
  left.reserve(n);
  right.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    // The segments either side; a closed run's ends join round the seam.
    cv::Point2f before, after;
    if (i > 0) before = normalOf(i - 1, i);
    else if (closed) before = normalOf(n - 2, 0);
    if (i + 1 < n) after = normalOf(i, i + 1);
    else if (closed) after = normalOf(0, 1);
    if (before.dot(before) == 0.0f) before = after;
    if (after.dot(after) == 0.0f) after = before;
    cv::Point2f m = unit(before + after);
    if (m.dot(m) == 0.0f) m = after;  // a turn back on itself
    // Along the bisector, each side stays half the width from both segments (up to twice
    // the half width at a sharp bend, where a miter would reach far out).
    const float c = std::max(0.5f, m.dot(after));
    const float half = 0.5f * (varies ? run.widths[i] : run.width) / c;
    left.push_back(run.points[i] + half * m);
    right.push_back(run.points[i] - half * m);
  }
  left.insert(left.end(), right.rbegin(), right.rend());
  return left;
}

bool isClosedPolyline(const std::vector<cv::Point2f>& p) { return p.size() > 3 && cv::norm(p.front() - p.back()) < 1e-3; }

void smoothPolyline(std::vector<cv::Point2f>& p) {
  const bool closed = isClosedPolyline(p);
  const size_t n = closed ? p.size() - 1 : p.size();  // the distinct points
  if (n < 3) return;
  std::vector<cv::Point2f> next(p.begin(), p.begin() + static_cast<std::ptrdiff_t>(n));
  for (int pass = 0; pass < 2; ++pass)
    for (const float k : {0.5f, -0.53f}) {
      for (size_t i = 0; i < n; ++i) {
        if (!closed && (i == 0 || i + 1 == n)) continue;
        const cv::Point2f mean = 0.5f * (p[(i + n - 1) % n] + p[(i + 1) % n]);
        next[i] = p[i] + k * (mean - p[i]);
      }
      std::copy(next.begin(), next.end(), p.begin());
      if (closed) p[n] = p[0];
    }
}

std::vector<std::vector<cv::Point2f>> isolines(const cv::Mat& f, float level) {
  CV_Assert(f.type() == CV_32FC1);
  return trace(f.cols, f.rows, level, [&](int x, int y, float* v) {
    v[0] = f.at<float>(y, x);
    v[1] = f.at<float>(y, x + 1);
    v[2] = f.at<float>(y + 1, x + 1);
    v[3] = f.at<float>(y + 1, x);
    return true;
  });
}

Scene extractScene(const SceneInputs& in, const PipelineParams& params) {
  CV_Assert(in.grid.type() == CV_32FC4 && in.field.type() == CV_32FC2 && in.tone.type() == CV_32FC1 &&
            in.style.type() == CV_32FC1);
  const int w = in.grid.cols, h = in.grid.rows;
  const float d = static_cast<float>(params.spacing);
  Scene scene;
  scene.width = w;
  scene.height = h;
  const bool lines = params.drawLines && !in.lines.empty() && !in.lineShade.empty();

  // The tone the primitives draw (render.comp): T over the lines' white share, and the
  // window's scale (--adaptive-spacing), per pixel.
  cv::Mat b = in.tone.clone();
  if (lines) cv::divide(in.tone, cv::max(in.lineShade, 1e-3f), b);
  b = cv::min(cv::max(b, 0.0f), 1.0f);
  if (!in.toneFix.empty()) {
    // The feedback's correction, resampled as the renderer reads it (bilinear, the
    // texture's edges at the frame's).
    cv::Mat fix;
    cv::resize(in.toneFix, fix, cv::Size(w, h), 0.0, 0.0, cv::INTER_LINEAR);
    b = cv::min(cv::max(b + fix, 0.0f), 1.0f);
  }
  cv::Mat scale(h, w, CV_32FC1, cv::Scalar(1.0f));
  if (params.adaptive.enabled && !in.scaleTone.empty()) {
    const float lo = params.adaptive.minScale, hi = params.adaptive.maxScale;
    cv::Mat t = cv::min(cv::max(in.scaleTone, 0.0f), 1.0f);
    scale = lo + (hi - lo) * t;
  }
  auto tangent = [&](int x, int y) {
    const cv::Vec2f t = in.field.at<cv::Vec2f>(y, x);
    return cv::Point2f(t[0], t[1]);
  };
  auto length = [&](int x, int y) {
    const cv::Vec4f g = in.grid.at<cv::Vec4f>(y, x);
    return std::hypot(g[0], g[1]);
  };

  // Dots: the intersections (intersections.comp's test), at their sub-pixel centres.
  struct Site {
    cv::Point2f c;
    int x, y;           // the pixel it was found at
    int n = 0;          // pixels in its Voronoi cell
    double bSum = 0.0;  // their tone
    double inkSum = 0.0, inkX = 0.0, inkY = 0.0;  // the raster's primitives' ink there, and its moments
  };
  std::vector<Site> sites;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = length(x, y);
      if (v >= 0.25f * d) continue;
      bool minimum = true;
      for (int j = -1; j <= 1 && minimum; ++j)
        for (int i = -1; i <= 1; ++i) {
          const int qx = x + i, qy = y + j;
          if ((i == 0 && j == 0) || qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
          const float u = length(qx, qy);
          const bool before = j < 0 || (j == 0 && i < 0);
          if (u < v || (u == v && before)) {
            minimum = false;
            break;
          }
        }
      if (!minimum) continue;
      const cv::Vec4f g = in.grid.at<cv::Vec4f>(y, x);
      const cv::Point2f t = tangent(x, y), n(-t.y, t.x);
      const float sc = scale.at<float>(y, x);
      const cv::Point2f c = cv::Point2f(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f) -
                            sc * (wrapHalf(g[2], d) * n + wrapHalf(g[3], d) * t);
      sites.push_back({c, x, y});
    }
  // The raster renderer inks each pixel by the dot its own phases place, as if the grid
  // were a perfect lattice of d x d cells; real circles sit where the deformed grid puts
  // them, so each takes the area its tone asks of its own cell instead: the Voronoi cell
  // of its centre (N pixels, mean tone b), radius from §6.1 / Appendix B with the cell's
  // side sqrt(N) for d. With d for every cell, the circles of a compressed patch overlap
  // and those of a stretched one leave paper, and the tone came out wrong (docs/vector.md).
  {
    PointBuckets buckets(w, h, d);
    for (size_t i = 0; i < sites.size(); ++i) buckets.add(sites[i].c, static_cast<int>(i));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const cv::Point2f p(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
        int best = -1;
        float bestD = 4.0f * d * d;  // no site within 2 d: the pixel belongs to none
        buckets.near(p, [&](int k) {
          const cv::Point2f v = sites[static_cast<size_t>(k)].c - p;
          const float dd = v.dot(v);
          if (dd < bestD) {
            bestD = dd;
            best = k;
          }
        });
        if (best < 0) continue;
        Site& s = sites[static_cast<size_t>(best)];
        ++s.n;
        s.bSum += b.at<float>(y, x);
        if (!in.render.empty() && (!lines || in.lines.at<float>(y, x) > 0.95f)) {
          const double ink = 1.0 - in.render.at<float>(y, x);
          s.inkSum += ink;
          s.inkX += ink * p.x;
          s.inkY += ink * p.y;
        }
      }
    // Each dot where the raster's ink of its cell is centred: the raster draws a cell's
    // dot by each pixel's own phases and tone, so across a tone edge or a deformed cell
    // its ink sits off the intersection (within a quarter of the spacing).
    for (Site& s : sites) {
      if (s.inkSum < 1e-3) continue;
      const cv::Point2f m(static_cast<float>(s.inkX / s.inkSum), static_cast<float>(s.inkY / s.inkSum));
      cv::Point2f v = m - s.c;
      const float len = std::hypot(v.x, v.y), most = 0.25f * d;
      if (len > most) v *= most / len;
      s.c += v;
    }
  }
  // Circles closer than the sum of their radii overlap, and the union loses the lens
  // between them: each circle grows until its area less half of each lens is the ink its
  // cell asks for (a few fixed-point passes; the overlaps are small).
  std::vector<int> dotSite;
  std::vector<float> target, radius;
  for (size_t i = 0; i < sites.size(); ++i) {
    const Site& st = sites[i];
    if (in.style.at<float>(st.y, st.x) > 0.5f || st.n == 0) continue;
    const float bMean = static_cast<float>(st.bSum / st.n);
    const float s = core::dotRadius(bMean, std::sqrt(static_cast<float>(st.n)), params.dotModel);
    if (s <= 0.05f) continue;  // (dots or hatching: the raster's choice, its style map)
    dotSite.push_back(static_cast<int>(i));
    target.push_back((1.0f - bMean) * static_cast<float>(st.n));
    radius.push_back(s);
  }
  {
    PointBuckets buckets(w, h, d);
    for (size_t k = 0; k < dotSite.size(); ++k) buckets.add(sites[static_cast<size_t>(dotSite[k])].c, static_cast<int>(k));
    auto lens = [](float r1, float r2, float dist) -> float {  // the overlap area of two discs
      if (dist >= r1 + r2) return 0.0f;
      const float rmin = std::min(r1, r2);
      if (dist <= std::abs(r1 - r2)) return static_cast<float>(CV_PI) * rmin * rmin;
      const float a = r1 * r1 * std::acos(std::clamp((dist * dist + r1 * r1 - r2 * r2) / (2 * dist * r1), -1.0f, 1.0f));
      const float b2 = r2 * r2 * std::acos(std::clamp((dist * dist + r2 * r2 - r1 * r1) / (2 * dist * r2), -1.0f, 1.0f));
      const float c = 0.5f * std::sqrt(std::max(0.0f, (-dist + r1 + r2) * (dist + r1 - r2) * (dist - r1 + r2) * (dist + r1 + r2)));
      return a + b2 - c;
    };
    for (int pass = 0; pass < 4; ++pass) {
      std::vector<float> next(radius.size());
      for (size_t k = 0; k < dotSite.size(); ++k) {
        const cv::Point2f c = sites[static_cast<size_t>(dotSite[k])].c;
        float lost = 0.0f;
        buckets.near(c, [&](int m) {
          if (static_cast<size_t>(m) == k) return;
          const cv::Point2f v = sites[static_cast<size_t>(dotSite[static_cast<size_t>(m)])].c - c;
          lost += 0.5f * lens(radius[k], radius[static_cast<size_t>(m)], std::sqrt(v.dot(v)));
        });
        next[k] = std::sqrt((target[k] + lost) / static_cast<float>(CV_PI));
      }
      radius.swap(next);
    }
  }
  for (size_t k = 0; k < dotSite.size(); ++k) {
    const cv::Point2f c = sites[static_cast<size_t>(dotSite[k])].c;
    scene.dots.emplace_back(c.x, c.y, radius[k]);
  }

  // Hatching: for each family, the zero set of the phase wrapped to the nearest grid line,
  // over cells of which at least two of the four pixels hatch. The phases are turned to the cell's first pixel's
  // tangent (the field's sign is free) and unwrapped to it; a cell across the wrap seam
  // (the phase jumps by d there, half a period from any line) is skipped.
  // Along the flow: the first family alone (the lines where x0 = 0 run along the tangent).
  const bool along = params.hatching == Hatching::Along;
  for (int fam = 0; fam < (along ? 1 : 2); ++fam) {
    const auto polylines = trace(w, h, 0.0f, [&](int x, int y, float* v) {
      const int px[4] = {x, x + 1, x + 1, x}, py[4] = {y, y, y + 1, y + 1};
      const cv::Point2f ta = tangent(x, y);
      const float xa = in.grid.at<cv::Vec4f>(y, x)[2 + fam];
      float lo = 1e9f, hi = -1e9f;
      int hatched = 0;
      for (int k = 0; k < 4; ++k) hatched += in.style.at<float>(py[k], px[k]) > 0.5f ? 1 : 0;
      if (hatched < 2) return false;  // the border of a hatched region: half its cells
      for (int k = 0; k < 4; ++k) {
        float xk = in.grid.at<cv::Vec4f>(py[k], px[k])[2 + fam];
        if (tangent(px[k], py[k]).dot(ta) < 0.0f) xk = -xk;
        v[k] = (wrapHalf(xa, d) + wrapHalf(xk - xa, d)) * scale.at<float>(py[k], px[k]);
        lo = std::min(lo, v[k]);
        hi = std::max(hi, v[k]);
      }
      return hi - lo < 0.5f * d;
    });
    // Each grid line a run with a width at each point (the fit sizes each point for the
    // tone there), cut where it reaches paper: the stretches wider than kPaper, each taking
    // one point past either end so that its strip tapers to them.
    constexpr float kPaper = 0.05f;
    for (const auto& pl : polylines) {
      auto widthAt = [&](cv::Point2f p) {
        const int x = std::clamp(static_cast<int>(p.x), 0, w - 1), y = std::clamp(static_cast<int>(p.y), 0, h - 1);
        const float bp = bilinear(b, p), dp = d * scale.at<float>(y, x);
        return along ? dp * (1.0f - std::clamp(bp, 0.0f, 1.0f)) : core::hatchWidth(bp, dp);
      };
      const size_t n = pl.size();
      std::vector<float> wv(n);
      for (size_t i = 0; i < n; ++i) wv[i] = widthAt(pl[i]);
      for (size_t i = 0; i < n;) {
        if (wv[i] <= kPaper) {
          ++i;
          continue;
        }
        size_t j = i;
        while (j < n && wv[j] > kPaper) ++j;
        const size_t from = i > 0 ? i - 1 : 0, to = std::min(j + 1, n);  // [from, to)
        Polyline run;
        run.points.assign(pl.begin() + static_cast<std::ptrdiff_t>(from), pl.begin() + static_cast<std::ptrdiff_t>(to));
        run.widths.assign(wv.begin() + static_cast<std::ptrdiff_t>(from), wv.begin() + static_cast<std::ptrdiff_t>(to));
        run.meanOfWidths();
        if (run.points.size() >= 2 && run.width > kPaper) scene.hatching.push_back(std::move(run));
        i = j;
      }
    }
  }

  // Feature lines: closed outlines of the line map at half ink, the map padded with paper
  // so that lines at the border close too.
  if (lines) scene.lineLoops = lineOutlines(in.lines);
  if (!in.render.empty()) fitTone(scene, in.render, lines ? in.lines : cv::Mat(), d, along);
  for (Polyline& run : scene.hatching) simplifyRun(run, 0.05f);
  return scene;
}

void scaleScene(Scene& scene, int width, int height) {
  if (scene.width <= 0 || scene.height <= 0 || (scene.width == width && scene.height == height)) return;
  const float sx = static_cast<float>(width) / static_cast<float>(scene.width);
  const float sy = static_cast<float>(height) / static_cast<float>(scene.height);
  const float s = 0.5f * (sx + sy);
  auto at = [&](cv::Point2f& p) { p = {p.x * sx, p.y * sy}; };
  for (cv::Vec3f& c : scene.dots) c = {c[0] * sx, c[1] * sy, c[2] * s};
  for (std::vector<Polyline>* group : {&scene.dotStrokes, &scene.hatching, &scene.lineStrokes})
    for (Polyline& pl : *group) {
      for (cv::Point2f& p : pl.points) at(p);
      pl.width *= s;
      for (float& w : pl.widths) w *= s;
    }
  for (auto& loop : scene.lineLoops)
    for (cv::Point2f& p : loop) at(p);
  scene.width = width;
  scene.height = height;
}

SceneInputs sceneInputs(const Pipeline& pipeline, const PipelineParams& params) {
  SceneInputs in;
  in.render = pipeline.download(Stage::Output);
  in.grid = pipeline.download(Stage::RenderGrid);
  in.field = pipeline.download(Stage::Field);
  in.tone = pipeline.download(Stage::Tone);
  in.style = pipeline.download(Stage::Style);
  if (params.drawLines) {
    in.lineShade = pipeline.download(Stage::LineShade);
    cv::extractChannel(pipeline.download(Stage::Lines), in.lines, 0);
  }
  if (params.adaptive.enabled) in.scaleTone = pipeline.download(Stage::SpacingTone);
  if (params.toneFitRounds > 0) in.toneFix = pipeline.download(Stage::ToneFix);
  return in;
}

std::string toSvg(const Scene& scene, const PipelineParams& params, const Page& page, const Layers& layers) {
  auto colour = [](const std::array<std::uint8_t, 3>& c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
    return std::string(buf);
  };
  auto num = [](float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", static_cast<double>(v));
    std::string s(buf);
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s == "-0" ? std::string("0") : s;
  };
  const std::string ink = colour(params.ink);
  std::string out;
  auto points = [&](const std::vector<cv::Point2f>& p) {
    for (size_t i = 0; i < p.size(); ++i) {
      if (i) out += ' ';
      out += num(p[i].x);
      out += ',';
      out += num(p[i].y);
    }
  };
  // A pen's stroke with round caps and joins (a single point is one touch of the pen: a
  // zero-length segment, which the caps draw).
  auto roundStroke = [&](const Polyline& pl) {
    out += "<path fill=\"none\" stroke=\"" + ink + "\" stroke-linecap=\"round\" stroke-linejoin=\"round\" stroke-width=\"" +
           num(pl.width) + "\" d=\"M";
    points(pl.points);
    if (pl.points.size() == 1) out += " h0";
    out += "\"/>\n";
  };
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  // The size: a sheet or a print size in millimetres, or the output's pixels; the shapes
  // stay in the scene's pixels (the viewBox), which on a sheet reaches past the picture
  // to the sheet's edges.
  std::string sw, sh;
  float vx = 0, vy = 0, vw = static_cast<float>(scene.width), vh = static_cast<float>(scene.height);
  if (page.onSheet()) {
    const double pxPerMm = scene.width / page.widthMm;
    sw = num(static_cast<float>(page.sheetWidthMm)) + "mm";
    sh = num(static_cast<float>(page.sheetHeightMm)) + "mm";
    vx = static_cast<float>(-page.offsetXMm * pxPerMm);
    vy = static_cast<float>(-page.offsetYMm * pxPerMm);
    vw = static_cast<float>(page.sheetWidthMm * pxPerMm);
    vh = static_cast<float>(page.sheetHeightMm * pxPerMm);
  } else if (page.widthMm > 0 && page.heightMm > 0) {
    sw = num(static_cast<float>(page.widthMm)) + "mm";
    sh = num(static_cast<float>(page.heightMm)) + "mm";
  } else {
    sw = std::to_string(page.widthPx > 0 ? page.widthPx : scene.width);
    sh = std::to_string(page.heightPx > 0 ? page.heightPx : scene.height);
  }
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" "
         "width=\"" + sw + "\" height=\"" + sh + "\" viewBox=\"" + num(vx) + " " + num(vy) + " " + num(vw) + " " + num(vh) + "\">\n";
  // Each group an Inkscape layer, labelled in pen order (AxiDraw's layer plotting and
  // vpype read the labels).
  auto layer = [](const char* id, const char* label, const std::string& attributes) {
    return std::string("<g id=\"") + id + "\" inkscape:groupmode=\"layer\" inkscape:label=\"" + label + "\"" +
           (attributes.empty() ? "" : " " + attributes) + ">\n";
  };
  if (layers.paper && !params.paperNone)
    out += layer("paper", "%paper", "") + "<rect x=\"" + num(vx) + "\" y=\"" + num(vy) + "\" width=\"" + num(vw) +
           "\" height=\"" + num(vh) + "\" fill=\"" + colour(params.paper) + "\"/>\n</g>\n";
  if (layers.dots) {
    out += layer("dots", "1-dots", "fill=\"" + ink + "\"");
    for (const cv::Vec3f& c : scene.dots)
      out += "<circle cx=\"" + num(c[0]) + "\" cy=\"" + num(c[1]) + "\" r=\"" + num(c[2]) + "\"/>\n";
    for (const Polyline& pl : scene.dotStrokes) roundStroke(pl);  // pen-drawn dots
    out += "</g>\n";
  }
  if (layers.hatching) {
    // Runs whose width varies along them as filled outlines (the layer's fill); a pen's
    // strokes, of one width, as stroked polylines.
    out += layer("hatching", "2-hatching", "fill=\"" + ink + "\" stroke-linecap=\"butt\" stroke-linejoin=\"round\"");
    for (const Polyline& pl : scene.hatching) {
      if (pl.variesInWidth()) {
        const std::vector<cv::Point2f> o = outlineOf(pl);
        if (o.empty()) continue;
        out += "<path d=\"M";
        points(o);
        out += "Z\"/>\n";
        continue;
      }
      out += "<polyline fill=\"none\" stroke=\"" + ink + "\" stroke-width=\"" + num(pl.width) + "\" points=\"";
      points(pl.points);
      out += "\"/>\n";
    }
    out += "</g>\n";
  }
  if (layers.lines) {
    out += layer("lines", "3-lines", "fill=\"" + ink + "\" fill-rule=\"evenodd\"");
    // One path, or one for each group of loops where one path would outgrow what an XML
    // reader takes (kMaxPathBytes): a loop inside another's bounds (a line's hole) stays
    // in its path, so that the even-odd fill still cuts it out.
    size_t bytes = 0;
    for (const auto& loop : scene.lineLoops) bytes += 16 * loop.size();
    const std::vector<std::vector<size_t>> paths = loopGroups(scene.lineLoops, bytes > kMaxPathBytes ? kMaxPathBytes / 16 : 0);
    for (const auto& group : paths) {
      out += "<path d=\"";
      for (const size_t k : group) {
        const auto& loop = scene.lineLoops[k];
        for (size_t i = 0; i < loop.size(); ++i) {
          out += i ? " L" : "M";
          out += num(loop[i].x);
          out += ',';
          out += num(loop[i].y);
        }
        out += " Z ";
      }
      out += "\"/>\n";
    }
    for (const Polyline& pl : scene.lineStrokes) roundStroke(pl);  // centrelines, each of its line's width
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

}  // namespace hedcut::vector
