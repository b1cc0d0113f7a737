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

// The groups in the SVG's order: hatching, dots, lines on top.
void drawScene(cairo_t* cr, const Scene& scene, Rgb ink, Rgb paper) {
  cairo_set_source_rgb(cr, paper.r, paper.g, paper.b);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, ink.r, ink.g, ink.b);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (const Polyline& pl : scene.hatching) {
    cairo_set_line_width(cr, pl.width);
    polyline(cr, pl);
    cairo_stroke(cr);
  }
  // Circles as one path: with every circle turning the same way the non-zero fill is
  // their union, as separate SVG circles are.
  for (const cv::Vec3f& c : scene.dots) {
    cairo_new_sub_path(cr);
    cairo_arc(cr, c[0], c[1], c[2], 0.0, 2.0 * CV_PI);
  }
  cairo_fill(cr);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const Polyline& pl : scene.dotStrokes) {
    cairo_set_line_width(cr, pl.width);
    polyline(cr, pl);
    cairo_stroke(cr);
  }
  cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);
  for (const auto& loop : scene.lineLoops) {
    if (loop.empty()) continue;
    cairo_move_to(cr, loop[0].x, loop[0].y);
    for (size_t i = 1; i < loop.size(); ++i) cairo_line_to(cr, loop[i].x, loop[i].y);
    cairo_close_path(cr);
  }
  cairo_fill(cr);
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
  drawScene(cr.get(), scene, {0, 0, 0}, {1, 1, 1});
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

std::string toPdf(const Scene& scene, const PipelineParams& params, const Page& page) {
  const int wPx = page.widthPx > 0 ? page.widthPx : scene.width;
  const int hPx = page.heightPx > 0 ? page.heightPx : scene.height;
  // PDF points are 1/72 inch; pixels without a print size are 1/96 inch (CSS's).
  const double wPt = page.widthMm > 0 ? page.widthMm / 25.4 * 72.0 : wPx * 0.75;
  const double hPt = page.heightMm > 0 ? page.heightMm / 25.4 * 72.0 : hPx * 0.75;
  std::string bytes;
  SurfacePtr surface(cairo_pdf_surface_create_for_stream(
      [](void* closure, const unsigned char* data, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &bytes, wPt, hPt));
  check(cairo_surface_status(surface.get()), "cairo PDF surface");
  // Metadata that would change from run to run (the creation date) is left out, so that
  // the same input gives the same bytes.
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "hedcut " HEDCUT_VERSION);
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "");
  {
    ContextPtr cr(cairo_create(surface.get()));
    cairo_scale(cr.get(), wPt / scene.width, hPt / scene.height);
    drawScene(cr.get(), scene, rgb(params.ink), rgb(params.paper));
    check(cairo_status(cr.get()), "cairo drawing");
  }
  cairo_surface_finish(surface.get());
  check(cairo_surface_status(surface.get()), "cairo PDF");
  return bytes;
}

}  // namespace hedcut::vector
