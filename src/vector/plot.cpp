#include "vector/plot.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "vector/draw.h"

namespace hedcut::vector {
namespace {

constexpr float kPi = 3.14159265f;

float dist(cv::Point2f a, cv::Point2f b) {
  const cv::Point2f v = a - b;
  return std::sqrt(v.dot(v));
}

// The points of a circle of radius rho about c, about 0.5 px apart (at least 12).
void ring(std::vector<cv::Point2f>& out, cv::Point2f c, float rho) {
  const int n = std::max(12, static_cast<int>(std::ceil(2.0f * kPi * rho / 0.5f)));
  for (int k = 0; k <= n; ++k) {
    const float a = 2.0f * kPi * static_cast<float>(k) / static_cast<float>(n);
    out.emplace_back(c.x + rho * std::cos(a), c.y + rho * std::sin(a));
  }
}

// A shape a pen draws from `start` to `end` (the same point for a dot or a closed loop).
struct Ends {
  cv::Point2f start, end;
};

// One step of the tour: shape `id`, drawn backwards if `flip`.
struct Step {
  int id;
  bool flip;
};

// Squares of side `cell` px holding shape ids by one of their end points, for the
// nearest-neighbour tour and the 2-opt candidates.
class Grid {
 public:
  Grid(const std::vector<Ends>& e, float cell) : cell_(cell) {
    cv::Point2f lo(1e30f, 1e30f), hi(-1e30f, -1e30f);
    for (const Ends& s : e)
      for (cv::Point2f p : {s.start, s.end}) {
        lo.x = std::min(lo.x, p.x), lo.y = std::min(lo.y, p.y);
        hi.x = std::max(hi.x, p.x), hi.y = std::max(hi.y, p.y);
      }
    lo_ = lo;
    gw_ = static_cast<int>((hi.x - lo.x) / cell) + 1;
    gh_ = static_cast<int>((hi.y - lo.y) / cell) + 1;
    b_.resize(static_cast<size_t>(gw_) * static_cast<size_t>(gh_));
    for (size_t i = 0; i < e.size(); ++i) {
      b_[index(e[i].start)].push_back(static_cast<int>(i));
      if (index(e[i].end) != index(e[i].start)) b_[index(e[i].end)].push_back(static_cast<int>(i));
    }
  }
  // f(id) for the shapes in the squares at Chebyshev ring r about p's square; false when
  // the ring lies wholly off the grid (no further ring can hold anything).
  template <class F>
  bool ring(cv::Point2f p, int r, F&& f) const {
    const int cx = std::clamp(static_cast<int>((p.x - lo_.x) / cell_), -1, gw_);
    const int cy = std::clamp(static_cast<int>((p.y - lo_.y) / cell_), -1, gh_);
    // Every square of the ring off the grid, as of every ring beyond it.
    if (cx - r < 0 && cy - r < 0 && cx + r >= gw_ && cy + r >= gh_) return false;
    for (int j = cy - r; j <= cy + r; ++j)
      for (int i = cx - r; i <= cx + r; ++i) {
        if (std::max(std::abs(i - cx), std::abs(j - cy)) != r) continue;
        if (i < 0 || j < 0 || i >= gw_ || j >= gh_) continue;
        for (int id : b_[static_cast<size_t>(j) * static_cast<size_t>(gw_) + static_cast<size_t>(i)]) f(id);
      }
    return true;
  }
  float cell() const { return cell_; }

