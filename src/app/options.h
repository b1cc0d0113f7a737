#pragma once
// The pipeline's options, shared by hedcut, hedcut-quality and hedcut-preview: one row each
// in pipelineRows() (option_table.h), bound to PipelineParams.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <algorithm>
#include <sstream>
#include <type_traits>
#include <string>

#include "app/option_table.h"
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

// A number as a person writes it: 0.05 for a float's 0.05f, 1000000000 for 1e9, the
// fewest digits that read back as the same value (CLI11's Range prints 0.050000 and
// 1000000000.000000).
template <class T>
std::string numberText(T v) {
  if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else {
    if (std::abs(v) < T(1e15) && v == std::trunc(v)) return std::to_string(static_cast<long long>(v));
    char buf[40];
    for (int digits = 1; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, static_cast<double>(v));
      if (static_cast<T>(std::strtod(buf, nullptr)) == v) break;
    }
    return buf;
  }
}

// CLI11's Range (a value in [lo, hi], "TYPE in [lo - hi]" in the help), its bounds written
// by numberText in its help and in its message.
template <class T>
CLI::Validator range(T lo, T hi) {
  CLI::Validator v(
      [lo, hi](std::string& input) -> std::string {
        T value;
        if (!CLI::detail::lexical_cast(input, value) || value < lo || value > hi)
          return "Value " + input + " not in range " + numberText(lo) + " to " + numberText(hi);
        return {};
      },
      std::string(CLI::detail::type_name<T>()) + " in [" + numberText(lo) + " - " + numberText(hi) + "]");
  return v;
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

inline CLI::Option* addColourOption(CLI::App& app, const char* name, std::array<std::uint8_t, 3>& target,
                                   const char* help) {
  return app.add_option_function<std::string>(name, [&target](const std::string& v) { target = *parseColour(v); }, help)
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            return parseColour(v) ? std::string() : "not a colour (#rrggbb, #rgb, or black, white, cream, sepia, navy, "
                                                     "red, blue, green): " + v;
          },
          "COLOUR"))
      ->default_str(colourText(target));
}

// --paper: a colour, or none (PipelineParams::paperNone).
inline CLI::Option* addPaperOption(CLI::App& app, PipelineParams& p) {
  return app.add_option_function<std::string>(
                "--paper",
                [&p](const std::string& v) {
                  std::string lower = v;
                  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
                  p.paperNone = lower == "none";
                  if (!p.paperNone) p.paper = *parseColour(v);
                },
                "paper colour, or none: no paper (a PNG or TIFF transparent where there is no ink, an SVG or PDF without its "
                "paper rectangle; not for JPEG or video)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            std::string lower = v;
            for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
            return lower == "none" || parseColour(v) ? std::string()
                                                     : "not a colour (#rrggbb, #rgb, or black, white, cream, sepia, "
                                                       "navy, red, blue, green) or none: " + v;
          },
          "COLOUR|none"))
      ->default_str(p.paperNone ? "none" : colourText(p.paper));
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

// `bind`, with the library's checks of PipelineParams' `field` added to the option it makes
// when the library gives the field a range (paramRanges(), the one place ranges are
// written): that range, in the option's own type, and for a float a finite value first
// (NaN passes every range check).
template <class Bind>
auto withLibraryChecks(const char* field, Bind bind) {
  return [field, bind](CLI::App& app, auto& v) {
    CLI::Option* o = bind(app, v);
    using T = std::remove_reference_t<decltype(v)>;
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const auto& all = paramRanges();
      const auto r = std::find_if(all.begin(), all.end(), [&](const ParamRange& x) { return std::string(x.field) == field; });
      if (r != all.end()) {
        if constexpr (std::is_floating_point_v<T>) o->check(finite());
        o->check(range(static_cast<T>(r->lo), static_cast<T>(r->hi)));
      }
    }
    return o;
  };
}

// The enums' names, for their options' transformers and their preset values alike.
inline const std::map<std::string, Background>& backgroundNames() {
  static const std::map<std::string, Background> m{{"keep", Background::Keep}, {"paper", Background::Paper}};
  return m;
}
inline const std::map<std::string, Style>& styleNames() {
  static const std::map<std::string, Style> m{{"hedcut", Style::Hedcut}, {"mosaic", Style::Mosaic}, {"tsp", Style::Tsp}};
  return m;
}
inline const std::map<std::string, StripeWindow>& windowNames() {
  static const std::map<std::string, StripeWindow> m{{"split", StripeWindow::Split}, {"paper", StripeWindow::Paper}};
  return m;
}
inline const std::map<std::string, DotModel>& dotModelNames() {
  static const std::map<std::string, DotModel> m{{"appendix-b", DotModel::AppendixB}, {"exact", DotModel::Exact}};
  return m;
}

