#pragma once
// The command-line options shared by hedcut and hedcut-quality, bound to PipelineParams.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <string>

#include "core/params.h"

namespace hedcut::app {

// NaN passes every range check (each comparison with it is false), and "inf" or 1e999
// parse as infinities: every floating-point option carries this check as well.
inline CLI::Validator finite() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end != s.c_str() && !std::isfinite(v)) return "not a finite number: " + s;
        return {};
      },
      "");
}

// A colour: #rrggbb, #rgb (hex, the # optional) or one of a few names. Empty on a bad one.
inline std::optional<std::array<std::uint8_t, 3>> parseColour(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const std::map<std::string, std::string> names{
      {"black", "000000"}, {"white", "ffffff"}, {"cream", "f5ecd7"}, {"sepia", "704214"},
      {"navy", "1f2a44"},  {"red", "b3261e"},   {"blue", "1d4e89"},  {"green", "2e6b3a"}};
  if (auto it = names.find(s); it != names.end()) s = it->second;
  if (!s.empty() && s[0] == '#') s.erase(0, 1);
  if (s.size() == 3) s = {s[0], s[0], s[1], s[1], s[2], s[2]};
  if (s.size() != 6 || s.find_first_not_of("0123456789abcdef") != std::string::npos) return std::nullopt;
  std::array<std::uint8_t, 3> rgb{};
  for (size_t i = 0; i < 3; ++i) rgb[i] = static_cast<std::uint8_t>(std::stoi(s.substr(2 * i, 2), nullptr, 16));
  return rgb;
}

inline std::string colourText(const std::array<std::uint8_t, 3>& rgb) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

inline void addColourOption(CLI::App& app, const char* name, std::array<std::uint8_t, 3>& target, const char* help) {
  app.add_option_function<std::string>(name, [&target](const std::string& v) { target = *parseColour(v); }, help)
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return parseColour(v) ? std::string() : "not a colour (#rrggbb, #rgb, or black, white, cream, sepia, navy, "
                                                     "red, blue, green): " + v;
          },
          "COLOUR"))
      ->default_str(colourText(target));
}