 private:
  size_t index(cv::Point2f p) const {
    const int i = std::clamp(static_cast<int>((p.x - lo_.x) / cell_), 0, gw_ - 1);
    const int j = std::clamp(static_cast<int>((p.y - lo_.y) / cell_), 0, gh_ - 1);
    return static_cast<size_t>(j) * static_cast<size_t>(gw_) + static_cast<size_t>(i);
  }
  float cell_;
  cv::Point2f lo_;
  int gw_ = 1, gh_ = 1;
  std::vector<std::vector<int>> b_;
};

cv::Point2f startOf(const std::vector<Ends>& e, Step s) { return s.flip ? e[s.id].end : e[s.id].start; }
cv::Point2f endOf(const std::vector<Ends>& e, Step s) { return s.flip ? e[s.id].start : e[s.id].end; }

double travel(const std::vector<Ends>& e, const std::vector<Step>& tour) {
  double t = 0.0;
  cv::Point2f at(0.0f, 0.0f);
  for (Step s : tour) {
    t += dist(at, startOf(e, s));
    at = endOf(e, s);
  }
  return t;
}

std::vector<Step> nearestNeighbour(const std::vector<Ends>& e, const Grid& grid) {
  std::vector<char> used(e.size(), 0);
  std::vector<Step> tour;
  tour.reserve(e.size());
  cv::Point2f at(0.0f, 0.0f);
  for (size_t k = 0; k < e.size(); ++k) {
    int best = -1;
    bool bestFlip = false;
    float bestD = 1e30f;
    for (int r = 0;; ++r) {
      // A shape in ring r is at least (r - 1) squares away: stop once that exceeds the best.
      if (best >= 0 && static_cast<float>(r - 1) * grid.cell() > bestD) break;
      const bool more = grid.ring(at, r, [&](int id) {
        if (used[static_cast<size_t>(id)]) return;
        const float ds = dist(at, e[static_cast<size_t>(id)].start), de = dist(at, e[static_cast<size_t>(id)].end);
        const float dd = std::min(ds, de);
        if (dd < bestD || (dd == bestD && id < best)) {
          bestD = dd;
          best = id;
          bestFlip = de < ds;
        }
      });
      if (!more) break;  // past the grid: every shape left has been seen
    }
    used[static_cast<size_t>(best)] = 1;
    tour.push_back({best, bestFlip});
    at = endOf(e, tour.back());
  }
  return tour;
}

// 2-opt on the open tour from the origin: reversing steps a+1..b (each drawn the other
// way) replaces the pen-up moves end(a) -> start(a+1) and end(b) -> start(b+1) by
// end(a) -> end(b) and start(a+1) -> start(b+1). Candidates for b: the shapes nearest
// to end(a).
void twoOpt(const std::vector<Ends>& e, const Grid& grid, std::vector<Step>& tour) {
  const int n = static_cast<int>(tour.size());
  if (n < 3) return;
  // Each shape's nearest few, by either end, found once.
  constexpr int kNear = 8;
  std::vector<std::vector<int>> nearOf(e.size());
  for (size_t id = 0; id < e.size(); ++id) {
    std::vector<std::pair<float, int>> c;
    for (int r = 0; r < 3 && static_cast<int>(c.size()) < 3 * kNear; ++r)
      for (cv::Point2f p : {e[id].start, e[id].end})
        grid.ring(p, r, [&](int m) {
          if (static_cast<size_t>(m) == id) return;
          const float dd = std::min({dist(p, e[static_cast<size_t>(m)].start), dist(p, e[static_cast<size_t>(m)].end)});
          c.emplace_back(dd, m);
        });
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end(), [](auto& x, auto& y) { return x.second == y.second; }), c.end());
    for (size_t k = 0; k < c.size() && static_cast<int>(nearOf[id].size()) < kNear; ++k)
      if (std::find(nearOf[id].begin(), nearOf[id].end(), c[k].second) == nearOf[id].end())
        nearOf[id].push_back(c[k].second);
  }
  std::vector<int> pos(e.size());
  auto reindex = [&](int from, int to) {
    for (int k = from; k <= to; ++k) pos[static_cast<size_t>(tour[static_cast<size_t>(k)].id)] = k;
  };
  reindex(0, n - 1);
  auto endAt = [&](int k) { return k < 0 ? cv::Point2f(0.0f, 0.0f) : endOf(e, tour[static_cast<size_t>(k)]); };
  auto startAt = [&](int k) { return startOf(e, tour[static_cast<size_t>(k)]); };
  auto gain = [&](int a, int b) -> float {  // -1 <= a < b <= n - 1, b >= a + 2
    float before = dist(endAt(a), startAt(a + 1)), after = dist(endAt(a), endAt(b));
    if (b + 1 < n) {
      before += dist(endAt(b), startAt(b + 1));
      after += dist(startAt(a + 1), startAt(b + 1));
    }
    return before - after;
  };
  // A bound on the work, so that a huge scene finishes: element moves of the reversals.
  long long budget = 400LL * 1000 * 1000;
  for (int pass = 0; pass < 50 && budget > 0; ++pass) {
    bool improved = false;
    for (int a = -1; a < n - 2 && budget > 0; ++a) {
      const int from = a < 0 ? -1 : tour[static_cast<size_t>(a)].id;
      float bestGain = 1e-4f;
      int bestB = -1, bestA = -1;
      auto consider = [&](int x, int y) {
        const int lo = std::min(x, y), hi = std::max(x, y);
        if (lo < -1 || hi > n - 1 || hi < lo + 2) return;
        const float g = gain(lo, hi);
        if (g > bestGain) bestGain = g, bestA = lo, bestB = hi;
      };
      if (from < 0) {
        // From the origin: every shape near it is a candidate for the first step.
        for (int r = 0; r < 2; ++r)
          grid.ring({0.0f, 0.0f}, r, [&](int m) { consider(-1, pos[static_cast<size_t>(m)]); });
      } else {
        for (int m : nearOf[static_cast<size_t>(from)]) {
          const int j = pos[static_cast<size_t>(m)];
          consider(a, j);
          consider(a, j - 1);
        }
      }
      if (bestB < 0) continue;
      std::reverse(tour.begin() + bestA + 1, tour.begin() + bestB + 1);
      for (int k = bestA + 1; k <= bestB; ++k) tour[static_cast<size_t>(k)].flip = !tour[static_cast<size_t>(k)].flip;
      reindex(bestA + 1, bestB);
      budget -= bestB - bestA;
      improved = true;
    }
    if (!improved) break;
  }
}

