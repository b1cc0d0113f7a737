#include "core/mba.h"

#include <algorithm>
#include <cmath>

namespace hedcut::core {
namespace {

using Value = std::array<float, kMbaChannels>;

// Uniform cubic B-spline basis (Lee et al. 1997, Eq. 2).
inline void basis(float t, float b[4]) {
  const float it = 1.0f - t;
  b[0] = it * it * it / 6.0f;
  b[1] = (3.0f * t * t * t - 6.0f * t * t + 4.0f) / 6.0f;
  b[2] = (-3.0f * t * t * t + 3.0f * t * t + 3.0f * t + 1.0f) / 6.0f;
  b[3] = t * t * t / 6.0f;
}

// Where a point falls on a level's lattice: the first of its 4 x 4 control points and
// the B-spline weights along each axis. Computed once per point and level, and used both
// to spread the point's value over the lattice and to evaluate the level at the point.
struct Footprint {
  int iu, iv;
  float bu[4], bv[4];
};

Footprint footprint(const MbaPoint& p, float cell, int cols, int rows) {
  Footprint f;
  const float u = p.x / cell, v = p.y / cell;
  const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
  basis(u - static_cast<float>(iu), f.bu);
  basis(v - static_cast<float>(iv), f.bv);
  // A point inside the domain has all 16 control points on the lattice (cols = m + 3);
  // the clamp only keeps a point outside it from reading past the storage.
  f.iu = std::clamp(iu, 0, cols - 4);
  f.iv = std::clamp(iv, 0, rows - 4);
  return f;
}

// One level of B-spline approximation (BA, Lee et al. 1997, Fig. 3) of `values` at the
// points, on a lattice of spacing `cell`: each point's value spread over its 4 x 4 control
// points as phi_kl = w_kl z / sum(w^2) (Eq. 3), then each control point's share the
// w^2-weighted mean of what reached it (Eq. 5).
MbaLattice approximateLevel(const std::vector<Footprint>& fp, const std::vector<Value>& values, int m, int n,
                            float cell) {
  MbaLattice L;
  L.cols = m + 3;
  L.rows = n + 3;
  L.cell = cell;
  const size_t count = static_cast<size_t>(L.cols) * L.rows;
  std::vector<Value> delta(count, Value{});
  std::vector<float> omega(count, 0.0f);
  for (size_t p = 0; p < fp.size(); ++p) {
    const Footprint& f = fp[p];
    float w[4][4], sum2 = 0.0f;
    for (int l = 0; l < 4; ++l)
      for (int k = 0; k < 4; ++k) {
        w[l][k] = f.bu[k] * f.bv[l];
        sum2 += w[l][k] * w[l][k];
      }
    // z / sum(w^2) once per point: three divisions instead of one per tap and channel.
    Value zs;
    for (int c = 0; c < kMbaChannels; ++c) zs[static_cast<size_t>(c)] = values[p][static_cast<size_t>(c)] / sum2;
    for (int l = 0; l < 4; ++l) {
      const size_t row = static_cast<size_t>(f.iv + l) * static_cast<size_t>(L.cols) + static_cast<size_t>(f.iu);
      for (int k = 0; k < 4; ++k) {
        const float wk = w[l][k], w2 = wk * wk;
        Value& d = delta[row + static_cast<size_t>(k)];
        for (int c = 0; c < kMbaChannels; ++c) d[static_cast<size_t>(c)] += w2 * (wk * zs[static_cast<size_t>(c)]);
        omega[row + static_cast<size_t>(k)] += w2;
      }
    }
  }
  L.phi.assign(count, Value{});
  for (size_t i = 0; i < count; ++i)
    if (omega[i] > 0.0f)
      for (int c = 0; c < kMbaChannels; ++c) L.phi[i][static_cast<size_t>(c)] = delta[i][static_cast<size_t>(c)] / omega[i];
  return L;
}

// The level at a point, from its footprint (MbaLattice::evaluate without the search).
Value evaluateAt(const MbaLattice& L, const Footprint& f) {
  Value r{};
  for (int l = 0; l < 4; ++l) {
    const Value* row = &L.phi[static_cast<size_t>(f.iv + l) * static_cast<size_t>(L.cols) + static_cast<size_t>(f.iu)];
    for (int k = 0; k < 4; ++k) {
      const float wk = f.bu[k] * f.bv[l];
      for (int c = 0; c < kMbaChannels; ++c) r[static_cast<size_t>(c)] += wk * row[k][static_cast<size_t>(c)];
    }
  }
  return r;
}

// B-spline subdivision (Lee et al. 1997, Eq. 7-8) as two 1D passes: a lattice of m cells
// becomes one of 2m cells describing the same function. Control point i sits at i * cell
// (storage index i + 1); fine point 2i = (p[i-1] + 6 p[i] + p[i+1]) / 8,
// fine point 2i+1 = (p[i] + p[i+1]) / 2.
std::vector<Value> refine1D(const std::vector<Value>& src, int count, int lines, int& outCount) {
  const int m = count - 3;
  outCount = 2 * m + 3;
  std::vector<Value> dst;
  dst.resize(static_cast<size_t>(outCount) * lines);
  for (int line = 0; line < lines; ++line) {
    auto at = [&](int i) -> const Value& { return src[static_cast<size_t>(line) * count + (i + 1)]; };
    for (int f = -1; f <= 2 * m + 1; ++f) {
      Value v{};
      if (f % 2 == 0) {
        const int i = f / 2;
        for (int c = 0; c < kMbaChannels; ++c)
          v[static_cast<size_t>(c)] = (at(i - 1)[static_cast<size_t>(c)] + 6.0f * at(i)[static_cast<size_t>(c)] +
                                       at(i + 1)[static_cast<size_t>(c)]) / 8.0f;
      } else {
        const int i = (f - 1) / 2;  // f = 2i + 1 (f = -1 gives i = -1)
        for (int c = 0; c < kMbaChannels; ++c)
          v[static_cast<size_t>(c)] = 0.5f * (at(i)[static_cast<size_t>(c)] + at(i + 1)[static_cast<size_t>(c)]);
      }
      dst[static_cast<size_t>(line) * outCount + (f + 1)] = v;
    }
  }
  return dst;
}

std::vector<Value> transpose(const std::vector<Value>& a, int cols, int rows) {
  std::vector<Value> t(a.size());
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) t[static_cast<size_t>(x) * rows + y] = a[static_cast<size_t>(y) * cols + x];
  return t;
}

MbaLattice refine(const MbaLattice& L) {
  int newCols = 0, newRows = 0;
  std::vector<Value> rowsDone = refine1D(L.phi, L.cols, L.rows, newCols);  // along x
  std::vector<Value> t = transpose(rowsDone, newCols, L.rows);
  std::vector<Value> colsDone = refine1D(t, L.rows, newCols, newRows);     // along y
  MbaLattice out;
  out.cols = newCols;
  out.rows = newRows;
  out.cell = 0.5f * L.cell;
  out.phi = transpose(colsDone, newRows, newCols);
  return out;
}

}  // namespace

