#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "core/params.h"

namespace hedcut {
namespace {

struct Field {
  ParamRange range;
  std::function<double(const PipelineParams&)> get;
};

// Every numeric parameter with its range: the one place the ranges are written (the
// command line's options take theirs from paramRange()).
const std::vector<Field>& fields() {
  using P = PipelineParams;
  static const std::vector<Field> f{
      {{"spacing", 2, 64}, [](const P& p) { return p.spacing; }},
      {{"radius", 0, 64}, [](const P& p) { return p.radius; }},
      {{"iterations", 0, 100}, [](const P& p) { return p.iterations; }},
      {{"coarseIterations", 0, 100}, [](const P& p) { return p.coarseIterations; }},
      {{"fineIterations", 0, 100}, [](const P& p) { return p.fineIterations; }},
      {{"phaseSmoothing", 0, 8}, [](const P& p) { return p.phaseSmoothing; }},
      {{"enhanceIterations", 0, 20}, [](const P& p) { return p.enhanceIterations; }},
      {{"enhanceReach", 0, 2}, [](const P& p) { return p.enhanceReach; }},
      {{"isophoteLevels", 0, 4}, [](const P& p) { return p.isophoteLevels; }},
      {{"sMaxRelative", 0, 100}, [](const P& p) { return p.sMaxRelative; }},
      {{"lineScale", 0, 16}, [](const P& p) { return p.lineScale; }},
      {{"delta", 0, 8}, [](const P& p) { return p.delta; }},
      {{"toneSigma", 0, 20}, [](const P& p) { return p.toneSigma; }},
      {{"toneFitRounds", 0, 8}, [](const P& p) { return p.toneFitRounds; }},
      {{"toneFitLimit", 0, 1}, [](const P& p) { return p.toneFitLimit; }},
      {{"mbaFinestCell", 2, 4096}, [](const P& p) { return p.mbaFinestCell; }},
      {{"tileGap", 0, 64}, [](const P& p) { return p.tileGap; }},
      {{"tone.contrast", 0, 10}, [](const P& p) { return p.tone.contrast; }},
      {{"tone.gamma", 0.05, 20}, [](const P& p) { return p.tone.gamma; }},
      {{"etf.radius", 1, 32}, [](const P& p) { return p.etf.radius; }},
      {{"etf.iterations", 0, 10}, [](const P& p) { return p.etf.iterations; }},
      {{"etf.warmIterations", 0, 10}, [](const P& p) { return p.etf.warmIterations; }},
      {{"etf.eta", 0, 100}, [](const P& p) { return p.etf.eta; }},
      {{"fdog.sigmaC", 0.1, 10}, [](const P& p) { return p.fdog.sigmaC; }},
      {{"fdog.rho", 0, 1}, [](const P& p) { return p.fdog.rho; }},
      {{"fdog.sigmaM", 0.1, 20}, [](const P& p) { return p.fdog.sigmaM; }},
      {{"fdog.tau", 0, 2}, [](const P& p) { return p.fdog.tau; }},
      {{"fdog.hysteresis", 0, 1}, [](const P& p) { return p.fdog.hysteresis; }},
      {{"styleHysteresis", 0, 10}, [](const P& p) { return p.styleHysteresis; }},
      {{"warmIterations", 0, 100}, [](const P& p) { return p.warmIterations; }},
      {{"fieldBlend", 0, 1}, [](const P& p) { return p.fieldBlend; }},
      {{"etfBlend", 0, 1}, [](const P& p) { return p.etfBlend; }},
      {{"fieldTurnReach", 0, 64}, [](const P& p) { return p.fieldTurnReach; }},
      {{"refineThreshold", 0, 10}, [](const P& p) { return p.refineThreshold; }},
      {{"refineRiseWeight", 0, 1}, [](const P& p) { return p.refineRiseWeight; }},
      {{"edgeReach", 0, 4}, [](const P& p) { return p.edgeReach; }},
      {{"refreshPeriod", 0, 100000}, [](const P& p) { return p.refreshPeriod; }},
      {{"carryTolerance", 0, 64}, [](const P& p) { return p.carryTolerance; }},
      // An absolute s_max; unset (-1) is validate()'s own case.
      {{"sMax", 0, 1000}, [](const P& p) { return p.sMax; }},
      {{"adaptive.minScale", 0.25, 1}, [](const P& p) { return p.adaptive.minScale; }},
      {{"adaptive.maxScale", 0.25, 1}, [](const P& p) { return p.adaptive.maxScale; }},
  };
  return f;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

const std::vector<ParamRange>& paramRanges() {
  static const std::vector<ParamRange> r = [] {
    std::vector<ParamRange> out;
    for (const Field& f : fields()) out.push_back(f.range);
    return out;
  }();
  return r;
}

const ParamRange& paramRange(const char* field) {
  for (const ParamRange& r : paramRanges())
    if (std::string(r.field) == field) return r;
  throw std::out_of_range(std::string("paramRange: no parameter named ") + field);
}

std::vector<ParamError> validate(const PipelineParams& p) {
  std::vector<ParamError> errors;
  for (const Field& f : fields()) {
    const std::string name = f.range.field;
    const double v = f.get(p);
    if (name == "sMax" && v == -1.0) continue;  // unset: sMaxRelative applies
    if (!std::isfinite(v)) errors.push_back({name, "not a finite number"});
    else if (v < f.range.lo || v > f.range.hi)
      errors.push_back({name, number(v) + " is not in " + number(f.range.lo) + " to " + number(f.range.hi)});
  }
  if (p.adaptive.enabled && p.adaptive.minScale > p.adaptive.maxScale)
    errors.push_back({"adaptive.minScale", "above adaptive.maxScale"});
  return errors;
}

std::string workSpacingProblem(int workSpacing) {
  const ParamRange& r = paramRange("spacing");
  if (workSpacing == 0 || (workSpacing >= r.lo && workSpacing <= r.hi)) return {};
  return "must be 0 (the picture's own pixels) or a spacing of " + std::to_string(static_cast<int>(r.lo)) + " to " +
         std::to_string(static_cast<int>(r.hi)) + " px";
}

WorkingSize workingSize(const PipelineParams& p, int width, int height, int workSpacing) {
  WorkingSize w{width, height, 1.0};
  if (workSpacing <= 0 || p.spacing <= workSpacing || p.style == Style::Mosaic || width <= 0 || height <= 0) return w;
  w.scale = static_cast<double>(workSpacing) / static_cast<double>(p.spacing);
  w.width = std::max(1, static_cast<int>(std::lround(width * w.scale)));
  w.height = std::max(1, static_cast<int>(std::lround(height * w.scale)));
  return w;
}

PipelineParams workingParams(const PipelineParams& p, const WorkingSize& w, int workSpacing) {
  if (!w.reduced()) return p;
  PipelineParams q = p;
  const float s = static_cast<float>(w.scale);
  q.spacing = workSpacing;
  if (p.radius > 0) q.radius = std::max(1, static_cast<int>(std::lround(p.radius * w.scale)));
  if (p.sMax >= 0.0f) q.sMax = p.sMax * s;
  if (p.lineScale > 0.0f) q.lineScale = p.lineScale * s;
  q.styleHysteresis = p.styleHysteresis * s;
  return q;
}

}  // namespace hedcut