// The order for one group's shapes, given by their ends; the identity if no tour is
// shorter.
std::vector<Step> plan(const std::vector<Ends>& e, double& before, double& after) {
  std::vector<Step> given(e.size());
  for (size_t i = 0; i < e.size(); ++i) given[i] = {static_cast<int>(i), false};
  before = after = travel(e, given);
  if (e.size() < 2) return given;
  cv::Point2f lo(1e30f, 1e30f), hi(-1e30f, -1e30f);
  for (const Ends& s : e) {
    lo.x = std::min(lo.x, s.start.x), lo.y = std::min(lo.y, s.start.y);
    hi.x = std::max(hi.x, s.start.x), hi.y = std::max(hi.y, s.start.y);
  }
  // Squares holding a few shapes each.
  const float area = std::max(1.0f, (hi.x - lo.x) * (hi.y - lo.y));
  const Grid grid(e, std::max(1.0f, std::sqrt(area / static_cast<float>(e.size())) * 2.0f));
  std::vector<Step> tour = nearestNeighbour(e, grid);
  twoOpt(e, grid, tour);
  const double t = travel(e, tour);
  if (t >= before) return given;
  after = t;
  return tour;
}

template <class T>
void reorder(std::vector<T>& v, const std::vector<Step>& tour, void (*flip)(T&)) {
  std::vector<T> out;
  out.reserve(v.size());
  for (Step s : tour) {
    out.push_back(std::move(v[static_cast<size_t>(s.id)]));
    if (s.flip && flip) flip(out.back());
  }
  v = std::move(out);
}

std::vector<Ends> endsOf(const std::vector<Polyline>& v) {
  std::vector<Ends> e;
  for (const Polyline& p : v) e.push_back({p.points.front(), p.points.back()});
  return e;
}

}  // namespace

