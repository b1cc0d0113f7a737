#pragma once
// The option table's machinery: an option is one row, which binds it to CLI11 (its names,
// type, check, default and help, written once there), says which inputs and outputs it
// applies to, and, for the pipeline's options, gives its value in a preset. From the
// rows come every program's bindings (options.h: the pipeline's; run_options.h: the main
// command's), the refusal of an option given where it does nothing (main.cpp), the preset
// writer (preset.h; CLI11's config reads presets back through the same bindings) and
// `hedcut --help-markdown`, which the README's option table is made from.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace hedcut::app {

// What an option applies to. An option of one kind given where no input (or output) is of
// that kind is refused rather than silently ignored.
enum Applies : unsigned {
  kAll = 0,         // every conversion
  kStill = 1u,      // still images in
  kVideo = 2u,      // video in
  kVector = 4u,     // SVG or PDF out
};

inline std::string appliesText(unsigned a) {
  switch (a) {
    case kStill: return "stills";
    case kVideo: return "video";
    case kVector: return "SVG, PDF";
    default: return "all";
  }
}

// A float as the shortest decimal that reads back to it (0.99, not 0.9900000095367432).
inline double shortest(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::stod(std::string(buf, r.ptr));
}

// An option's value as a preset holds it: numbers, true/false, or the text the option
// takes (enums by name, colours as #rrggbb); null where it is unset.
inline nlohmann::json presetValue(bool v) { return v; }
inline nlohmann::json presetValue(float v) { return shortest(v); }
inline nlohmann::json presetValue(double v) { return v; }
inline nlohmann::json presetValue(const std::string& v) { return v; }
template <class T>
  requires std::is_integral_v<T>
nlohmann::json presetValue(T v) {
  return v;
}
// An enum by the name its option's transformer maps to it.
template <class E>
  requires std::is_enum_v<E>
nlohmann::json enumName(E v, const std::map<std::string, E>& names) {
  for (const auto& [name, e] : names)
    if (e == v) return name;
  return nullptr;
}

// One row for the options of a `Target` (PipelineParams, or the main command's RunOptions).
template <class Target>
struct OptionRow {
  const char* field = nullptr;  // the member's name where the library names it (validate()), or null
  unsigned applies = kAll;
  // Adds the option to `app`, bound to its member of `t`.
  std::function<CLI::Option*(CLI::App&, Target&)> bind;
  // Its value in a preset; empty: the option goes into no preset.
  std::function<nlohmann::json(const Target&)> value;
  const char* group = nullptr;  // its section of --help (below); null: CLI11's default
};

// The sections of --help, in the order they first appear.
inline constexpr const char* kInputOutput = "Input and output";
inline constexpr const char* kLook = "The look";
inline constexpr const char* kMethod = "The paper's method";
inline constexpr const char* kVideoGroup = "Video";
inline constexpr const char* kVectorGroup = "SVG, PDF and pen plotters";
inline constexpr const char* kDiagnostics = "Diagnostics and resources";

// `r` in the section `group` of --help.
template <class Target>
OptionRow<Target> inGroup(const char* group, OptionRow<Target> r) {
  r.group = group;
  return r;
}

// A row whose option binds the member `get(t)` returns (`bind(app, member)` adds it), its
// value in presets by presetValue; `field` is the member's name as the library's
// validate() names it.
template <class Target, class Get, class Bind>
OptionRow<Target> row(const char* field, unsigned applies, Get get, Bind bind) {
  return {field, applies, [get, bind](CLI::App& app, Target& t) { return bind(app, get(t)); },
          [get](const Target& t) { return presetValue(get(t)); }};
}

// The same for an option that goes into no preset.
template <class Target, class Get, class Bind>
OptionRow<Target> plainRow(unsigned applies, Get get, Bind bind) {
  return {nullptr, applies, [get, bind](CLI::App& app, Target& t) { return bind(app, get(t)); }, {}};
}
// ... whose member a library job names `field` in its errors (still/still_job.h).
template <class Target, class Get, class Bind>
OptionRow<Target> plainRow(const char* field, unsigned applies, Get get, Bind bind) {
  return {field, applies, [get, bind](CLI::App& app, Target& t) { return bind(app, get(t)); }, {}};
}

