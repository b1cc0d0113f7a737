#include "vector/draw.h"

#include <cairo-pdf.h>
#include <cairo.h>
#include <opencv2/imgproc.hpp>

#include <memory>
#include <stdexcept>

namespace hedcut::vector {
namespace {

// Move-only owners of cairo's reference-counted objects.
struct SurfaceFree {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextFree {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceFree>;
using ContextPtr = std::unique_ptr<cairo_t, ContextFree>;

void check(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS) throw std::runtime_error(std::string(what) + ": " + cairo_status_to_string(status));
}

struct Rgb {
  double r, g, b;
};
Rgb rgb(const std::array<std::uint8_t, 3>& c) { return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0}; }

void polyline(cairo_t* cr, const Polyline& pl) {
  if (pl.points.empty()) return;
  cairo_move_to(cr, pl.points[0].x, pl.points[0].y);
  // A single point: a zero-length segment, which round caps draw as a pen's dot.
  if (pl.points.size() == 1) cairo_line_to(cr, pl.points[0].x, pl.points[0].y);
  for (size_t i = 1; i < pl.points.size(); ++i) cairo_line_to(cr, pl.points[i].x, pl.points[i].y);
}

// Each polyline stroked at its own width, with the context's cap.
void strokeAll(cairo_t* cr, const std::vector<Polyline>& strokes) {
  for (const Polyline& pl : strokes) {
    cairo_set_line_width(cr, pl.width);
    polyline(cr, pl);
    cairo_stroke(cr);
  }
}

// The layers in the SVG's order: dots, hatching, lines on top (each `layers` keeps), over
// a paper already painted. One colour of ink: the order changes nothing of the look.
void drawScene(cairo_t* cr, const Scene& scene, Rgb ink, const Layers& layers = {}) {
  cairo_set_source_rgb(cr, ink.r, ink.g, ink.b);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  if (layers.dots) {
    // Circles as one path: with every circle turning the same way the non-zero fill is
    // their union, as separate SVG circles are.
    for (const cv::Vec3f& c : scene.dots) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, c[0], c[1], c[2], 0.0, 2.0 * CV_PI);
    }
    cairo_fill(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    strokeAll(cr, scene.dotStrokes);
  }
  if (layers.hatching) {
    // Runs whose width varies along them filled, each alone (a run crossing another the
    // other way round would cancel it under the non-zero rule); a pen's strokes stroked.
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    for (const Polyline& pl : scene.hatching) {
      if (!pl.variesInWidth()) {
        cairo_set_line_width(cr, pl.width);
        polyline(cr, pl);
        cairo_stroke(cr);
        continue;
      }
      const std::vector<cv::Point2f> o = outlineOf(pl);
      if (o.empty()) continue;
      cairo_move_to(cr, o[0].x, o[0].y);
      for (size_t i = 1; i < o.size(); ++i) cairo_line_to(cr, o[i].x, o[i].y);
      cairo_close_path(cr);
      cairo_fill(cr);
    }
  }
  if (layers.lines) {
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
    for (const auto& loop : scene.lineLoops) {
      if (loop.empty()) continue;
      cairo_move_to(cr, loop[0].x, loop[0].y);
      for (size_t i = 1; i < loop.size(); ++i) cairo_line_to(cr, loop[i].x, loop[i].y);
      cairo_close_path(cr);
    }
    cairo_fill(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    strokeAll(cr, scene.lineStrokes);
  }
}

}  // namespace

cv::Mat rasterise(const Scene& scene, double scale) {
  const double s = 2.0 * scale;
  const int w = std::max(1, static_cast<int>(std::lround(scene.width * s)));
  const int h = std::max(1, static_cast<int>(std::lround(scene.height * s)));
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  check(cairo_surface_status(surface.get()), "cairo image surface");
  ContextPtr cr(cairo_create(surface.get()));
  cairo_scale(cr.get(), s, s);
  cairo_set_tolerance(cr.get(), 0.02);
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  drawScene(cr.get(), scene, {0, 0, 0});
  check(cairo_status(cr.get()), "cairo drawing");
  cairo_surface_flush(surface.get());
  // RGB24 is 32 bits a pixel, the gray in every channel: take the blue byte.
  const cv::Mat bgra(h, w, CV_8UC4, cairo_image_surface_get_data(surface.get()),
                     static_cast<size_t>(cairo_image_surface_get_stride(surface.get())));
  cv::Mat gray, small;
  cv::extractChannel(bgra, gray, 0);
  gray.convertTo(gray, CV_32F, 1.0 / 255.0);
  cv::resize(gray, small, cv::Size(scene.width, scene.height), 0, 0, cv::INTER_AREA);
  return small;
}

std::string toPdf(const Scene& scene, const PipelineParams& params, const Page& page, const Layers& layers) {
  const int wPx = page.widthPx > 0 ? page.widthPx : scene.width;
  const int hPx = page.heightPx > 0 ? page.heightPx : scene.height;
  // PDF points are 1/72 inch; pixels without a print size are 1/96 inch (CSS's). The
  // picture's size, and the sheet's, which is the picture's unless it sits on a page.
  constexpr double kPtPerMm = 72.0 / 25.4;
  const double wPt = page.widthMm > 0 ? page.widthMm * kPtPerMm : wPx * 0.75;
  const double hPt = page.heightMm > 0 ? page.heightMm * kPtPerMm : hPx * 0.75;
  const double sheetW = page.onSheet() ? page.sheetWidthMm * kPtPerMm : wPt;
  const double sheetH = page.onSheet() ? page.sheetHeightMm * kPtPerMm : hPt;
  std::string bytes;
  SurfacePtr surface(cairo_pdf_surface_create_for_stream(
      [](void* closure, const unsigned char* data, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &bytes, sheetW, sheetH));
  check(cairo_surface_status(surface.get()), "cairo PDF surface");
  // Metadata that would change from run to run (the creation date) is left out, so that
  // the same input gives the same bytes.
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "hedcut " HEDCUT_VERSION);
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "");
  {
    ContextPtr cr(cairo_create(surface.get()));
    if (layers.paper && !params.paperNone) {
      const Rgb paper = rgb(params.paper);
      cairo_set_source_rgb(cr.get(), paper.r, paper.g, paper.b);
      cairo_paint(cr.get());
    }
    if (page.onSheet()) cairo_translate(cr.get(), page.offsetXMm * kPtPerMm, page.offsetYMm * kPtPerMm);
    cairo_scale(cr.get(), wPt / scene.width, hPt / scene.height);
    drawScene(cr.get(), scene, rgb(params.ink), layers);
    check(cairo_status(cr.get()), "cairo drawing");
  }
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), "cairo PDF");
  return bytes;
}

}  // namespace hedcut::vector