void applyPen(Scene& scene, DotStyle style, float w) {
  if (w <= 0.0f) return;
  const float half = 0.5f * w;
  for (const cv::Vec3f& dot : scene.dots) {
    const cv::Point2f c(dot[0], dot[1]);
    const float r = dot[2];
    const float R = r - half;  // where the pen's centre runs on the outline
    if (R <= 0.0f) {           // smaller than the pen: one touch of it
      scene.dotStrokes.push_back({{c}, w});
      continue;
    }
    if (style == DotStyle::Circle) {
      // Rings from the outline inwards, each reaching 0.1 pen widths into the one outside
      // it (so no hairline of paper shows between them), until one covers the centre or
      // what is left is one touch of the pen. u: the radius not yet covered.
      for (float u = r;;) {
        const float rho = u - half;
        if (rho <= 0.0f) {
          scene.dotStrokes.push_back({{c}, w});
          break;
        }
        Polyline pl{{}, w};
        ring(pl.points, c, rho);
        scene.dotStrokes.push_back(std::move(pl));
        if (rho <= half) break;
        u = rho - half + 0.1f * w;
      }
    } else if (style == DotStyle::Spiral) {
      // rho = w theta / 2 pi out to R, then once round at R, so the edge is a circle.
      Polyline pl{{}, w};
      const float turns = R / w;
      const float thetaEnd = 2.0f * kPi * turns;
      float theta = 0.0f;
      while (theta < thetaEnd) {
        const float rho = w * theta / (2.0f * kPi);
        pl.points.emplace_back(c.x + rho * std::cos(theta), c.y + rho * std::sin(theta));
        theta += std::min(0.5f, 0.5f / std::max(rho, 0.5f));  // about 0.5 px steps
      }
      const int n = std::max(12, static_cast<int>(std::ceil(2.0f * kPi * R / 0.5f)));
      for (int k = 0; k <= n; ++k) {
        const float a = thetaEnd + 2.0f * kPi * static_cast<float>(k) / static_cast<float>(n);
        pl.points.emplace_back(c.x + R * std::cos(a), c.y + R * std::sin(a));
      }
      scene.dotStrokes.push_back(std::move(pl));
    } else {
      // Chords a pen width apart across the disc the pen's centre may reach, joined end to
      // end in one zigzag.
      Polyline pl{{}, w};
      const int k = static_cast<int>(std::floor(2.0f * R / w)) + 1;
      const float y0 = -0.5f * static_cast<float>(k - 1) * w;
      for (int i = 0; i < k; ++i) {
        const float y = y0 + static_cast<float>(i) * w;
        const float x = std::sqrt(std::max(0.0f, R * R - y * y));
        const cv::Point2f a(c.x - x, c.y + y), b(c.x + x, c.y + y);
        pl.points.push_back(i % 2 ? b : a);
        pl.points.push_back(i % 2 ? a : b);
      }
      scene.dotStrokes.push_back(std::move(pl));
    }
  }
  scene.dots.clear();

  scene.hatching = penStrokes(scene.hatching, w);
  scene.lineStrokes = penStrokes(scene.lineStrokes, w);
}

// A run of width h becomes ceil(h / w) strokes of the pen side by side, their centres
// spread over the band the pen's centre may reach (h - w wide), so together they cover
// the run's width and no gap is wider than nothing (they overlap where h / w is not
// whole). A run narrower than the pen is one stroke of it; a single point stays one
// touch of the pen.
std::vector<Polyline> penStrokes(const std::vector<Polyline>& given, float w) {
  // A run whose width varies along it (Polyline::widths) is cut where the count of pen
  // strokes its width needs changes, each stretch of the mean width of its points.
  std::vector<Polyline> runs;
  for (const Polyline& run : given) {
    const size_t m = run.points.size();
    if (!run.variesInWidth() || m < 2) {
      runs.push_back({run.points, run.width});
      continue;
    }
    auto count = [&](float width) { return std::max(1, static_cast<int>(std::ceil(width / w - 1e-3f))); };
    // A stretch keeps its count while its width stays within a tenth of the pen past the
    // count's bounds, so that a width hovering at a bound does not cut it at every point.
    auto keeps = [&](float width, int n) {
      return width <= (static_cast<float>(n) + 0.1f) * w && (n == 1 || width > (static_cast<float>(n) - 1.1f) * w);
    };
    size_t from = 0;
    while (from + 1 < m) {
      const int n = count(run.widths[from]);
      size_t to = from + 1;  // the stretch [from, to], its last point shared with the next
      while (to + 1 < m && keeps(run.widths[to], n)) ++to;
      Polyline part{{run.points.begin() + static_cast<std::ptrdiff_t>(from), run.points.begin() + static_cast<std::ptrdiff_t>(to) + 1}, 0.0f};
      float sum = 0.0f;
      for (size_t i = from; i <= to; ++i) sum += run.widths[i];
      // Its mean width, kept within the count's bounds (the count is the stretch's).
      part.width = std::clamp(sum / static_cast<float>(to - from + 1), (static_cast<float>(n) - 0.999f) * w,
                              static_cast<float>(n) * w);
      runs.push_back(std::move(part));
      from = to;
    }
  }
  std::vector<Polyline> strokes;
  for (const Polyline& run : runs) {
    if (run.points.size() == 1) {
      strokes.push_back({run.points, w});
      continue;
    }
    const size_t m = run.points.size();
    if (m < 2) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(run.width / w - 1e-3f)));
    // Per point, the unit normal: the mean of its segments' normals.
    std::vector<cv::Point2f> normal(m);
    for (size_t i = 0; i < m; ++i) {
      const cv::Point2f a = run.points[i > 0 ? i - 1 : 0], b = run.points[std::min(i + 1, m - 1)];
      const cv::Point2f t = b - a;
      const float len = std::sqrt(t.dot(t));
      normal[i] = len > 1e-6f ? cv::Point2f(-t.y / len, t.x / len) : cv::Point2f(0.0f, 0.0f);
    }
    const float span = std::max(0.0f, run.width - w);
    for (int k = 0; k < n; ++k) {
      const float off = n == 1 ? 0.0f : -0.5f * span + span * static_cast<float>(k) / static_cast<float>(n - 1);
      Polyline pl{{}, w};
      pl.points.reserve(m);
      for (size_t i = 0; i < m; ++i) pl.points.push_back(run.points[i] + off * normal[i]);
      // Every other stroke backwards, so that drawn in this order the pen zigzags.
      if (k % 2) std::reverse(pl.points.begin(), pl.points.end());
      strokes.push_back(std::move(pl));
    }
  }
  return strokes;
}

