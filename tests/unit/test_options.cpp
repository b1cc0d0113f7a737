// The option table (src/app/option_table.h): every preset-able option survives a preset's
// round trip, and the preset holds exactly the options that differ from their defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/preset.h"
#include "hedcut/video.h"

using namespace hedcut;

namespace {

// Parses `args` (after the program's name) into `p` through the pipeline's bindings, with
// --preset; false if CLI11 refuses them.
bool parseInto(PipelineParams& p, std::vector<std::string> args) {
  CLI::App app;
  app::addPipelineOptions(app, p);
  app::addPresetOption(app);
  std::vector<std::string> argv{"hedcut"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  try {
    app.parse(static_cast<int>(c.size()), c.data());
  } catch (const CLI::ParseError&) {
    return false;
  }
  return true;
}

// The option's values to try, other than its default's: the values and range ends of its
// type (from --help-markdown's reading of CLI11's), numbers about the default, a colour.
std::vector<std::string> candidates(const CLI::Option& o) {
  std::vector<std::string> out;
  const app::TypeText t = app::typeText(o.get_type_name());
  std::string v = t.values;
  for (const char* sep : {" to ", ", "})
    for (size_t at = v.find(sep); at != std::string::npos; at = v.find(sep)) v.replace(at, std::string(sep).size(), "|");
  std::stringstream ss(v);
  for (std::string item; std::getline(ss, item, '|');)
    if (!item.empty()) out.push_back(item);
  for (const char* n : {"1", "2", "3", "0.5", "0.25", "0.75", "7", "#704214", "0.5,0.9"}) out.push_back(n);
  return out;
}

}  // namespace

TEST(OptionTable, EveryPresetOptionRoundTrips) {
  const std::string defaults = app::presetJson(PipelineParams{}).dump();
  EXPECT_EQ(defaults, "{}") << "the defaults' preset holds nothing";
  CLI::App names;
  PipelineParams scratch;
  const auto bound = app::addPipelineOptions(names, scratch);
  ASSERT_EQ(bound.size(), app::pipelineRows().size());
  int tried = 0;
  for (const auto& b : bound) {
    const std::string name = "--" + app::longName(*b.option);
    // A value of this option the CLI takes and that changes the preset.
    PipelineParams changed;
    bool found = false;
    if (b.option->get_type_name().empty()) {  // a flag
      found = parseInto(changed, {name});
    } else {
      for (const std::string& v : candidates(*b.option)) {
        changed = PipelineParams{};
        if (parseInto(changed, {name, v}) && app::presetJson(changed).dump() != defaults) {
          found = true;
          break;
        }
      }
    }
    ASSERT_TRUE(found) << name << ": no value of it changed the preset";
    const nlohmann::json preset = app::presetJson(changed);
    EXPECT_EQ(preset.size(), 1u) << name << ": " << preset.dump();
    EXPECT_TRUE(preset.contains(app::longName(*b.option))) << name << ": " << preset.dump();
    // Saved, loaded, saved again: the same bytes.
    const std::string file = ::testing::TempDir() + "/preset-" + app::longName(*b.option) + ".json";
    { std::ofstream(file) << preset.dump(2); }
    PipelineParams loaded;
    ASSERT_TRUE(parseInto(loaded, {"--preset", file})) << name;
    EXPECT_EQ(app::presetJson(loaded).dump(2), preset.dump(2)) << name;
    ++tried;
  }
  EXPECT_EQ(tried, static_cast<int>(app::pipelineRows().size()));
}

// Every row's option has a long name and a help text, and no two share a name.
TEST(OptionTable, RowsAreNamedAndHelped) {
  CLI::App app;
  PipelineParams p;
  std::set<std::string> seen;
  for (const auto& b : app::addPipelineOptions(app, p)) {
    const std::string name = app::longName(*b.option);
    EXPECT_FALSE(name.empty());
    EXPECT_FALSE(b.option->get_description().empty()) << name;
    EXPECT_TRUE(seen.insert(name).second) << name;
  }
}

// The library checks its parameters itself, in its own terms.
TEST(Validate, DefaultsAreUsable) {
  EXPECT_TRUE(validate(PipelineParams{}).empty());
  EXPECT_TRUE(job::validate(job::VideoJobOptions{}).empty());
}

TEST(Validate, NamesEachBadField) {
  auto first = [](const PipelineParams& p) {
    const auto e = validate(p);
    return e.empty() ? std::string() : e.front().field + ": " + e.front().reason;
  };
  PipelineParams p;
  p.spacing = 0;
  EXPECT_EQ(first(p), "spacing: 0 is not in 2 to 64");
  p = {};
  p.tone.gamma = std::nanf("");
  EXPECT_EQ(first(p), "tone.gamma: not a finite number");
  p = {};
  p.etf.radius = 0;
  EXPECT_EQ(first(p), "etf.radius: 0 is not in 1 to 32");
  p = {};
  p.sMax = -1.0f;  // unset
  EXPECT_EQ(first(p), "");
  p.sMax = -0.5f;
  EXPECT_EQ(first(p), "sMax: -0.5 is not in 0 to 1000");
  p = {};
  p.adaptive = {.enabled = true, .minScale = 0.9f, .maxScale = 0.5f};
  EXPECT_EQ(first(p), "adaptive.minScale: above adaptive.maxScale");
  job::VideoJobOptions o;
  o.warmFlow = "fastest";
  o.maxFrames = 0;
  const auto e = job::validate(o);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].field, "warmFlow");
  EXPECT_EQ(e[1].field, "maxFrames");
}