// The same with the value in a preset taken by `value(member)` (null: none).
template <class Target, class Get, class Bind, class Value>
OptionRow<Target> rowValued(const char* field, unsigned applies, Get get, Bind bind, Value value) {
  return {field, applies, [get, bind](CLI::App& app, Target& t) { return bind(app, get(t)); },
          [get, value](const Target& t) { return nlohmann::json(value(get(t))); }};
}

// The name of `names` nearest to `typed` by edit distance (a letter added, dropped,
// changed, or two swapped), for "did you mean"; empty when none is near: within a third of
// the typed name's length, at least 2.
inline std::string nearestName(const std::string& typed, const std::vector<std::string>& names) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
    for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (size_t i = 1; i <= a.size(); ++i)
      for (size_t j = 1; j <= b.size(); ++j) {
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    return d[a.size()][b.size()];
  };
  std::string best;
  size_t bestD = std::max<size_t>(2, typed.size() / 3) + 1;
  for (const std::string& n : names)
    if (const size_t dn = distance(typed, n); dn < bestD) {
      bestD = dn;
      best = n;
    }
  return best;
}

// For an option no program knows ("The following argument was not expected: --spaceing"):
// "--spaceing: no such option (did you mean --spacing?)", with the nearest long name of
// `app`'s and its subcommands'; empty for any other error.
inline std::string unknownOptionText(const CLI::App& app, const CLI::ParseError& e) {
  if (dynamic_cast<const CLI::ExtrasError*>(&e) == nullptr) return {};
  // "...not expected: 2 --blurr": the first of the extras that is an option.
  const std::string what = e.what();
  size_t at = what.find(": ");
  if (at == std::string::npos) return {};
  at = what.find("--", at);
  if (at == std::string::npos || (what[at - 1] != ' ')) return {};
  std::string typed = what.substr(at);
  typed = typed.substr(0, typed.find_first_of(" =,"));
  std::vector<std::string> names;
  auto collect = [&names](const CLI::App& a) {
    for (const CLI::Option* o : a.get_options())
      for (const std::string& n : o->get_lnames()) names.push_back(n);
  };
  collect(app);
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) collect(*sub);
  const std::string near = nearestName(typed.substr(2), names);
  return typed + ": no such option" + (near.empty() ? std::string() : " (did you mean --" + near + "?)");
}

// One of `names` (case aside), as --help shows it ({keep|paper}) and says when it is not:
// "grey is not one of keep|paper". `as` turns the name into the text the option's member
// takes (an enum's number); the default keeps the name.
inline CLI::Validator oneOf(std::vector<std::string> names,
                            std::function<std::string(const std::string&)> as = {}) {
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : "|") + n;
  return CLI::Validator(
      [names, list, as](std::string& s) -> std::string {
        std::string lower = s;
        for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        for (const auto& n : names)
          if (n == lower) {
            s = as ? as(n) : n;
            return {};
          }
        const std::string near = nearestName(lower, names);
        return s + " is not one of " + list + (near.empty() ? "" : " (did you mean " + near + "?)");
      },
      "{" + list + "}");
}

// An option as bound to a program: CLI11's, with its row's applies-to and field.
struct BoundOption {
  CLI::Option* option;
  unsigned applies;
  const char* field = nullptr;
};

// The option the table binds to a field the library names (validate()'s, a job's), as
// "--name", or the field itself.
inline std::string optionNamed(const std::vector<BoundOption>& bound, const std::string& field) {
  for (const auto& b : bound)
    if (b.field && field == b.field) return b.option->get_name(false, false);
  return field;
}

// The long name CLI11 knows an option by, without dashes ("spacing", "no-lines").
inline std::string longName(const CLI::Option& o) {
  return o.get_lnames().empty() ? o.get_name() : o.get_lnames().front();
}

// Binds the rows that apply to any of `kinds` (kAll rows always).
template <class Target>
std::vector<BoundOption> bindRows(CLI::App& app, Target& t, const std::vector<OptionRow<Target>>& rows,
                                  unsigned kinds) {
  std::vector<BoundOption> out;
  for (const auto& r : rows)
    if (r.applies == kAll || (r.applies & kinds) != 0) {
      CLI::Option* o = r.bind(app, t);
      if (r.group) o->group(r.group);
      out.push_back({o, r.applies, r.field});
    }
  return out;
}

