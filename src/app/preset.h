#pragma once
// JSON presets: {"spacing": 8, "smax": 4, "no-lines": true}, keys the long option names
// without their dashes. `hedcut --preset FILE` and hedcut-preview load one through
// CLI11's config mechanism (so options given on the command line override it, and an
// unknown key is an error naming it); hedcut-preview writes one (presetJson).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <dlfcn.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

#include "app/options.h"
#include "hedcut/params.h"

namespace hedcut::app {

class JsonPreset : public CLI::Config {
 public:
  std::string to_config(const CLI::App*, bool, bool, std::string) const override {
    throw CLI::ConfigError("presets are written by hedcut-preview, not from the command line");
  }
  std::vector<CLI::ConfigItem> from_config(std::istream& in) const override {
    nlohmann::json j;
    try {
      in >> j;
    } catch (const nlohmann::json::exception& e) {
      throw CLI::ConfigError(std::string("--preset: not valid JSON (") + e.what() + ")");
    }
    if (!j.is_object()) throw CLI::ConfigError("--preset: a preset is a JSON object of option names and values");
    std::vector<CLI::ConfigItem> out;
    for (const auto& entry : j.items()) {
      // (Not a structured binding: clang 14 cannot capture one in the lambda below.)
      const std::string key = entry.key();
      const nlohmann::json& value = entry.value();
      CLI::ConfigItem item;
      item.name = key;
      auto text = [&](const nlohmann::json& v) -> std::string {
        if (v.is_string()) return v.get<std::string>();
        if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
        if (v.is_number()) return v.dump();
        throw CLI::ConfigError("--preset: \"" + key + "\": a value is a number, a string or true/false");
      };
      if (value.is_array())
        for (const auto& v : value) item.inputs.push_back(text(v));
      else item.inputs.push_back(text(value));
      out.push_back(std::move(item));
    }
    return out;
  }
};

// The settings of `p` as a preset that `hedcut --preset` reads back to the same
// parameters: every pipeline option whose value differs from its default (pipelineRows()).
inline nlohmann::json presetJson(const PipelineParams& p) { return presetOf(p, pipelineRows()); }

// CLI11's words, in hedcut's form "<option>: <reason>": a preset key that names no option
// (an INI error), and a value that cannot be converted to its option's type.
inline std::string presetErrorText(const std::string& what) {
  const std::string ini = "INI was not able to parse ";
  if (what.rfind(ini, 0) == 0) return "--preset: \"" + what.substr(ini.size()) + "\" is not an option";
  const std::string conv = "Could not convert: ";
  if (what.rfind(conv, 0) == 0) {
    const std::string rest = what.substr(conv.size());
    if (const size_t eq = rest.find(" = "); eq != std::string::npos)
      return rest.substr(0, eq) + ": not a value it takes: " + rest.substr(eq + 3);
  }
  return what;
}

// Adds --preset FILE to `app`.
// Where the named presets are: $HEDCUT_PRESET_DIR, then beside the program or module
// that runs (PREFIX/bin/../share/hedcut/presets, or a Python module's
// PREFIX/lib/python3.X/dist-packages/../../../share/...), then this build's source tree.
inline std::vector<std::string> presetDirs() {
  namespace fs = std::filesystem;
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("HEDCUT_PRESET_DIR"); env && *env) dirs.push_back(env);
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&presetDirs), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const fs::path self = fs::canonical(fs::path(info.dli_fname), ec);
    if (!ec)
      for (const char* up : {"..", "../../.."})
        dirs.push_back((self.parent_path() / up / "share/hedcut/presets").lexically_normal().string());
  }
#ifdef HEDCUT_SOURCE_PRESETS
  dirs.push_back(HEDCUT_SOURCE_PRESETS);
#endif
  return dirs;
}

// The named looks found in presetDirs() (presets/NAME.json in the source tree), sorted.
inline std::vector<std::string> namedPresets() {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  std::error_code ec;
  for (const std::string& d : presetDirs()) {
    for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".json") names.push_back(it->path().stem().string());
    if (!names.empty()) break;
  }
  std::sort(names.begin(), names.end());
  return names;
}

// --preset's value as a file: a file of that name, else a bare name (no folder, no
// .json) as a named look in presetDirs(). Empty when it names a look not found.
inline std::string presetFile(const std::string& value) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(value, ec) || value.find('/') != std::string::npos ||
      (value.size() > 5 && value.compare(value.size() - 5, 5, ".json") == 0))
    return value;
  for (const std::string& d : presetDirs())
    if (const fs::path f = fs::path(d) / (value + ".json"); fs::is_regular_file(f, ec)) return f.string();
  return {};
}

// The keys of the preset `app` loaded (empty: none, or one that cannot be read again).
inline std::vector<std::string> presetKeys(const CLI::App& app) {
  std::vector<std::string> keys;
  const CLI::Option* c = app.get_config_ptr();
  if (c == nullptr || c->count() == 0) return keys;
  std::ifstream in(c->as<std::string>());
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_object())
    for (const auto& item : j.items()) keys.push_back(item.key());
  return keys;
}

inline void addPresetOption(CLI::App& app) {
  app.set_config("--preset", "",
                 "load settings from a JSON preset ({\"spacing\": 8, \"smax\": 4}: keys are the long option names; "
                 "hedcut-preview saves them), or a named look: newspaper, engraving, stipple or mosaic (installed in "
                 "share/hedcut/presets); options given here override it")
      ->transform(CLI::Validator(
          [](std::string& v) -> std::string {
            const std::string f = presetFile(v);
            if (!f.empty()) {
              v = f;
              return {};
            }
            std::string names;
            for (const auto& n : namedPresets()) names += (names.empty() ? "" : "|") + n;
            const std::string near = nearestName(v, namedPresets());
            return "no preset file or named look " + v + (names.empty() ? " (no named looks are installed)" : " (the looks: " + names + ")") +
                   (near.empty() ? "" : "; did you mean " + near + "?");
          },
          ""))
      ->type_name("FILE|NAME");
  app.config_formatter(std::make_shared<JsonPreset>());
  app.allow_config_extras(false);  // a misspelt key is an error, not ignored
  app.get_config_ptr()->group(kLook);
}

}  // namespace hedcut::app
