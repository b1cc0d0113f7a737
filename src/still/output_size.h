#pragma once
// The output's size (a width or height in pixels, a print size with its resolution) and
// the pen's width, resolved for one input: pixels for a raster, a page for a vector.
// Errors throw OutputSizeError naming the member at fault ("size.width", "size.dpi", ...),
// which a program maps to its own option.
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace hedcut::still {

struct OutputSizeOptions {
  int width = 0, height = 0;  // output pixels; 0 = from the other, or the input's
  double dpi = 0.0;           // with a print size: the raster's pixels per inch
  std::string printSize;      // "10cm", "4in", "100x80mm", "10cmx8cm"; empty: none
  std::string penWidth;       // "0.3mm" (needs a print size) or output pixels, "2"
};

struct OutputSizeError : std::runtime_error {
  OutputSizeError(std::string fieldName, const std::string& why) : std::runtime_error(why), field(std::move(fieldName)) {}
  std::string field;  // "size." and the OutputSizeOptions member
};

struct ResolvedSize {
  int width = 0, height = 0;         // output pixels (a raster's size; a vector's page in px)
  double widthMm = 0, heightMm = 0;  // the print size, or 0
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
    if (x == std::string::npos) {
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