inline const std::map<std::string, Hatching>& hatchingNames() {
  static const std::map<std::string, Hatching> m{{"cross", Hatching::Cross}, {"along", Hatching::Along}};
  return m;
}

// The pipeline's options: one row each (option_table.h), every one of them in presets.
// The defaults are PipelineParams' own (capture_default_str reads them from the member).
inline const std::vector<OptionRow<PipelineParams>>& pipelineRows() {
  using P = PipelineParams;
  using R = OptionRow<P>;
  auto enumRow = []<class E>(const char* field, unsigned applies, auto get, const char* name, const char* help,
                             const std::map<std::string, E>& (*names)()) {
    return rowValued<P>(
        field, applies, get,
        [name, help, names](CLI::App& app, E& v) {
          std::vector<std::string> list;
          for (const auto& [n, e] : names()) list.push_back(n);
          return app.add_option(name, v, help)
              ->transform(oneOf(list, [names](const std::string& n) {
                return std::to_string(static_cast<std::underlying_type_t<E>>(names().at(n)));
              }))
              ->default_str(enumName(v, names()).template get<std::string>());
        },
        [names](E v) { return enumName(v, names()); });
  };
  // A row of a PipelineParams field: the library's checks come with it (withLibraryChecks).
  auto prow = [](const char* field, unsigned applies, auto get, auto bind) {
    return row<P>(field, applies, get, withLibraryChecks(field, bind));
  };
  auto prowValued = [](const char* field, unsigned applies, auto get, auto bind, auto value) {
    return rowValued<P>(field, applies, get, withLibraryChecks(field, bind), value);
  };
  static const std::vector<R> rows{
      inGroup(kLook, prow("spacing", kAll, [](auto& p) -> auto& { return p.spacing; }, [](CLI::App& app, int& v) {
        return app.add_option("-d,--spacing", v, "grid spacing d in pixels; default: max(6, the picture's shorter side / 100), the "
                                  "paper's 6 up to about 650 px and a hundred dots across a larger one")
            ->default_str("auto");
      })),
      inGroup(kMethod, prow("radius", kAll, [](auto& p) -> auto& { return p.radius; }, [](CLI::App& app, int& v) {
        return app.add_option("-r,--radius", v, "stripe window radius r; 0 means r = d")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("iterations", kAll, [](auto& p) -> auto& { return p.iterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--iterations", v,
                              "stripe-synthesis iterations per pattern (video frames; stills without the coarse start)")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("coarseIterations", kStill, [](auto& p) -> auto& { return p.coarseIterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--coarse-iterations", v,
                 "stills: stripe-synthesis iterations per pattern at half the resolution first, then --fine-iterations "
                 "at full resolution in place of --iterations: better aligned grids, truer flat tone, in less time (not in "
                 "the paper; taken where d and r are even and at least 6, with the split window and a fixed spacing; "
                 "0 = off: --iterations at full resolution, as video frames)")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("fineIterations", kStill, [](auto& p) -> auto& { return p.fineIterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--fine-iterations", v,
                 "stills: stripe-synthesis iterations per pattern at full resolution after the coarse ones")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("phaseSmoothing", kAll, [](auto& p) -> auto& { return p.phaseSmoothing; }, [](CLI::App& app, int& v) {
        return app.add_option("--phase-smoothing", v,
                 "passes of a phase-preserving 3 x 3 mean of the grid's phases after synthesis: rounder dots, truer "
                 "tone, steadier video (not in the paper; 0 = off)")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("enhanceDots", kAll, [](auto& p) -> auto& { return p.enhanceDots; }, [](CLI::App& app, bool& v) {
        return app.add_flag("--enhance-dots", v,
               "dot-shape enhancement (paper 6.4): dots re-centred in the Voronoi cells of the grid's intersections, "
               "rounder and more evenly spaced where the grid is deformed, as near the flow's singularities");
      })),
      inGroup(kMethod, prow("enhanceIterations", kAll, [](auto& p) -> auto& { return p.enhanceIterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--enhance-iterations", v,
                 "dot-shape enhancement: stripe-synthesis passes per pattern that join the re-centred cells")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("enhanceReach", kAll, [](auto& p) -> auto& { return p.enhanceReach; }, [](CLI::App& app, float& v) {
        return app.add_option("--enhance-reach", v,
                 "dot-shape enhancement: the re-centred phases weigh 1 at a cell's centre, falling to 0 at this share "
                 "of d from it")
            ->capture_default_str();
      })),
      inGroup(kLook, prowValued("adaptive", kAll, [](auto& p) -> auto& { return p.adaptive; }, [](CLI::App& app, AdaptiveSpacing& a) {
        return app.add_option_function<std::string>(
               "--adaptive-spacing",
               [&a](const std::string& v) {
                 const auto r = *parseScaleRange(v);
                 a = {.enabled = true, .minScale = r.first, .maxScale = r.second};
               },
               "tone-adaptive spacing (paper 5.2, 7.2): the grid's local spacing is d times a scale from MIN at black "
               "to MAX at white, so dark tone gets denser, smaller primitives; MIN,MAX in [0.25, 1] (default 0.5,1)")
            ->expected(0, 1)
            ->type_name("[MIN,MAX]")
            ->check(CLI::Validator(
                [](std::string& v) -> std::string {
                  return parseScaleRange(v) ? std::string()
                                            : "not MIN,MAX with 0.25 <= MIN <= MAX <= 1: " + v +
                                                  " (to use the default range, put the inputs before the option)";
                },
                "MIN,MAX"));
      }, [](const AdaptiveSpacing& a) -> nlohmann::json {
        if (!a.enabled) return nullptr;
        std::ostringstream t;
        t << shortest(a.minScale) << "," << shortest(a.maxScale);
        return t.str();
      })),
      inGroup(kLook, prow("isophoteLevels", kAll, [](auto& p) -> auto& { return p.isophoteLevels; }, [](CLI::App& app, int& v) {
        return app.add_option("-q,--isophotes", v, "isophote quantisation levels q (0 = none)")
            ->capture_default_str();
      })),
      inGroup(kLook, prowValued("sMax", kAll, [](auto& p) -> auto& { return p.sMax; }, [](CLI::App& app, float& v) {
        return app.add_option("--smax", v,
                 "hatch where the dot radius exceeds this many pixels; 0 = pure hatching. Given, it wins over "
                 "--smax-rel (default: --smax-rel x d)");
      }, [](float v) -> nlohmann::json { return v >= 0.0f ? nlohmann::json(shortest(v)) : nlohmann::json(nullptr); })),
      inGroup(kLook, prow("sMaxRelative", kAll, [](auto& p) -> auto& { return p.sMaxRelative; }, [](CLI::App& app, float& v) {
        return app.add_option("--smax-rel", v,
                 "s_max as a share of the spacing d, the same look at every d (the paper's 3 px at d = 6)")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("lineScale", kAll, [](auto& p) -> auto& { return p.lineScale; }, [](CLI::App& app, float& v) {
        return app.add_option("--line-scale", v,
                 "feature-line width: a factor on FDoG's sigmas; 0 = d / 6, lines that keep their weight at every d")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("delta", kAll, [](auto& p) -> auto& { return p.delta; }, [](CLI::App& app, float& v) {
        return app.add_option("--delta", v,
                 "antialiasing: ink is the covered share of a delta x delta px square about each pixel (0 = hard)")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("toneSigma", kAll, [](auto& p) -> auto& { return p.toneSigma; }, [](CLI::App& app, float& v) {
        return app.add_option("--tone-sigma", v, "Gaussian smoothing of the tone map, pixels")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("toneFitRounds", kAll, [](auto& p) -> auto& { return p.toneFitRounds; }, [](CLI::App& app, int& v) {
        return app.add_option("--tone-fit", v,
                 "rounds of tone feedback: the render compared with the tone map a few dots wide and the primitives' "
                 "sizes corrected (0 = the paper's render as is)")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("seed", kAll, [](auto& p) -> auto& { return p.seed; }, [](CLI::App& app, std::uint32_t& v) {
        return app.add_option("--seed", v, "seed of the hashed t1 start")->capture_default_str();
      })),
      inGroup(kLook, prowValued("drawLines", kAll, [](auto& p) -> auto& { return p.drawLines; }, [](CLI::App& app, bool& v) {
        return app.add_flag("!--no-lines", v, "leave the feature lines out of the output");
      }, [](bool draw) { return !draw; })),
      inGroup(kLook, prow("tone.contrast", kAll, [](auto& p) -> auto& { return p.tone.contrast; }, [](CLI::App& app, float& v) {
        return app.add_option("--contrast", v, "tone control before the pipeline: contrast about mid-grey (1 = as is)")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("tone.gamma", kAll, [](auto& p) -> auto& { return p.tone.gamma; }, [](CLI::App& app, float& v) {
        return app.add_option("--gamma", v, "tone control: luminance^(1/gamma); above 1 lightens the mid-tones")
            ->capture_default_str();
      })),
      inGroup(kLook, prow("tone.autoLevels", kAll, [](auto& p) -> auto& { return p.tone.autoLevels; }, [](CLI::App& app, bool& v) {
        return app.add_flag("--auto-levels", v,
               "stretch the luminance between its 0.5 % and 99.5 % points and lift or lower the mid-tones to 0.45, "
               "for low-key footage (video: smoothed over frames, reset at scene cuts)");
      })),
      inGroup(kLook, enumRow("tone.background", kAll, [](auto& p) -> auto& { return p.tone.background; }, "--background",
              "paper: leave flat or near-white regions white paper (features inside are still drawn); keep: render "
              "them like the rest", &backgroundNames)),
      inGroup(kLook, enumRow("style", kAll, [](auto& p) -> auto& { return p.style; }, "--style",
              "hedcut: dots, hatching and lines; mosaic: the paper's tile mosaics, a square per grid cell in the "
              "input's colour (colour output); tsp (SVG/PDF): the dots as one continuous pen line through their "
              "centres, each a loop of its size on the way", &styleNames)),
      inGroup(kLook, prow("tileGap", kAll, [](auto& p) -> auto& { return p.tileGap; }, [](CLI::App& app, float& v) {
        return app.add_option("--tile-gap", v, "mosaic: the gap s between neighbouring tiles, px (side sqrt(N) - s)")
            ->capture_default_str();
      })),
      inGroup(kLook, prowValued("ink", kAll, [](auto& p) -> auto& { return p.ink; }, [](CLI::App& app, std::array<std::uint8_t, 3>& v) {
        return addColourOption(app, "--ink", v, "ink colour; with anything but black ink on white paper the output is colour");
      }, [](const std::array<std::uint8_t, 3>& c) { return colourText(c); })),
      inGroup(kLook, prowValued("paper", kAll, [](auto& p) -> auto& { return p; }, [](CLI::App& app, PipelineParams& p) {
        return addPaperOption(app, p);
      }, [](const PipelineParams& p) { return p.paperNone ? std::string("none") : colourText(p.paper); })),
      inGroup(kMethod, enumRow("window", kAll, [](auto& p) -> auto& { return p.window; }, "--window",
              "stripe window: split (fast) or paper (full oriented window)", &windowNames)),
      inGroup(kMethod, enumRow("dotModel", kAll, [](auto& p) -> auto& { return p.dotModel; }, "--dot-model", "dot radius above d/2: appendix-b or exact",
              &dotModelNames)),
      inGroup(kLook, enumRow("hatching", kAll, [](auto& p) -> auto& { return p.hatching; }, "--hatching",
              "dark tone hatched as cross (the paper's two families of grid lines) or along (one family along the "
              "flow, its width carrying the tone, as engravings do)",
              &hatchingNames)),
      inGroup(kMethod, prow("mbaFinestCell", kAll, [](auto& p) -> auto& { return p.mbaFinestCell; }, [](CLI::App& app, int& v) {
        return app.add_option("--mba-cell", v, "finest MBA lattice spacing in pixels (larger: smoother field)")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("etf.iterations", kAll, [](auto& p) -> auto& { return p.etf.iterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--etf-iterations", v, "edge-tangent-flow smoothing iterations (Kang et al.: 2 to 3)")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("etf.warmIterations", kVideo, [](auto& p) -> auto& { return p.etf.warmIterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--etf-warm-iterations", v,
                 "video: edge-tangent-flow iterations on frames warm-started from the previous one")
            ->capture_default_str();
      })),
      inGroup(kMethod, prow("fdog.tau", kAll, [](auto& p) -> auto& { return p.fdog.tau; }, [](CLI::App& app, float& v) {
        return app.add_option("--fdog-tau", v, "FDoG threshold tau on 1 + tanh(H)")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("styleHysteresis", kVideo, [](auto& p) -> auto& { return p.styleHysteresis; }, [](CLI::App& app, float& v) {
        return app.add_option("--style-hysteresis", v,
                 "video: where the previous frame hatched, hatching goes on while the dot radius exceeds s_max minus "
                 "this (px); elsewhere it starts at s_max")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("fdog.hysteresis", kVideo, [](auto& p) -> auto& { return p.fdog.hysteresis; }, [](CLI::App& app, float& v) {
        return app.add_option("--line-hysteresis", v,
                 "video: a line of the previous frame stays while H < (1 - this) x the threshold's H; a new one needs "
                 "(1 + this) x it")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("warmIterations", kVideo, [](auto& p) -> auto& { return p.warmIterations; }, [](CLI::App& app, int& v) {
        return app.add_option("--warm-iterations", v, "video: stripe iterations from the warped previous grid")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("fieldBlend", kVideo, [](auto& p) -> auto& { return p.fieldBlend; }, [](CLI::App& app, float& v) {
        return app.add_option("--field-blend", v, "video: weight of the warped previous field tensors (0 = none)")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("etfBlend", kVideo, [](auto& p) -> auto& { return p.etfBlend; }, [](CLI::App& app, float& v) {
        return app.add_option("--etf-blend", v,
                 "video: weight of the warped previous edge tangent flow in each frame's start (0 = none)")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("fieldTurnReach", kVideo, [](auto& p) -> auto& { return p.fieldTurnReach; }, [](CLI::App& app, int& v) {
        return app.add_option("--field-turn", v,
                 "video: turn the warped previous field by the flow's local rotation, measured over this many px "
                 "(0 = off): a turning picture's field then turns with it, so that the heavy --field-blend does "
                 "not make it lag")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("refineThreshold", kVideo, [](auto& p) -> auto& { return p.refineThreshold; }, [](CLI::App& app, float& v) {
        return app.add_option("--refine-threshold", v,
                 "video: re-synthesise a 4 x 4 block of the warped grid only where its phase-gradient error rose by "
                 "more than this (phase per pixel, block mean) since it was last synthesised, or its flow is not "
                 "valid; the rest is kept as warped; 0 = everywhere")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("refineRiseWeight", kVideo, [](auto& p) -> auto& { return p.refineRiseWeight; }, [](CLI::App& app, float& v) {
        return app.add_option("--refine-rise-weight", v,
                 "video: weight of the match per stripe iteration on blocks re-synthesised because their error rose "
                 "(flow valid): below 1 they ease back into a good grid over a few frames instead of popping; "
                 "disocclusions take the full match")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("edgeReach", kVideo, [](auto& p) -> auto& { return p.edgeReach; }, [](CLI::App& app, float& v) {
        return app.add_option("--edge-reach", v,
                 "video: content entering at the frame's edge, up to this many spacings d a frame, takes the "
                 "previous grid continued past the edge, eased in by a damped refinement, instead of a new "
                 "synthesis (0 = a new synthesis)")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("refreshPeriod", kVideo, [](auto& p) -> auto& { return p.refreshPeriod; }, [](CLI::App& app, int& v) {
        return app.add_option("--refresh-period", v,
                 "video: each block of the kept grid is synthesised again once in this many frames (0 = never)")
            ->capture_default_str();
      })),
      inGroup(kVideoGroup, prow("carryTolerance", kVideo, [](auto& p) -> auto& { return p.carryTolerance; }, [](CLI::App& app, float& v) {
        return app.add_option("--carry-tolerance", v,
                 "video: compute the edge tangent flow, line map and feature map of a warm frame again only near the "
                 "16 x 16 blocks where the tone changed by more than this many grey levels (of 255) since they were "
                 "last computed, and the rest keep their results; a frame where no block changed and nothing moved "
                 "keeps the last picture whole (0 = every block, every frame)")
            ->capture_default_str();
      })),
  };
  return rows;
}

// Whether --spacing was given, on the command line or by a preset: if not, a program takes
// spacingForPicture of each picture.
inline bool spacingGiven(const CLI::App& app) {
  const CLI::Option* o = app.get_option_no_throw("--spacing");
  return o != nullptr && o->count() > 0;
}

// Binds the pipeline's options that apply to any of `kinds` (a still-only program leaves
// the video ones out, rather than take them and ignore them).
inline std::vector<BoundOption> addPipelineOptions(CLI::App& app, PipelineParams& p,
                                                   unsigned kinds = kStill | kVideo | kVector) {
  return bindRows(app, p, pipelineRows(), kinds);
}

}  // namespace hedcut::app
