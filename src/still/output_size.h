#pragma once
// The output's size (a width or height in pixels, a print size with its resolution) and
// the pen's width, resolved for one input: pixels for a raster, a page for a vector.
// Errors throw OutputSizeError naming the member at fault ("size.width", "size.dpi", ...),
// which a program maps to its own option.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>

namespace hedcut::still {

struct OutputSizeOptions {
  int width = 0, height = 0;  // output pixels; 0 = from the other, or the input's
  double dpi = 0.0;           // with a print size: the raster's pixels per inch
  std::string printSize;      // "10cm", "4in", "100x80mm", "10cmx8cm", a sheet ("A4"); empty: none
  std::string penWidth;       // "0.3mm" (needs a print size) or output pixels, "2"
  // Vector output on a sheet: "A4", "A3", "A5", "Letter", "Legal", "Tabloid" or "WxH" with
  // a unit ("200x300mm", "8.5x11in"); empty: the sheet is the picture. The picture is
  // centred inside the margins, its aspect kept (printSize, when given, is its own size
  // and must fit there).
  std::string page;
  std::string margin;      // a length ("10mm"); empty: 10 mm on a page
  bool landscape = false;  // the page's long side across
};

struct OutputSizeError : std::runtime_error {
  OutputSizeError(std::string fieldName, const std::string& why) : std::runtime_error(why), field(std::move(fieldName)) {}
  std::string field;  // "size." and the OutputSizeOptions member
};

struct ResolvedSize {
  int width = 0, height = 0;         // output pixels (a raster's size; a vector's page in px)
  double widthMm = 0, heightMm = 0;  // the print size, or 0
  // On a page: the sheet's size and the picture's top-left corner on it, mm (else 0).
  double sheetWidthMm = 0, sheetHeightMm = 0, offsetXMm = 0, offsetYMm = 0;
  double scale = 1.0;                // output pixels per input pixel
  bool changed() const { return scale != 1.0; }
};

// A length with a unit (mm, cm, in), in millimetres; `unit` is used where the text has
// none. Throws OutputSizeError for anything else.
inline double parseLengthMm(const std::string& text, const std::string& field, const std::string& unit = "") {
  const char* s = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  std::string u = end ? std::string(end) : std::string();
  if (u.empty()) u = unit;
  double mm = 0;
  if (end == s || !std::isfinite(v) || v <= 0) throw OutputSizeError(field, "'" + text + "' is not a positive length");
  if (u == "mm") mm = v;
  else if (u == "cm") mm = v * 10.0;
  else if (u == "in") mm = v * 25.4;
  else throw OutputSizeError(field, "'" + text + "' needs a unit: mm, cm or in (such as 10cm)");
  if (mm > 100000.0) throw OutputSizeError(field, "'" + text + "' is over 100 m");
  return mm;
}

inline std::string lowerText(const std::string& text) {
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

// A named sheet's size in mm, portrait (width <= height): A5, A4, A3, A2, Letter, Legal,
// Tabloid, in any case; nothing for another name.
inline std::optional<std::pair<double, double>> namedSheetMm(const std::string& text) {
  const std::string lower = lowerText(text);
  static const std::pair<const char*, std::pair<double, double>> named[] = {
      {"a5", {148, 210}},         {"a4", {210, 297}},           {"a3", {297, 420}},         {"a2", {420, 594}},
      {"letter", {215.9, 279.4}}, {"legal", {215.9, 355.6}}, {"tabloid", {279.4, 431.8}}};
  for (const auto& [name, mm] : named)
    if (lower == name) return mm;
  return std::nullopt;
}

// A page's size in mm, portrait for the named sizes; "WxH" as given.
inline std::pair<double, double> parsePageMm(const std::string& text) {
  if (const auto sheet = namedSheetMm(text)) return *sheet;
  const std::string lower = lowerText(text);
  const size_t x = lower.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= lower.size())
    throw OutputSizeError("size.page", "'" + text + "' is not a page: A5, A4, A3, A2, Letter, Legal, Tabloid, or WxH with a unit (210x297mm)");
  const std::string a = lower.substr(0, x), b = lower.substr(x + 1);
  std::string unit;
  for (const char* u : {"mm", "cm", "in"})
    if (b.size() > 2 && b.compare(b.size() - 2, 2, u) == 0) unit = u;
  return {parseLengthMm(a, "size.page", unit), parseLengthMm(b, "size.page")};
}

// Output pixels and page for an input of inW x inH. The aspect is always the input's:
// given both sides, the output is the largest that fits inside them.
inline ResolvedSize resolveOutputSize(int inW, int inH, const OutputSizeOptions& o, bool vector) {
  ResolvedSize r;
  const double aspect = static_cast<double>(inH) / static_cast<double>(inW);
  if (o.dpi > 0 && o.printSize.empty()) throw OutputSizeError("size.dpi", "needs a print size (the size the pixels print at)");
  if (o.dpi > 0 && (o.width > 0 || o.height > 0))
    throw OutputSizeError("size.dpi", "and a width or height both set the output's pixels; give one of them");
  if (!o.printSize.empty()) {
    const size_t x = o.printSize.find('x');
    double w = 0, h = 0;
    if (const auto sheet = namedSheetMm(o.printSize)) {
      // The whole sheet, turned to the picture's orientation, and the largest inside it.
      auto [sw, sh] = *sheet;
      if (aspect < 1.0) std::swap(sw, sh);
      w = std::min(sw, sh / aspect);
      h = w * aspect;
    } else if (x == std::string::npos) {
      w = parseLengthMm(o.printSize, "size.printSize");
      h = w * aspect;
    } else {
      const std::string a = o.printSize.substr(0, x), b = o.printSize.substr(x + 1);
      // "100x80mm": the first side takes the second's unit.
      std::string unit;
      for (const char* u : {"mm", "cm", "in"})
        if (b.size() > 2 && b.compare(b.size() - 2, 2, u) == 0) unit = u;
      w = parseLengthMm(a, "size.printSize", unit);
      h = parseLengthMm(b, "size.printSize");
      const double fit = std::min(w, h / aspect);
      w = fit;
      h = fit * aspect;
    }
    r.widthMm = w;
    r.heightMm = h;
  }
  if (o.page.empty() && !o.margin.empty()) throw OutputSizeError("size.margin", "needs a page (the margin is the page's)");
  if (o.page.empty() && o.landscape) throw OutputSizeError("size.landscape", "needs a page to turn");
  if (!o.page.empty()) {
    if (!vector) throw OutputSizeError("size.page", "is for SVG and PDF output (a raster's size is its pixels)");
    auto [pw, ph] = parsePageMm(o.page);
    if (o.landscape && pw < ph) std::swap(pw, ph);
    const double m = o.margin.empty() ? 10.0 : parseLengthMm(o.margin, "size.margin");
    const double boxW = pw - 2 * m, boxH = ph - 2 * m;
    if (boxW <= 0 || boxH <= 0) throw OutputSizeError("size.margin", "leaves no room on the page");
    if (r.widthMm > 0) {
      if (r.widthMm > boxW + 1e-6 || r.heightMm > boxH + 1e-6)
        throw OutputSizeError("size.printSize", "does not fit inside the page's margins");
    } else {
      r.widthMm = std::min(boxW, boxH / aspect);
      r.heightMm = r.widthMm * aspect;
    }
    r.sheetWidthMm = pw;
    r.sheetHeightMm = ph;
    r.offsetXMm = (pw - r.widthMm) / 2;
    r.offsetYMm = (ph - r.heightMm) / 2;
  }
  double outW = inW;
  if (o.width > 0 && o.height > 0) outW = std::min<double>(o.width, o.height / aspect);
  else if (o.width > 0) outW = o.width;
  else if (o.height > 0) outW = o.height / aspect;
  else if (!o.printSize.empty() && !vector) outW = r.widthMm / 25.4 * (o.dpi > 0 ? o.dpi : 300.0);
  r.width = std::max(1, static_cast<int>(std::lround(outW)));
  r.height = std::max(1, static_cast<int>(std::lround(outW * aspect)));
  r.scale = static_cast<double>(r.width) / static_cast<double>(inW);
  return r;
}

// The pen's width in input pixels: millimetres through the print size, or output pixels.
inline float penWidthInputPx(const OutputSizeOptions& o, const ResolvedSize& r, int inW) {
  if (o.penWidth.empty()) return 0.0f;
  const char* s = o.penWidth.c_str();
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end != s && *end == '\0') {
    if (!std::isfinite(v) || v <= 0 || v > 1000)
      throw OutputSizeError("size.penWidth", "'" + o.penWidth + "' is not a width above 0 and at most 1000 px");
    return static_cast<float>(v / r.scale);
  }
  const double mm = parseLengthMm(o.penWidth, "size.penWidth");
  if (r.widthMm <= 0) throw OutputSizeError("size.penWidth", "in " + o.penWidth.substr(end - s) + " needs a print size");
  return static_cast<float>(mm * inW / r.widthMm);
}

}  // namespace hedcut::still
