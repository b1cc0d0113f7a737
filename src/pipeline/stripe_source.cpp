#include "pipeline/stripe_source.h"

#include <cstdio>
#include <sstream>

#include "core/grid_math.h"

namespace hedcut {
namespace {

// Enough digits that the float constants read back exactly.
std::string lit(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string unrolledMatchSource(int spacing, int radius) {
  const int taps = 2 * radius + 1;
  const float d = static_cast<float>(spacing);
  std::ostringstream o;
  o << "float bestShiftUnrolled(float w[" << taps << "]) {\n"
    << "  float bestCost = 1e30, bestX = 0.0, A, C, x, cost;\n";
  for (int m = 0; m < 2 * spacing; ++m) {
    const double lo = 0.5 * m;
    double sa = 0.0, aa = 0.0;
    std::ostringstream a, c;
    for (int k = 0; k < taps; ++k) {
      const core::StripeBranch b = core::stripeBranch(static_cast<float>(k - radius), static_cast<float>(lo + 0.25), d);
      sa += b.sigma * b.a;
      aa += static_cast<double>(b.a) * b.a;
      a << (b.sigma > 0 ? " + " : " - ") << "w[" << k << "]";
      c << " + " << lit(-2.0 * b.a) << " * w[" << k << "]";
    }
    o << "  A =" << a.str() << " - " << lit(sa) << ";\n"
      << "  C =" << c.str() << " + " << lit(aa) << ";\n"
      << "  x = clamp(A / " << lit(taps) << ", " << lit(lo) << ", " << lit(lo + 0.5) << ");\n"
      << "  cost = " << lit(taps) << " * x * x - 2.0 * x * A + C;\n"
      << "  if (cost < bestCost) { bestCost = cost; bestX = x; }\n";
  }
  o << "  return bestX;\n}\n";
  return o.str();
}

}  // namespace hedcut
