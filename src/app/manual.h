#pragma once
// The manual page (`--help-man`, roff for man(1)) and the bash completion script
// (`--bash-completion`) of a program, both made from its CLI::App: the names, types,
// values, defaults and help its option table bound (option_table.h), so that neither is
// written a second time by hand. The build runs each program to make them and installs
// them (share/man/man1, share/bash-completion/completions).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/option_table.h"

namespace hedcut::app {

// What a page has besides the options: its NAME line, usage lines and the sections after
// OPTIONS and COMMANDS. A section's text is paragraphs apart by blank lines; a paragraph
// whose lines start with two spaces is an example, set as is; one whose lines hold a tab
// is a list, each line its term, the tab, and what it means.
struct ManSection {
  std::string title, text;
};
struct ManPage {
  std::string name, summary, version;
  std::vector<std::string> synopsis;  // each the arguments after the name
  std::vector<ManSection> sections;
};

namespace manual_detail {

// Text as roff reads it: a backslash as \e, every '-' as \- (options stay ASCII minus
// signs, which copy and paste), a character past ASCII as its \[uXXXX] (groff reads
// bytes, not UTF-8), and a line that would open with a request's '.' or '\'' guarded by \&.
inline std::string roff(const std::string& s) {
  std::string out;
  bool lineStart = true;
  for (size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (lineStart && (c == '.' || c == '\'')) out += "\\&";
    lineStart = c == '\n';
    if (c == '\\') out += "\\e";
    else if (c == '-') out += "\\-";
    else if (c >= 0xC0) {  // a UTF-8 sequence's lead byte, then its continuation bytes
      const int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : 1;
      std::uint32_t cp = c & (0x3F >> extra);
      for (int k = 0; k < extra && i + 1 < s.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[++i]) & 0x3F);
      char buf[16];
      std::snprintf(buf, sizeof buf, "\\[u%04X]", static_cast<unsigned>(cp));
      out += buf;
    } else if (c >= 0x80) {
      continue;  // a stray continuation byte: not text
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

// The CLI11 description with its line breaks joined: roff fills the lines itself.
inline std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

inline bool shown(const CLI::Option* o) { return !o->get_group().empty(); }
// A flag expects no value (CLI11 gives flags a type size of 1 all the same).
inline bool takesValue(const CLI::Option& o) { return o.get_expected_max() != 0; }

// "input ...", "[args ...]": a positional as a usage line shows it.
inline std::string positionalUsage(const CLI::Option& o) {
  std::string s = o.get_name();
  if (o.get_items_expected_max() > 1) s += " ...";
  return o.get_required() ? s : "[" + s + "]";
}

// One option as a tagged paragraph: its names and value's type, then its help, values
// and default.
inline std::string optionEntry(const CLI::Option& o) {
  std::string tag;
  if (o.nonpositional()) {
    for (const std::string& n : o.get_snames()) tag += (tag.empty() ? "" : ", ") + std::string("\\fB") + roff("-" + n) + "\\fR";
    for (const std::string& n : o.get_lnames()) tag += (tag.empty() ? "" : ", ") + std::string("\\fB") + roff("--" + n) + "\\fR";
  } else {
    tag = "\\fI" + roff(o.get_name()) + "\\fR";
  }
  const TypeText t = typeText(o.get_type_name());
  if (o.nonpositional() && takesValue(o) && !t.type.empty()) tag += " \\fI" + roff(t.type) + "\\fR";
  std::string body = oneLine(o.get_description());
  if (!body.empty() && body.back() != '.') body += '.';
  // A placeholder's own words ("[MIN,MAX]:MIN,MAX") are no list of values.
  if (!t.values.empty() && t.type.find(t.values) == std::string::npos) body += " Values: " + t.values + ".";
  if (takesValue(o)) {
    std::string def = o.get_default_str();
    if (auto it = t.enumNames.find(def); it != t.enumNames.end()) def = it->second;
    if (!def.empty()) body += " Default: " + def + ".";
  }
  std::string excludes;
  for (const CLI::Option* x : o.get_excludes()) excludes += (excludes.empty() ? "" : ", ") + x->get_name();
  if (!excludes.empty()) body += " Not with " + excludes + ".";
  return ".TP\n" + tag + "\n" + roff(body) + "\n";
}

// A command's positionals, then its options section by section, in the order the
// sections first appear (as --help lists them).
inline std::string optionsOf(const CLI::App& app, const char* heading, bool subsections) {
  std::string out;
  const auto positionals = app.get_options([](const CLI::Option* o) { return shown(o) && !o->nonpositional(); });
  if (!positionals.empty()) {
    out += subsections ? ".SH ARGUMENTS\n" : "";
    for (const CLI::Option* o : positionals) out += optionEntry(*o);
  }
  std::vector<std::string> groups;
  for (const CLI::Option* o : app.get_options([](const CLI::Option* o) { return shown(o) && o->nonpositional(); }))
    if (std::find(groups.begin(), groups.end(), o->get_group()) == groups.end()) groups.push_back(o->get_group());
  if (!groups.empty() && heading) out += std::string(".SH ") + heading + "\n";
  for (const std::string& g : groups) {
    if (subsections) out += ".SS " + roff(g) + "\n";
    for (const CLI::Option* o : app.get_options([&](const CLI::Option* o) { return o->nonpositional() && o->get_group() == g; }))
      out += optionEntry(*o);
  }
  return out;
}

inline std::string section(const ManSection& s) {
  std::string out = ".SH " + roff(s.title) + "\n";
  size_t at = 0;
  while (at < s.text.size()) {
    size_t end = s.text.find("\n\n", at);
    if (end == std::string::npos) end = s.text.size();
    const std::string para = s.text.substr(at, end - at);
    at = end + 2;
    if (para.empty()) continue;
    if (para.rfind("  ", 0) == 0) {  // an example, set as is
      out += ".PP\n.RS 4\n.nf\n";
      size_t l = 0;
      while (l < para.size()) {
        size_t e = para.find('\n', l);
        if (e == std::string::npos) e = para.size();
        out += roff(para.substr(l + std::min<size_t>(2, e - l), e - l - std::min<size_t>(2, e - l))) + "\n";
        l = e + 1;
      }
      out += ".fi\n.RE\n";
    } else if (para.find('\t') != std::string::npos) {  // a list of terms
      size_t l = 0;
      while (l < para.size()) {
        size_t e = para.find('\n', l);
        if (e == std::string::npos) e = para.size();
        const std::string line = para.substr(l, e - l);
        const size_t tab = line.find('\t');
        out += ".TP\n\\fB" + roff(line.substr(0, tab)) + "\\fR\n" +
               roff(tab == std::string::npos ? std::string() : line.substr(tab + 1)) + "\n";
        l = e + 1;
      }
    } else {
      out += ".PP\n" + roff(oneLine(para)) + "\n";
    }
  }
  return out;
}

inline std::vector<const CLI::App*> commandsOf(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty() && !s->get_name().empty(); });
}

inline std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace manual_detail

// The page in man(7) markup. No date: the same build makes the same page.
inline std::string manPage(const CLI::App& app, const ManPage& page) {
  using namespace manual_detail;
  std::string out = ".\\\" Made by `" + page.name + " --help-man` from its option table; edit that, not this.\n";
  out += ".TH " + roff(upper(page.name)) + " 1 \"\" \"" + roff(page.version) + "\" \"User Commands\"\n";
  out += ".SH NAME\n" + roff(page.name) + " \\- " + roff(page.summary) + "\n";
  out += ".SH SYNOPSIS\n";
  for (size_t i = 0; i < page.synopsis.size(); ++i)
    out += (i ? ".br\n" : "") + std::string(".B ") + roff(page.name) + "\n" + roff(page.synopsis[i]) + "\n";
  // The description without the "name: " that opens it in --help, where NAME has it here.
  std::string description = oneLine(app.get_description());
  if (description.rfind(page.name + ": ", 0) == 0) description.erase(0, page.name.size() + 2);
  if (!description.empty()) description[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(description[0])));
  out += ".SH DESCRIPTION\n" + roff(description) + "\n";
  out += optionsOf(app, "OPTIONS", true);
  if (const auto commands = commandsOf(app); !commands.empty()) {
    out += ".SH COMMANDS\n";
    for (const CLI::App* c : commands) {
      std::string usage;
      for (const CLI::Option* o : c->get_options([](const CLI::Option* o) { return shown(o) && !o->nonpositional(); }))
        usage += " " + positionalUsage(*o);
      out += ".SS \"" + roff(page.name + " " + c->get_name()) + " [OPTIONS]" + roff(usage) + "\"\n";
      std::string about = oneLine(c->get_description());
      if (!about.empty() && about.back() != '.') about += '.';
      out += roff(about) + "\n";
      out += optionsOf(*c, nullptr, false);
    }
  }
  for (const ManSection& s : page.sections) out += section(s);
  return out;
}

// A bash completion function for the program (and its commands): option names after '-',
// an option's values where its type lists them (or `words` gives them, by long name,
// beside files), files where it takes text, nothing where it takes a number; at the first word the
// commands' names beside files. After a command's `--`, the main command's options (a
// plan's conversion options).
inline std::string bashCompletion(const CLI::App& app, const std::string& name,
                                  const std::map<std::string, std::vector<std::string>>& words = {}) {
  using namespace manual_detail;
  std::string fn = "_";
  for (char c : name) fn += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  auto quoted = [](const std::vector<std::string>& list) {
    std::string s;
    for (const std::string& w : list) s += (s.empty() ? "" : " ") + w;
    return "'" + s + "'";
  };
  // One command's cases: the option names, and what follows each option that takes a value.
  auto cases = [&](const CLI::App& a) {
    std::vector<std::string> names;
    std::string valueCases;
    for (const CLI::Option* o : a.get_options([](const CLI::Option* o) { return o->nonpositional(); })) {
      std::vector<std::string> own;
      for (const std::string& n : o->get_snames()) own.push_back("-" + n);
      for (const std::string& n : o->get_lnames()) own.push_back("--" + n);
      if (!shown(o) && o != a.get_help_ptr()) continue;
      names.insert(names.end(), own.begin(), own.end());
      if (!takesValue(*o)) continue;
      const TypeText t = typeText(o->get_type_name());
      std::vector<std::string> values;
      if (auto it = words.find(longName(*o)); it != words.end()) values = it->second;
      else if (t.type == "NAME" || t.type == "TEXT") {
        for (size_t at = 0; !t.values.empty() && at <= t.values.size();) {  // "keep, paper"
          size_t comma = t.values.find(", ", at);
          if (comma == std::string::npos) comma = t.values.size();
          values.push_back(t.values.substr(at, comma - at));
          at = comma + 2;
        }
      }
      // Free text is most often a file (an output, a folder); an option `words` names takes
      // a file as well as its words (a preset's path or a named look).
      const bool files = t.type == "TEXT" || words.count(longName(*o)) > 0;
      std::string pattern;
      for (const std::string& n : own) pattern += (pattern.empty() ? "" : "|") + n;
      if (!values.empty()) valueCases += "      " + pattern + ") _hedcut_words " + quoted(values) + (files ? " files" : "") + "; return ;;\n";
      else if (files) valueCases += "      " + pattern + ") _hedcut_files; return ;;\n";
      else valueCases += "      " + pattern + ") return ;;\n";  // a number: nothing to offer
    }
    return std::make_pair(names, valueCases);
  };
  std::string out = "# bash completion for " + name + ", made by `" + name +
                    " --bash-completion` from its option table; edit that, not this.\n";
  out += "_hedcut_words() {\n    mapfile -t COMPREPLY < <(compgen -W \"$1\" -- \"$cur\")\n"
         "    if [[ $2 == files ]]; then compopt -o filenames 2>/dev/null; mapfile -t -O ${#COMPREPLY[@]} COMPREPLY < <(compgen -f -- \"$cur\"); fi\n}\n";
  out += "_hedcut_files() { compopt -o filenames 2>/dev/null; mapfile -t COMPREPLY < <(compgen -f -- \"$cur\"); }\n";
  // The main command's cases as a function of their own, for a command's `--` as well.
  const auto [mainNames, mainValues] = cases(app);
  out += fn + "_main() {\n    case $prev in\n" + mainValues + "    esac\n";
  out += "    if [[ $cur == -* ]]; then _hedcut_words " + quoted(mainNames) + "; return; fi\n";
  std::vector<std::string> commandNames;
  for (const CLI::App* c : commandsOf(app)) commandNames.push_back(c->get_name());
  if (!commandNames.empty()) {
    out += "    _hedcut_files\n    if (( first )); then local f=(\"${COMPREPLY[@]}\"); _hedcut_words " +
           quoted(commandNames) + "; COMPREPLY+=(\"${f[@]}\"); fi\n";
  } else {
    out += "    _hedcut_files\n";
  }
  out += "}\n";
  out += fn + "() {\n    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} command= dashes=0 first=1 i\n";
  // bash splits --style=mosaic at the '=' (COMP_WORDBREAKS): the value's option is the word before it.
  out += "    if [[ $cur == = ]]; then cur=; elif [[ $prev == = ]] && ((COMP_CWORD > 1)); then prev=${COMP_WORDS[COMP_CWORD-2]}; fi\n";
  out += "    COMPREPLY=()\n    for ((i = 1; i < COMP_CWORD; i++)); do\n        case ${COMP_WORDS[i]} in\n";
  if (!commandNames.empty()) {
    std::string pattern;
    for (const std::string& c : commandNames) pattern += (pattern.empty() ? "" : "|") + c;
    out += "            " + pattern + ") [[ -z $command && $first == 1 ]] && command=${COMP_WORDS[i]} ;;\n";
  }
  out += "            --) [[ -n $command ]] && dashes=1 ;;\n        esac\n        first=0\n    done\n";
  out += "    if [[ -z $command || $dashes == 1 ]]; then " + fn + "_main; return; fi\n";
  out += "    case $command in\n";
  for (const CLI::App* c : commandsOf(app)) {
    const auto [names, values] = cases(*c);
    out += "      " + c->get_name() + ")\n        case $prev in\n";
    std::string indented;
    for (size_t at = 0; at < values.size();) {
      const size_t e = values.find('\n', at);
      indented += "    " + values.substr(at, e - at + 1);
      at = e + 1;
    }
    out += indented + "        esac\n";
    out += "        if [[ $cur == -* ]]; then _hedcut_words " + quoted(names) + "; return; fi\n";
    out += "        _hedcut_files ;;\n";
  }
  out += "    esac\n}\ncomplete -F " + fn + " " + name + "\n";
  return out;
}

// Prints the page (--help-man) or the script (--bash-completion) and returns 0; -1 where
// neither was asked. Like --help they need no input: call it after the parse and where it
// failed, since CLI11 sets the flags before it checks for a missing required argument.
inline int printManual(const CLI::App& app, bool man, bool completion, const ManPage& page,
                       const std::map<std::string, std::vector<std::string>>& words = {}) {
  if (man) std::fputs(manPage(app, page).c_str(), stdout);
  else if (completion) std::fputs(bashCompletion(app, page.name, words).c_str(), stdout);
  else return -1;
  return 0;
}

}  // namespace hedcut::app