double penUpTravel(const Scene& scene) {
  double t = 0.0;
  auto add = [&](const std::vector<Ends>& e) {
    std::vector<Step> s(e.size());
    for (size_t i = 0; i < e.size(); ++i) s[i] = {static_cast<int>(i), false};
    t += travel(e, s);
  };
  add(endsOf(scene.hatching));
  std::vector<Ends> dots;
  for (const cv::Vec3f& d : scene.dots) dots.push_back({{d[0], d[1]}, {d[0], d[1]}});
  add(dots);
  add(endsOf(scene.dotStrokes));
  std::vector<Ends> loops;
  for (const auto& l : scene.lineLoops) loops.push_back({l.front(), l.front()});
  add(loops);
  add(endsOf(scene.lineStrokes));
  return t;
}

std::vector<TravelReport> orderForPlotter(Scene& scene) {
  std::vector<TravelReport> out;
  auto flipPolyline = [](Polyline& p) {
    std::reverse(p.points.begin(), p.points.end());
    std::reverse(p.widths.begin(), p.widths.end());
  };
  {
    TravelReport r{"hatching", scene.hatching.size()};
    const auto tour = plan(endsOf(scene.hatching), r.before, r.after);
    reorder<Polyline>(scene.hatching, tour, flipPolyline);
    out.push_back(r);
  }
  {
    TravelReport r{"dots", scene.dots.size() + scene.dotStrokes.size()};
    std::vector<Ends> dots;
    for (const cv::Vec3f& d : scene.dots) dots.push_back({{d[0], d[1]}, {d[0], d[1]}});
    double b1 = 0, a1 = 0, b2 = 0, a2 = 0;
    const auto tourDots = plan(dots, b1, a1);
    reorder<cv::Vec3f>(scene.dots, tourDots, nullptr);
    const auto tourStrokes = plan(endsOf(scene.dotStrokes), b2, a2);
    reorder<Polyline>(scene.dotStrokes, tourStrokes, flipPolyline);
    r.before = b1 + b2;
    r.after = a1 + a2;
    out.push_back(r);
  }
  {
    TravelReport r{"lines", scene.lineLoops.size() + scene.lineStrokes.size()};
    std::vector<Ends> loops;
    for (const auto& l : scene.lineLoops) loops.push_back({l.front(), l.front()});
    double b1 = 0, a1 = 0, b2 = 0, a2 = 0;
    const auto tour = plan(loops, b1, a1);
    reorder<std::vector<cv::Point2f>>(scene.lineLoops, tour, nullptr);
    const auto tourStrokes = plan(endsOf(scene.lineStrokes), b2, a2);
    reorder<Polyline>(scene.lineStrokes, tourStrokes, flipPolyline);
    r.before = b1 + b2;
    r.after = a1 + a2;
    out.push_back(r);
  }
  return out;
}