std::array<float, kMbaChannels> MbaLattice::evaluate(float x, float y) const {
  const float u = x / cell, v = y / cell;
  const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
  float bu[4], bv[4];
  basis(u - static_cast<float>(iu), bu);
  basis(v - static_cast<float>(iv), bv);
  Value r{};
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 4; ++k) {
      const int cx = std::clamp(iu + k, 0, cols - 1), cy = std::clamp(iv + l, 0, rows - 1);
      const Value& p = phi[static_cast<size_t>(cy) * cols + cx];
      for (int c = 0; c < kMbaChannels; ++c) r[static_cast<size_t>(c)] += bu[k] * bv[l] * p[static_cast<size_t>(c)];
    }
  return r;
}

MbaLattice mbaApproximate(const std::vector<MbaPoint>& points, int width, int height, int finestCell) {
  const float coarse = static_cast<float>(std::max(width, height));
  int levels = 1;
  for (float h = coarse; h > static_cast<float>(std::max(finestCell, 1)) && levels < 16; h *= 0.5f) ++levels;
  // Level 0 spans the domain with m0 x n0 cells of size `coarse`; level l has m0 2^l x
  // n0 2^l cells, so every refinement lands exactly on the next level's lattice.
  const int m0 = std::max(1, static_cast<int>(std::ceil(static_cast<float>(width - 1) / coarse + 1e-6f)));
  const int n0 = std::max(1, static_cast<int>(std::ceil(static_cast<float>(height - 1) / coarse + 1e-6f)));

  std::vector<Value> residual(points.size());
  for (size_t i = 0; i < points.size(); ++i) residual[i] = points[i].z;

  MbaLattice total;
  std::vector<Footprint> fp(points.size());
  for (int l = 0; l < levels; ++l) {
    const float cell = coarse / static_cast<float>(1 << l);
    const int m = m0 << l, n = n0 << l;
    for (size_t i = 0; i < points.size(); ++i) fp[i] = footprint(points[i], cell, m + 3, n + 3);
    MbaLattice level = approximateLevel(fp, residual, m, n, cell);
    for (size_t i = 0; i < points.size(); ++i) {
      const Value f = evaluateAt(level, fp[i]);
      for (int c = 0; c < kMbaChannels; ++c) residual[i][static_cast<size_t>(c)] -= f[static_cast<size_t>(c)];
    }
    if (l == 0) {
      total = std::move(level);
    } else {
      total = refine(total);
      for (size_t i = 0; i < total.phi.size(); ++i)
        for (int c = 0; c < kMbaChannels; ++c) total.phi[i][static_cast<size_t>(c)] += level.phi[i][static_cast<size_t>(c)];
    }
  }
  return total;
}

}  // namespace hedcut::core