// The preset of `t`: every preset-able option whose value differs from its default's, by
// long name.
template <class Target>
nlohmann::json presetOf(const Target& t, const std::vector<OptionRow<Target>>& rows) {
  const Target defaults{};
  CLI::App scratch;
  Target bound{};
  nlohmann::json j = nlohmann::json::object();
  for (const auto& r : rows) {
    if (!r.value) continue;
    const nlohmann::json v = r.value(t);
    if (v.is_null() || v == r.value(defaults)) continue;
    j[longName(*r.bind(scratch, bound))] = v;
  }
  return j;
}

// An option's type and values as `--help-markdown` shows them, from CLI11's type name:
// "INT:INT in [2 - 64]" is INT, 2 to 64; an enum's "ENUM:value in {keep->0,paper->1} OR
// {0,1}" is keep, paper; "TEXT:{auto,frames}" is auto, frames.
struct TypeText {
  std::string type, values;
  std::map<std::string, std::string> enumNames;  // the enum's value's text -> its name
};
inline TypeText typeText(const std::string& t) {
  TypeText out;
  const size_t colon = t.find(':');
  out.type = t.substr(0, colon);
  if (colon == std::string::npos) return out;
  const std::string rest = t.substr(colon + 1);
  if (const size_t in = rest.find(" in ["); in != std::string::npos) {
    const size_t dash = rest.find(" - ", in), close = rest.find(']', in);
    if (dash != std::string::npos && close != std::string::npos)
      out.values = rest.substr(in + 5, dash - in - 5) + " to " + rest.substr(dash + 3, close - dash - 3);
    return out;
  }
  const size_t open = rest.find('{'), close = rest.find('}');
  if (open == std::string::npos || close == std::string::npos) {
    if (out.type == "TEXT") out.type = rest;  // a named kind: COLOUR, MIN,MAX
    else out.values = rest;                    // a check's own words: "0 or 16 to 1048576"
    return out;
  }
  std::string list = rest.substr(open + 1, close - open - 1), shown;
  if (list.find('|') != std::string::npos) {  // oneOf's {a|b}
    for (char& c : list)
      if (c == '|') c = ',';
    out.type = "NAME";
  }
  for (size_t at = 0; at <= list.size();) {
    size_t comma = list.find(',', at);
    if (comma == std::string::npos) comma = list.size();
    std::string item = list.substr(at, comma - at);
    if (const size_t arrow = item.find("->"); arrow != std::string::npos) {
      out.enumNames[item.substr(arrow + 2)] = item.substr(0, arrow);
      item = item.substr(0, arrow);
    }
    shown += (shown.empty() ? "" : ", ") + item;
    at = comma + 1;
  }
  out.values = shown;
  if (!out.enumNames.empty()) out.type = "NAME";
  return out;
}

// The bound options as a Markdown table (`hedcut --help-markdown`): names and type,
// values, default, what it applies to, help. Hidden options (no group) are left out.
inline std::string optionsMarkdown(const std::vector<BoundOption>& options) {
  auto cell = [](std::string s) {
    for (size_t at = s.find('|'); at != std::string::npos; at = s.find('|', at + 2)) s.replace(at, 1, "\\|");
    return s;
  };
  std::string out =
      "| option | values | default | applies to | what it does |\n| --- | --- | --- | --- | --- |\n";
  for (const auto& b : options) {
    const CLI::Option& o = *b.option;
    if (o.get_group().empty()) continue;
    std::string names;
    for (const std::string& n : o.get_snames()) names += (names.empty() ? "-" : ", -") + n;
    for (const std::string& n : o.get_lnames()) names += (names.empty() ? "--" : ", --") + n;
    if (names.empty()) names = o.get_name();  // a positional
    const TypeText t = typeText(o.get_type_name());
    if (o.get_type_size() != 0 && !t.type.empty()) names += " " + t.type;
    std::string def = o.get_default_str();
    if (auto it = t.enumNames.find(def); it != t.enumNames.end()) def = it->second;
    out += "| `" + cell(names) + "` | " + cell(t.values) + " | " + cell(def) + " | " + appliesText(b.applies) + " | " +
           cell(o.get_description()) + " |\n";
  }
  return out;
}

}  // namespace hedcut::app
