#include "vector/centreline.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace hedcut::vector {
namespace {

// The 8 neighbours, clockwise from north, as Zhang and Suen number them (P2 .. P9).
const std::array<cv::Point, 8> kRound{{{0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}}};

// Zhang and Suen's thinning (1984) of a 0/1 mask with a border of zeros, in place: two
// sub-iterations a pass remove boundary pixels that are neither end points nor needed
// for connectivity, until none is removed.
void thin(cv::Mat& m) {
  std::vector<cv::Point> remove;
  for (bool changed = true; changed;) {
    changed = false;
    for (int step = 0; step < 2; ++step) {
      remove.clear();
      for (int y = 1; y < m.rows - 1; ++y)
        for (int x = 1; x < m.cols - 1; ++x) {
          if (!m.at<uchar>(y, x)) continue;
          std::array<int, 8> p{};
          for (int k = 0; k < 8; ++k) p[k] = m.at<uchar>(y + kRound[k].y, x + kRound[k].x) ? 1 : 0;
          int b = 0, a = 0;
          for (int k = 0; k < 8; ++k) {
            b += p[k];
            a += (!p[k] && p[(k + 1) % 8]) ? 1 : 0;
          }
          if (b < 2 || b > 6 || a != 1) continue;
          // P2 P4 P6 and P4 P6 P8 in the first sub-iteration; P2 P4 P8 and P2 P6 P8 in the second.
          if (step == 0 ? (p[0] && p[2] && p[4]) || (p[2] && p[4] && p[6]) : (p[0] && p[2] && p[6]) || (p[0] && p[4] && p[6]))
            continue;
          remove.emplace_back(x, y);
        }
      for (const cv::Point& q : remove) m.at<uchar>(q) = 0;
      changed = changed || !remove.empty();
    }
  }
}

int neighbours(const cv::Mat& m, cv::Point q) {
  int n = 0;
  for (const cv::Point& d : kRound) n += m.at<uchar>(q + d) ? 1 : 0;
  return n;
}

// Where the ridge branches: three runs of neighbours or more round the pixel (a staircase
// step has three neighbours in two runs and is no branch).
bool isJunction(const cv::Mat& m, cv::Point q) {
  int runs = 0;
  for (int k = 0; k < 8; ++k) runs += (!m.at<uchar>(q + kRound[k]) && m.at<uchar>(q + kRound[(k + 1) % 8])) ? 1 : 0;
  return runs >= 3;
}

// Where the ridge ends: one run of neighbours, of one or two pixels side by side.
bool isEnd(const cv::Mat& m, cv::Point q) {
  const int n = neighbours(m, q);
  if (n == 1) return true;
  if (n != 2) return false;
  for (int k = 0; k < 8; ++k)
    if (m.at<uchar>(q + kRound[k]) && m.at<uchar>(q + kRound[(k + 1) % 8])) return true;
  return false;
}

}  // namespace

std::vector<Polyline> centrelines(const cv::Mat& lines, float minLength) {
  CV_Assert(lines.type() == CV_32FC1);
  // The ink, with a border of paper so that every pixel has eight neighbours.
  cv::Mat ink = cv::Mat::zeros(lines.rows + 2, lines.cols + 2, CV_8U);
  for (int y = 0; y < lines.rows; ++y)
    for (int x = 0; x < lines.cols; ++x) ink.at<uchar>(y + 1, x + 1) = lines.at<float>(y, x) < 0.5f ? 1 : 0;
  cv::Mat dist;  // each ink pixel's distance to the nearest paper pixel
  cv::distanceTransform(ink, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat skel = ink.clone();
  thin(skel);

  // Chains from each end point and junction, then what is left: loops. A junction (three
  // neighbours or more) ends every chain that reaches it and may start several.
  cv::Mat used = cv::Mat::zeros(skel.size(), CV_8U);
  std::vector<std::vector<cv::Point>> chains;
  auto walk = [&](cv::Point start, cv::Point first) {
    std::vector<cv::Point> c{start, first};
    used.at<uchar>(first) = 1;
    cv::Point at = first;
    while (!isJunction(skel, at) && !isEnd(skel, at)) {
      cv::Point next(-1, -1);
      // 4-neighbours first, so that a diagonal step is not taken past a corner.
      for (int pass = 0; pass < 2 && next.x < 0; ++pass)
        for (int k = pass; k < 8; k += 2) {
          const cv::Point q = at + kRound[k];
          if (skel.at<uchar>(q) && q != c[c.size() - 2] && !used.at<uchar>(q)) {
            next = q;
            break;
          }
        }
      if (next.x < 0) {
        // Back at the start (a loop), or at a used pixel.
        for (const cv::Point& d : kRound)
          if (at + d == start && c.size() > 3) c.push_back(start);
        break;
      }
      used.at<uchar>(next) = 1;
      c.push_back(next);
      at = next;
    }
    chains.push_back(std::move(c));
  };
  for (int y = 1; y < skel.rows - 1; ++y)
    for (int x = 1; x < skel.cols - 1; ++x) {
      const cv::Point q(x, y);
      if (!skel.at<uchar>(q) || !(isJunction(skel, q) || isEnd(skel, q) || neighbours(skel, q) == 0)) continue;
      used.at<uchar>(q) = 1;
      for (const cv::Point& d : kRound) {
        const cv::Point r = q + d;
        if (skel.at<uchar>(r) && !used.at<uchar>(r)) walk(q, r);
      }
      if (neighbours(skel, q) == 0) chains.push_back({q});  // a dot of a line
    }
  for (int y = 1; y < skel.rows - 1; ++y)
    for (int x = 1; x < skel.cols - 1; ++x) {
      const cv::Point q(x, y);
      if (!skel.at<uchar>(q) || used.at<uchar>(q)) continue;
      used.at<uchar>(q) = 1;
      for (const cv::Point& d : kRound)
        if (skel.at<uchar>(q + d) && !used.at<uchar>(q + d)) {
          walk(q, q + d);
          break;
        }
    }

  std::vector<Polyline> out;
  for (const auto& c : chains) {
    const bool fromJunction = isJunction(skel, c.front()) || isJunction(skel, c.back());
    const bool bothJunctions = isJunction(skel, c.front()) && isJunction(skel, c.back());
    if (fromJunction && !bothJunctions && static_cast<float>(c.size()) < minLength + 1.0f) continue;  // a spur
    Polyline pl;
    double width = 0.0;
    for (const cv::Point& q : c) {
      pl.points.emplace_back(static_cast<float>(q.x) - 0.5f, static_cast<float>(q.y) - 0.5f);  // unpadded centres
      width += 2.0 * dist.at<float>(q) - 1.0;
    }
    pl.width = static_cast<float>(std::max(1.0, width / static_cast<double>(c.size())));
    smoothPolyline(pl.points);
    out.push_back(std::move(pl));
  }
  return out;
}

void useCentrelines(Scene& scene, const cv::Mat& lines) {
  scene.lineLoops.clear();
  scene.lineStrokes = lines.empty() ? std::vector<Polyline>{} : centrelines(lines);
}

}  // namespace hedcut::vector
