#pragma once
// JSON presets: {"spacing": 8, "smax": 4, "no-lines": true}, keys the long option names
// without their dashes. `hedcut --preset FILE` and hedcut-preview load one through
// CLI11's config mechanism (so options given on the command line override it, and an
// unknown key is an error naming it); hedcut-preview writes one (presetJson).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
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
inline void addPresetOption(CLI::App& app) {
  app.set_config("--preset", "",
                 "load settings from a JSON preset ({\"spacing\": 8, \"smax\": 4}: keys are the long option names; "
                 "hedcut-preview saves them); options given here override it");
  app.config_formatter(std::make_shared<JsonPreset>());
  app.allow_config_extras(false);  // a misspelt key is an error, not ignored
  app.get_config_ptr()->group(kLook);
}

}  // namespace hedcut::app