// Every option bound to a numeric parameter takes the library's range for it, and every
// row's field is one the library names.
TEST(OptionTable, RangesAreTheLibrarys) {
  CLI::App app;
  PipelineParams p;
  int ranged = 0;
  for (const auto& b : app::addPipelineOptions(app, p)) {
    ASSERT_NE(b.field, nullptr) << app::longName(*b.option);
    const app::TypeText t = app::typeText(b.option->get_type_name());
    const size_t to = t.values.find(" to ");
    if (to == std::string::npos) continue;
    const ParamRange& r = paramRange(b.field);
    EXPECT_DOUBLE_EQ(std::stod(t.values.substr(0, to)), r.lo) << b.field;
    EXPECT_DOUBLE_EQ(std::stod(t.values.substr(to + 4)), r.hi) << b.field;
    ++ranged;
  }
  EXPECT_GT(ranged, 30);
}

// The working size: a spacing above the working spacing scales the picture by their
// ratio and the primitives' pixel settings with it; at or below it, or for the mosaic,
// the picture keeps its pixels.
TEST(WorkingSize, ScalesLargeSpacingsToTheWorkingOne) {
  PipelineParams p;
  p.spacing = spacingForPicture(1920, 1080);
  EXPECT_EQ(p.spacing, 11);
  const WorkingSize w = workingSize(p, 1920, 1080, 6);
  EXPECT_TRUE(w.reduced());
  EXPECT_EQ(w.width, 1047);
  EXPECT_EQ(w.height, 589);
  p.sMax = 4.4f;
  p.radius = 22;
  p.lineScale = 2.2f;
  const PipelineParams q = workingParams(p, w, 6);
  EXPECT_EQ(q.spacing, 6);
  EXPECT_EQ(q.radius, 12);
  EXPECT_NEAR(q.sMax, 2.4f, 1e-5);
  EXPECT_NEAR(q.lineScale, 1.2f, 1e-5);
  EXPECT_NEAR(q.styleHysteresis, p.styleHysteresis * 6.0f / 11.0f, 1e-6);
  EXPECT_EQ(q.toneSigma, p.toneSigma);  // the analysis' pixels: working ones
  EXPECT_FALSE(workingSize(p, 1920, 1080, 0).reduced());
  EXPECT_FALSE(workingSize(p, 1920, 1080, 11).reduced());
  p.style = Style::Mosaic;
  EXPECT_FALSE(workingSize(p, 1920, 1080, 6).reduced());
  PipelineParams paper;  // d = 6: the paper's own size
  const WorkingSize same = workingSize(paper, 600, 450, 6);
  EXPECT_FALSE(same.reduced());
  EXPECT_EQ(same.width, 600);
  EXPECT_EQ(workingParams(paper, same, 6).spacing, 6);
  // A working spacing is 0 or one the pipeline draws at.
  for (int ok : {0, 2, 6, 64}) EXPECT_EQ(workSpacingProblem(ok), "") << ok;
  for (int bad : {-1, 1, 65}) EXPECT_NE(workSpacingProblem(bad), "") << bad;
}

// A range's bounds read as a person writes them, in the help and in the refusal, and the
// check itself is CLI11's: inside passes, outside and unreadable fail.
TEST(OptionTable, RangesReadAsWritten) {
  EXPECT_EQ(app::numberText(0.05f), "0.05");
  EXPECT_EQ(app::numberText(1e9), "1000000000");
  EXPECT_EQ(app::numberText(1e-3), "0.001");
  EXPECT_EQ(app::numberText(1048576.0), "1048576");
  EXPECT_EQ(app::numberText(std::int64_t{1} << 40), "1099511627776");
  EXPECT_EQ(app::numberText(1e300), "1e+300");
  const CLI::Validator r = app::range(0.05f, 20.0f);
  EXPECT_EQ(r.get_description(), "FLOAT in [0.05 - 20]");
  std::string in = "0.05", out = "0.0499", bad = "x";
  EXPECT_EQ(r(in), "");
  EXPECT_EQ(r(out), "Value 0.0499 not in range 0.05 to 20");
  EXPECT_NE(r(bad), "");
  std::string big = "65";
  EXPECT_EQ(app::range(2, 64)(big), "Value 65 not in range 2 to 64");
}