namespace {

double strokeLength(const std::vector<cv::Point2f>& p, bool closed) {
  double l = 0.0;
  for (size_t i = 1; i < p.size(); ++i) l += dist(p[i - 1], p[i]);
  if (closed && p.size() > 2) l += dist(p.back(), p.front());
  return l;
}

bool isClosed(const std::vector<cv::Point2f>& p) { return p.size() > 2 && dist(p.front(), p.back()) < 1e-3f; }

// Rotates closed `p` (its last point repeating its first when `repeated`) to begin at its
// point nearest `from`, and `widths` (one a point, or none) with it.
void startNearest(std::vector<cv::Point2f>& p, cv::Point2f from, bool repeated, std::vector<float>* widths = nullptr) {
  const size_t n = repeated ? p.size() - 1 : p.size();
  if (n < 2) return;
  size_t best = 0;
  float bestD = dist(p[0], from);
  for (size_t i = 1; i < n; ++i)
    if (const float d = dist(p[i], from); d < bestD) bestD = d, best = i;
  if (best == 0) return;
  auto turn = [&](auto& v) {
    if (repeated) v.pop_back();
    std::rotate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(best), v.end());
    if (repeated) v.push_back(v.front());
  };
  turn(p);
  if (widths && widths->size() == p.size()) turn(*widths);
}

}  // namespace

size_t mergeStrokes(std::vector<Polyline>& strokes, float tolerance) {
  if (strokes.size() < 2 || !(tolerance > 0.0f)) return 0;
  std::vector<Ends> e = endsOf(strokes);
  const Grid grid(e, std::max(tolerance, 1e-3f));
  std::vector<char> used(strokes.size(), 0);
  // The nearest stroke not yet used, of the stroke in hand's width, with an end within the
  // tolerance of its end: its index and whether its end (rather than its start) is the
  // near one; -1: none. Runs whose width varies along them (Polyline::widths) join where
  // their widths at the ends that meet agree within a quarter pixel.
  auto nearest = [&](const Polyline& cur, bool& atEnd) {
    const cv::Point2f p = cur.points.back();
    const bool varying = cur.variesInWidth();
    int best = -1;
    float bestD = tolerance;
    for (int r = 0; r <= 1; ++r)
      grid.ring(p, r, [&](int id) {
        if (used[static_cast<size_t>(id)]) return;  // the stroke in hand among them
        const Polyline& other = strokes[static_cast<size_t>(id)];
        if (varying != other.variesInWidth()) return;
        if (!varying && std::abs(other.width - cur.width) > 1e-4f) return;
        for (const bool end : {false, true}) {
          if (varying && std::abs((end ? other.widths.back() : other.widths.front()) - cur.widths.back()) > 0.25f) continue;
          const float d = dist(p, end ? e[static_cast<size_t>(id)].end : e[static_cast<size_t>(id)].start);
          if (d <= bestD && (best < 0 || d < bestD || id < best)) bestD = d, best = id, atEnd = end;
        }
      });
    return best;
  };
  size_t joins = 0;
  std::vector<Polyline> out;
  for (size_t i = 0; i < strokes.size(); ++i) {
    if (used[i]) continue;
    used[i] = 1;
    Polyline cur = std::move(strokes[i]);
    // Forward from its end, then (reversed) from its start.
    for (int side = 0; side < 2; ++side) {
      for (;;) {
        bool atEnd = false;
        const int j = nearest(cur, atEnd);
        if (j < 0) break;
        used[static_cast<size_t>(j)] = 1;
        Polyline& add = strokes[static_cast<size_t>(j)];
        if (atEnd) {
          std::reverse(add.points.begin(), add.points.end());
          std::reverse(add.widths.begin(), add.widths.end());
        }
        cur.points.insert(cur.points.end(), add.points.begin(), add.points.end());
        cur.widths.insert(cur.widths.end(), add.widths.begin(), add.widths.end());
        ++joins;
      }
      std::reverse(cur.points.begin(), cur.points.end());
      std::reverse(cur.widths.begin(), cur.widths.end());
    }
    cur.meanOfWidths();  // of the joined widths
    out.push_back(std::move(cur));
  }
  strokes = std::move(out);
  return joins;
}

void reloop(Scene& scene) {
  for (std::vector<Polyline>* group : {&scene.hatching, &scene.dotStrokes, &scene.lineStrokes}) {
    cv::Point2f at(0.0f, 0.0f);  // each group's pen starts at the origin
    for (Polyline& p : *group) {
      if (isClosed(p.points)) startNearest(p.points, at, true, &p.widths);
      if (!p.points.empty()) at = p.points.back();
    }
  }
  cv::Point2f at(0.0f, 0.0f);
  for (auto& loop : scene.lineLoops) {
    if (loop.size() > 2) startNearest(loop, at, isClosed(loop));
    if (!loop.empty()) at = loop.front();
  }
}