// "MIN,MAX" of --adaptive-spacing, each in [0.25, 1] and MIN <= MAX; empty: the defaults.
inline std::optional<std::pair<float, float>> parseScaleRange(const std::string& v) {
  if (v.empty()) return std::pair{AdaptiveSpacing{}.minScale, AdaptiveSpacing{}.maxScale};
  const size_t comma = v.find(',');
  if (comma == std::string::npos) return std::nullopt;
  try {
    size_t a = 0, b = 0;
    const float lo = std::stof(v.substr(0, comma), &a), hi = std::stof(v.substr(comma + 1), &b);
    if (a != comma || b != v.size() - comma - 1) return std::nullopt;
    if (!(lo >= 0.25f && hi <= 1.0f && lo <= hi)) return std::nullopt;
    return std::pair{lo, hi};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

inline void addPipelineOptions(CLI::App& app, PipelineParams& p) {
  app.add_option("-d,--spacing", p.spacing, "grid spacing d in pixels (paper: 6)")
      ->check(CLI::Range(2, 64))->capture_default_str();
  app.add_option("-r,--radius", p.radius, "stripe window radius r; 0 means r = d")
      ->check(CLI::Range(0, 64))->capture_default_str();
  app.add_option("--iterations", p.iterations,
                 "stripe-synthesis iterations per pattern (video frames; stills without the coarse start)")
      ->check(CLI::Range(0, 100))->capture_default_str();
  app.add_option("--coarse-iterations", p.coarseIterations,
                 "stills: stripe-synthesis iterations per pattern at half the resolution first, then --fine-iterations "
                 "at full resolution in place of --iterations: better aligned grids, truer flat tone, in less time (not in "
                 "the paper; taken where d and r are even and at least 6, with the split window and a fixed spacing; "
                 "0 = off: --iterations at full resolution, as video frames)")
      ->check(CLI::Range(0, 100))->capture_default_str();
  app.add_option("--fine-iterations", p.fineIterations,
                 "stills: stripe-synthesis iterations per pattern at full resolution after the coarse ones")
      ->check(CLI::Range(0, 100))->capture_default_str();
  app.add_option("--phase-smoothing", p.phaseSmoothing,
                 "passes of a phase-preserving 3 x 3 mean of the grid's phases after synthesis: rounder dots, truer "
                 "tone, steadier video (not in the paper; 0 = off)")
      ->check(CLI::Range(0, 8))->capture_default_str();
  app.add_flag("--enhance-dots", p.enhanceDots,
               "dot-shape enhancement (paper 6.4): dots re-centred in the Voronoi cells of the grid's intersections, "
               "rounder and more evenly spaced where the grid is deformed, as near the flow's singularities");
  app.add_option("--enhance-iterations", p.enhanceIterations,
                 "dot-shape enhancement: stripe-synthesis passes per pattern that join the re-centred cells")
      ->check(CLI::Range(0, 20))->capture_default_str();
  app.add_option("--enhance-reach", p.enhanceReach,
                 "dot-shape enhancement: the re-centred phases weigh 1 at a cell's centre, falling to 0 at this share "
                 "of d from it")
      ->check(finite())->check(CLI::Range(0.0f, 2.0f))->capture_default_str();
  app.add_option_function<std::string>(
         "--adaptive-spacing",
         [&p](const std::string& v) {
           const auto r = *parseScaleRange(v);
           p.adaptive = {.enabled = true, .minScale = r.first, .maxScale = r.second};
         },
         "tone-adaptive spacing (paper 5.2, 7.2): the grid's local spacing is d times a scale from MIN at black to "
         "MAX at white, so dark tone gets denser, smaller primitives; MIN,MAX in [0.25, 1] (default 0.5,1)")
      ->expected(0, 1)
      ->type_name("[MIN,MAX]")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return parseScaleRange(v) ? std::string()
                                      : "not MIN,MAX with 0.25 <= MIN <= MAX <= 1: " + v +
                                            " (to use the default range, put the inputs before the option)";
          },
          "MIN,MAX"));
  app.add_option("-q,--isophotes", p.isophoteLevels, "isophote quantisation levels q (0 = none)")
      ->check(CLI::Range(0, 4))->capture_default_str();
  app.add_option("--smax", p.sMax,
                 "hatch where the dot radius exceeds this many pixels; 0 = pure hatching. Given, it wins over "
                 "--smax-rel (default: --smax-rel x d)")
      ->check(finite())->check(CLI::Range(0.0f, 1000.0f));
  app.add_option("--smax-rel", p.sMaxRelative,
                 "s_max as a share of the spacing d, the same look at every d (the paper's 3 px at d = 6)")
      ->check(finite())->check(CLI::Range(0.0f, 100.0f))->capture_default_str();
  app.add_option("--line-scale", p.lineScale,
                 "feature-line width: a factor on FDoG's sigmas; 0 = d / 6, lines that keep their weight at every d")
      ->check(finite())->check(CLI::Range(0.0f, 16.0f))->capture_default_str();
  app.add_option("--delta", p.delta, "antialiasing: ink is the covered share of a delta x delta px square about each pixel (0 = hard)")
      ->check(finite())->check(CLI::Range(0.0f, 8.0f))->capture_default_str();
  app.add_option("--tone-sigma", p.toneSigma, "Gaussian smoothing of the tone map, pixels")
      ->check(finite())->check(CLI::Range(0.0f, 20.0f))->capture_default_str();
  app.add_option("--tone-fit", p.toneFitRounds,
                 "rounds of tone feedback: the render compared with the tone map a few dots wide and the primitives' "
                 "sizes corrected (0 = the paper's render as is)")
      ->check(CLI::Range(0, 8))->capture_default_str();
  app.add_option("--seed", p.seed, "seed of the hashed t1 start")->capture_default_str();
  app.add_flag("!--no-lines", p.drawLines, "leave the feature lines out of the output");
  app.add_option("--contrast", p.tone.contrast, "tone control before the pipeline: contrast about mid-grey (1 = as is)")
      ->check(finite())->check(CLI::Range(0.0f, 10.0f))->capture_default_str();
  app.add_option("--gamma", p.tone.gamma, "tone control: luminance^(1/gamma); above 1 lightens the mid-tones")
      ->check(finite())->check(CLI::Range(0.05f, 20.0f))->capture_default_str();
  app.add_flag("--auto-levels", p.tone.autoLevels,
               "stretch the luminance between its 0.5 % and 99.5 % points and lift or lower the mid-tones to 0.45, "
               "for low-key footage (video: smoothed over frames, reset at scene cuts)");
  const std::map<std::string, Background> backgrounds{{"keep", Background::Keep}, {"paper", Background::Paper}};
  app.add_option("--background", p.tone.background,
                 "paper: leave flat or near-white regions white paper (features inside are still drawn); keep: "
                 "render them like the rest")
      ->transform(CLI::CheckedTransformer(backgrounds, CLI::ignore_case))->capture_default_str();
  const std::map<std::string, Style> styles{{"hedcut", Style::Hedcut}, {"mosaic", Style::Mosaic}};
  app.add_option("--style", p.style,
                 "hedcut: dots, hatching and lines; mosaic: the paper's tile mosaics, a square per grid cell in the "
                 "input's colour (colour output)")
      ->transform(CLI::CheckedTransformer(styles, CLI::ignore_case))->capture_default_str();
  app.add_option("--tile-gap", p.tileGap, "mosaic: the gap s between neighbouring tiles, px (side sqrt(N) - s)")
      ->check(finite())->check(CLI::Range(0.0f, 64.0f))->capture_default_str();
  addColourOption(app, "--ink", p.ink, "ink colour; with anything but black ink on white paper the output is colour");
  addColourOption(app, "--paper", p.paper, "paper colour");
  const std::map<std::string, StripeWindow> windows{{"split", StripeWindow::Split}, {"paper", StripeWindow::Paper}};
  app.add_option("--window", p.window, "stripe window: split (fast) or paper (full oriented window)")
      ->transform(CLI::CheckedTransformer(windows, CLI::ignore_case))->capture_default_str();
  const std::map<std::string, DotModel> models{{"appendix-b", DotModel::AppendixB}, {"exact", DotModel::Exact}};
  app.add_option("--dot-model", p.dotModel, "dot radius above d/2: appendix-b or exact")
      ->transform(CLI::CheckedTransformer(models, CLI::ignore_case))->capture_default_str();
  app.add_option("--mba-cell", p.mbaFinestCell, "finest MBA lattice spacing in pixels (larger: smoother field)")
      ->check(CLI::Range(2, 4096))->capture_default_str();
  app.add_option("--etf-iterations", p.etf.iterations, "edge-tangent-flow smoothing iterations (Kang et al.: 2 to 3)")
      ->check(CLI::Range(0, 10))->capture_default_str();
  app.add_option("--etf-warm-iterations", p.etf.warmIterations,
                 "video: edge-tangent-flow iterations on frames warm-started from the previous one")
      ->check(CLI::Range(0, 10))->capture_default_str();
  app.add_option("--fdog-tau", p.fdog.tau, "FDoG threshold tau on 1 + tanh(H)")
      ->check(finite())->check(CLI::Range(0.0f, 2.0f))->capture_default_str();
  app.add_option("--style-hysteresis", p.styleHysteresis,
                 "video: where the previous frame hatched, hatching goes on while the dot radius exceeds s_max minus "
                 "this (px); elsewhere it starts at s_max")
      ->check(finite())->check(CLI::Range(0.0f, 10.0f))->capture_default_str();
  app.add_option("--line-hysteresis", p.fdog.hysteresis,
                 "video: a line of the previous frame stays while H < (1 - this) x the threshold's H; a new one needs "
                 "(1 + this) x it")
      ->check(finite())->check(CLI::Range(0.0f, 1.0f))->capture_default_str();
}

}  // namespace hedcut::app
