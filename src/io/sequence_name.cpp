#include "io/sequence_name.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <optional>

#include "io/image_io.h"

namespace hedcut::io {
namespace {

// The one frame-number token of a pattern: where it starts and ends in the name, and its
// width (0 for %d).
struct Token {
  size_t begin = 0, end = 0;
  int width = 0;
};

std::optional<Token> frameToken(const std::string& name) {
  std::optional<Token> found;
  for (size_t i = 0; i < name.size(); ++i) {
    if (name[i] != '%') continue;
    if (i + 1 < name.size() && name[i + 1] == '%') {  // %%: a literal %
      ++i;
      continue;
    }
    size_t j = i + 1;
    int width = 0;
    if (j < name.size() && name[j] == '0') {  // %0Nd
      size_t k = j + 1;
      while (k < name.size() && std::isdigit(static_cast<unsigned char>(name[k]))) ++k;
      if (k == j + 1 || k >= name.size() || name[k] != 'd') continue;  // not %0Nd: a literal %
      width = std::stoi(name.substr(j + 1, k - j - 1));
      j = k;
    } else if (j >= name.size() || name[j] != 'd') {
      continue;  // a literal %
    }
    if (found) return std::nullopt;  // two numbers: not a pattern hedcut writes or reads
    found = Token{i, j + 1, width};
    i = j;
  }
  return found;
}

bool sequenceExtension(const std::string& name) { return hasStillExtension(name) || isVectorPath(name); }

// The name's text with its %% made %.
std::string literal(const std::string& s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    out += s[i];
    if (s[i] == '%' && i + 1 < s.size() && s[i + 1] == '%') ++i;
  }
  return out;
}

}  // namespace

bool isSequencePattern(const std::string& name) { return sequenceExtension(name) && frameToken(name).has_value(); }

std::string sequenceFrame(const std::string& pattern, long long n) {
  const std::optional<Token> t = sequenceExtension(pattern) ? frameToken(pattern) : std::nullopt;
  if (!t) return pattern;
  std::string number = std::to_string(n);
  if (number.size() < static_cast<size_t>(t->width)) number.insert(0, static_cast<size_t>(t->width) - number.size(), '0');
  return literal(pattern.substr(0, t->begin)) + number + literal(pattern.substr(t->end));
}

std::vector<std::pair<long long, std::string>> existingFrames(const std::string& pattern) {
  std::vector<std::pair<long long, std::string>> out;
  if (!isSequencePattern(pattern)) return out;
  const std::filesystem::path p(pattern);
  // The token lies in the file's name: the folder part holds none (a pattern's folder is a
  // plain path; a token there would make it no name hedcut writes).
  const std::string file = p.filename().string();
  const std::optional<Token> t = frameToken(file);
  if (!t) return out;
  const std::string prefix = literal(file.substr(0, t->begin)), suffix = literal(file.substr(t->end));
  const std::filesystem::path dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  for (const auto& [digits, path] : numberedFiles(dir, prefix, suffix, 18)) {
    // The frame's own name under the pattern: 7 is 0007 under %04d, not 07.
    const long long n = std::stoll(digits);
    if (sequenceFrame(file, n) != path.filename().string()) continue;
    out.emplace_back(n, (p.parent_path() / path.filename()).string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::pair<std::string, std::filesystem::path>> numberedFiles(const std::filesystem::path& dir,
                                                                         const std::string& prefix,
                                                                         const std::string& suffix, size_t maxDigits) {
  std::vector<std::pair<std::string, std::filesystem::path>> out;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > maxDigits ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      continue;
    out.emplace_back(std::move(digits), it->path());
  }
  return out;
}

std::string existingOutput(const std::string& output) {
  namespace fs = std::filesystem;
  const bool sequence = isSequencePattern(output);
  const std::string first = sequence ? sequenceFrame(output, 1) : output;
  std::error_code ec;
  if (fs::exists(first, ec)) return first;
  if (sequence)
    if (const auto frames = existingFrames(output); !frames.empty()) return frames.front().second;
  return {};
}

SequenceFolder::SequenceFolder(const std::string& output) {
  namespace fs = std::filesystem;
  if (!isSequencePattern(output)) return;
  const fs::path dir = fs::path(output).parent_path();
  if (dir.empty() || fs::is_directory(dir, error_)) return;
  // The folders that are missing, so that only those are taken away again.
  for (fs::path p = dir; !p.empty() && !fs::exists(p, error_); p = p.parent_path()) {
    made_.insert(made_.begin(), p);
    if (p == p.parent_path()) break;
  }
  error_.clear();
  fs::create_directories(dir, error_);  // on an error, those it made are still taken away
}

SequenceFolder::~SequenceFolder() {
  std::error_code ec;
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
    if (!std::filesystem::exists(*it, ec)) continue;
    if (!std::filesystem::remove(*it, ec)) break;  // not empty: it and the folders above it stay
  }
}

}  // namespace hedcut::io