PenStats penStats(const Scene& scene) {
  PenStats s;
  s.penDowns = scene.dots.size() + scene.dotStrokes.size() + scene.hatching.size() + scene.lineLoops.size() +
               scene.lineStrokes.size();
  for (const cv::Vec3f& d : scene.dots) s.downLength += 2.0 * static_cast<double>(kPi) * d[2];  // its outline
  for (const auto* group : {&scene.dotStrokes, &scene.hatching, &scene.lineStrokes})
    for (const Polyline& p : *group) s.downLength += strokeLength(p.points, false);
  for (const auto& loop : scene.lineLoops) s.downLength += strokeLength(loop, !isClosed(loop));
  s.upTravel = penUpTravel(scene);
  return s;
}

InkShare inkShare(const Scene& scene, const cv::Mat& tone, float darkBelow) {
  const cv::Mat drawn = rasterise(scene);  // 1 = paper
  cv::Mat t;
  cv::resize(tone, t, drawn.size(), 0, 0, cv::INTER_AREA);
  double ink = 0.0;
  size_t n = 0;
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x)
      if (t.at<float>(y, x) < darkBelow) {
        ink += 1.0 - static_cast<double>(drawn.at<float>(y, x));
        ++n;
      }
  InkShare r;
  r.area = static_cast<double>(n) / static_cast<double>(std::max(1, t.rows * t.cols));
  r.dark = n > 0 ? ink / static_cast<double>(n) : 0.0;
  return r;
}

double capInk(Scene& scene, const cv::Mat& tone, double maxInk, const std::function<void(Scene&)>& draw, float darkBelow) {
  auto dark = [&](cv::Point2f p) {
    const int x = std::clamp(static_cast<int>(p.x), 0, tone.cols - 1), y = std::clamp(static_cast<int>(p.y), 0, tone.rows - 1);
    return tone.at<float>(y, x) < darkBelow;
  };
  auto trimmed = [&](double k) {
    Scene s = scene;
    for (cv::Vec3f& d : s.dots)
      if (dark({d[0], d[1]})) d[2] *= static_cast<float>(std::sqrt(k));
    for (Polyline& run : s.hatching) {
      if (run.variesInWidth()) {  // point by point
        for (size_t i = 0; i < run.points.size(); ++i)
          if (dark(run.points[i])) run.widths[i] *= static_cast<float>(k);
        run.meanOfWidths();
      } else if (!run.points.empty() && dark(run.points[run.points.size() / 2])) {
        run.width *= static_cast<float>(k);
      }
    }
    draw(s);
    return s;
  };
  Scene drawn = trimmed(1.0);
  if (inkShare(drawn, tone, darkBelow).dark <= maxInk) {
    scene = std::move(drawn);
    return 1.0;
  }
  // The largest factor whose drawing keeps to the budget, to within 1/64.
  double lo = 0.0, hi = 1.0;
  Scene best = trimmed(0.0);
  for (int i = 0; i < 6; ++i) {
    const double k = 0.5 * (lo + hi);
    Scene s = trimmed(k);
    if (inkShare(s, tone, darkBelow).dark <= maxInk) {
      lo = k;
      best = std::move(s);
    } else {
      hi = k;
    }
  }
  scene = std::move(best);
  return lo;
}

void singleLineDots(Scene& scene, float width, bool loops) {
  if (scene.dots.empty()) return;
  std::vector<Ends> e;
  for (const cv::Vec3f& d : scene.dots) e.push_back({{d[0], d[1]}, {d[0], d[1]}});
  double before = 0, after = 0;
  const std::vector<Step> tour = plan(e, before, after);
  Polyline path{{}, width};
  for (const Step& st : tour) {
    const cv::Vec3f& d = scene.dots[static_cast<size_t>(st.id)];
    const cv::Point2f c(d[0], d[1]);
    path.points.push_back(c);
    const float rho = d[2] - 0.5f * width;
    if (loops && rho > 0.25f * width) {
      // Out to the loop, once round it, and back to the centre before the next dot.
      ring(path.points, c, rho);
      path.points.push_back(c);
    }
  }
  scene.dots.clear();
  scene.dotStrokes.push_back(std::move(path));
}

}  // namespace hedcut::vector
