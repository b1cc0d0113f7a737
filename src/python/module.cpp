// `import hedcut`: the hedcut pipeline for Python (pybind11). Pictures are numpy arrays,
// options are keywords named as the command line's options are (`smax_rel` for
// --smax-rel), parsed and checked by the same option table (app/run_options.h) and the
// library's validate(), so that a keyword means what its option means and is refused
// where the option is. The GIL is released while the GPU works.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/option_table.h"
#include "app/preset.h"
#include "app/run_options.h"
#include "core/levels.h"
#include "gpu/context.h"
#include "io/image_io.h"
#include "io/sequence_name.h"
#include "io/temp_name.h"
#include "job/video_job.h"
#include "still/still_job.h"
#include "video/av.h"
#include "video/reader.h"

namespace py = pybind11;
using namespace hedcut;
namespace fs = std::filesystem;

namespace {

// --- errors -----------------------------------------------------------------------------

// OSError with the file in .filename, as Python's own file errors carry it.
[[noreturn]] void raiseOsError(const std::string& path, const std::string& why) {
  py::object e = py::module_::import("builtins").attr("OSError")(EIO, why, path);
  PyErr_SetObject(PyExc_OSError, e.ptr());
  throw py::error_already_set();
}

[[noreturn]] void raiseValue(const std::string& what) { throw py::value_error(what); }

// --- options ----------------------------------------------------------------------------

std::string keywordOf(std::string name) {
  for (char& c : name)
    if (c == '-') c = '_';
  return name;
}

// Options of the command line's that are no keyword here: files, what reaches stderr, and
// what the program prints instead of converting.
bool commandLineOnly(const std::string& name) {
  for (const char* n : {"input", "output", "overwrite", "no-overwrite", "help-markdown", "help-man", "bash-completion", "stills-as", "clips-as", "gpu-info", "loglevel", "quiet",
                        "progress", "timings", "version", "help"})
    if (name == n) return true;
  return false;
}

// A keyword's value as the option's text on a command line.
std::string optionText(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
  if (py::isinstance<py::float_>(v)) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v.cast<double>());
    return buf;
  }
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::tuple>(v) || py::isinstance<py::list>(v)) {
    std::string s;
    for (const py::handle& item : v) s += (s.empty() ? "" : ",") + optionText(item);
    return s;
  }
  throw py::type_error("a number, a bool, a string, or a tuple of them, not " +
                       py::str(py::type::of(v).attr("__name__")).cast<std::string>());
}

// The keywords as the main command's options, parsed and checked through its table.
struct Options {
  app::RunOptions run;
  std::unique_ptr<CLI::App> cli = std::make_unique<CLI::App>();
  std::vector<app::BoundOption> bound;

  // What the keywords are for: a still's raster (kStill), its shapes (kStill | kVector),
  // or a clip (kVideo). An option for another kind is refused, as the program refuses it.
  Options(const py::kwargs& kwargs, unsigned kinds, const char* call) {
    bound = app::addRunOptions(*cli, run);
    std::vector<std::string> names, args;
    for (const auto& b : bound)
      if (!commandLineOnly(app::longName(*b.option))) names.push_back(keywordOf(app::longName(*b.option)));
    for (const auto& [key, value] : kwargs) {
      const std::string keyword = key.cast<std::string>();
      std::string name = keyword;
      for (char& c : name)
        if (c == '_') c = '-';
      const app::BoundOption* b = nullptr;
      for (const auto& o : bound)
        if (app::longName(*o.option) == name) b = &o;
      if (b == nullptr || commandLineOnly(name)) {
        const std::string near = app::nearestName(keyword, names);
        raiseValue(std::string(call) + ": no option '" + keyword + "'" +
                   (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
      }
      if (b->applies != app::kAll && (b->applies & kinds) == 0)
        raiseValue(std::string(call) + ": '" + keyword + "' is for " + app::appliesText(b->applies) + " only");
      if (value.is_none()) continue;  // the default
      if (b->applies == app::kVector) vectorOnly.push_back(keyword);
      if (b->option->get_expected_max() == 0 && !py::isinstance<py::bool_>(value))
        throw py::type_error(std::string(call) + ": '" + keyword + "' is True or False");
      args.push_back("--" + name + "=" + optionText(value));
    }
    std::reverse(args.begin(), args.end());
    try {
      cli->parse(args);
    } catch (const CLI::ParseError& e) {
      std::string what = app::presetErrorText(e.what());
      // The option's name as the caller wrote it.
      for (size_t at = what.find("--"); at != std::string::npos; at = what.find("--", at)) {
        size_t end = at + 2;
        while (end < what.size() && (std::isalnum(static_cast<unsigned char>(what[end])) || what[end] == '-')) ++end;
        const std::string kw = "'" + keywordOf(what.substr(at + 2, end - at - 2)) + "'";
        what.replace(at, end - at, kw);
        at += kw.size();
      }
      raiseValue(std::string(call) + ": " + what);
    }
    app::finishRunOptions(*cli, run);
    // The library's own check, told by the keyword of the option the field is bound to.
    for (const ParamError& e : validate(run.params))
      raiseValue(std::string(call) + ": '" + keyword(e.field) + "' " + e.reason);
  }

  // The keywords given that are for SVG and PDF only, which a raster refuses.
  std::vector<std::string> vectorOnly;

  // A library job's field (StillJobError, PathError::field) as its keyword.
  std::string keyword(const std::string& field) const {
    const std::string o = app::optionNamed(bound, field);
    return o.rfind("--", 0) == 0 ? keywordOf(o.substr(2)) : o;
  }

};

// --- pictures ---------------------------------------------------------------------------

// A numpy picture as 8-bit BGR: (H, W) gray, (H, W, 3) RGB or (H, W, 4) RGBA (composited
// over white, as a transparent file is read), 8-bit or floating point in [0, 1].
cv::Mat pictureOf(const py::array& a) {
  if (a.ndim() != 2 && a.ndim() != 3) raiseValue("a picture is (height, width) or (height, width, 3 or 4), not " +
                                                  std::to_string(a.ndim()) + "-dimensional");
  const int h = static_cast<int>(a.shape(0)), w = static_cast<int>(a.shape(1));
  const int c = a.ndim() == 3 ? static_cast<int>(a.shape(2)) : 1;
  if (c != 1 && c != 3 && c != 4) raiseValue("a picture has 1, 3 or 4 channels, not " + std::to_string(c));
  if (h < 1 || w < 1) raiseValue("an empty picture");
  cv::Mat m;
  if (py::isinstance<py::array_t<std::uint8_t>>(a)) {
    auto u = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(a);
    m = cv::Mat(h, w, CV_8UC(c), const_cast<std::uint8_t*>(u.data())).clone();
  } else if (py::isinstance<py::array_t<float>>(a) || py::isinstance<py::array_t<double>>(a)) {
    auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    cv::Mat(h, w, CV_32FC(c), const_cast<float*>(f.data())).convertTo(m, CV_8U, 255.0);
  } else {
    throw py::type_error("a picture is uint8, or float32/float64 in [0, 1], not " +
                         py::str(a.dtype()).cast<std::string>());
  }
  cv::Mat bgr;
  if (c == 1) cv::cvtColor(m, bgr, cv::COLOR_GRAY2BGR);
  else if (c == 3) cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  else {
    cv::Mat bgra;
    cv::cvtColor(m, bgra, cv::COLOR_RGBA2BGRA);
    bool flattened = false;
    bgr = io::flattenOntoWhite(bgra, flattened);  // as a file with alpha is read
  }
  return bgr;
}

// An output raster as numpy: gray (H, W), or RGB / RGBA in numpy's channel order.
py::array arrayOf(const cv::Mat& picture) {
  cv::Mat m;
  if (picture.channels() == 3) cv::cvtColor(picture, m, cv::COLOR_BGR2RGB);
  else if (picture.channels() == 4) cv::cvtColor(picture, m, cv::COLOR_BGRA2RGBA);
  else m = picture.isContinuous() ? picture : picture.clone();
  std::vector<py::ssize_t> shape{m.rows, m.cols};
  if (m.channels() > 1) shape.push_back(m.channels());
  py::array_t<std::uint8_t> out(shape);
  std::memcpy(out.mutable_data(), m.data, m.total() * m.elemSize());
  return out;
}

py::array pointsOf(const std::vector<cv::Point2f>& p) {
  py::array_t<float> a({static_cast<py::ssize_t>(p.size()), py::ssize_t{2}});
  std::memcpy(a.mutable_data(), p.data(), p.size() * sizeof(cv::Point2f));
  return a;
}

py::list strokesOf(const std::vector<vector::Polyline>& lines) {
  py::list out;
  for (const auto& l : lines) out.append(pointsOf(l.points));
  return out;
}

py::array widthsOf(const std::vector<vector::Polyline>& lines) {
  py::array_t<float> a(static_cast<py::ssize_t>(lines.size()));
  for (size_t i = 0; i < lines.size(); ++i) a.mutable_data()[i] = lines[i].width;
  return a;
}

// The shapes as numpy: dots as (x, y, r) rows, strokes as (n, 2) point arrays.
py::dict shapesOf(const vector::Scene& s) {
  py::dict d;
  d["width"] = s.width;
  d["height"] = s.height;
  py::array_t<float> dots({static_cast<py::ssize_t>(s.dots.size()), py::ssize_t{3}});
  std::memcpy(dots.mutable_data(), s.dots.data(), s.dots.size() * sizeof(cv::Vec3f));
  d["dots"] = dots;
  d["dot_strokes"] = strokesOf(s.dotStrokes);
  d["dot_stroke_widths"] = widthsOf(s.dotStrokes);
  d["hatching"] = strokesOf(s.hatching);
  d["hatching_widths"] = widthsOf(s.hatching);
  // Each run's width at each of its points (its strip widens and narrows along it).
  py::list pointWidths;
  for (const auto& l : s.hatching) {
    const std::vector<float> wv = l.variesInWidth() ? l.widths : std::vector<float>(l.points.size(), l.width);
    py::array_t<float> a(static_cast<py::ssize_t>(wv.size()));
    std::memcpy(a.mutable_data(), wv.data(), wv.size() * sizeof(float));
    pointWidths.append(a);
  }
  d["hatching_point_widths"] = pointWidths;
  py::list loops;
  for (const auto& l : s.lineLoops) loops.append(pointsOf(l));
  d["line_outlines"] = loops;
  d["line_strokes"] = strokesOf(s.lineStrokes);
  d["line_stroke_widths"] = widthsOf(s.lineStrokes);
  return d;
}

// --- the stylizer -----------------------------------------------------------------------

class PyStylizer {
 public:
  explicit PyStylizer(const py::kwargs& kwargs, const char* call = "Stylizer")
      : options_(kwargs, app::kStill | app::kVector, call) {
    std::string why;
    {
      py::gil_scoped_release release;
      ctx_ = gpu::GpuContext::create(why);
    }
    if (!ctx_) throw std::runtime_error("hedcut: no GPU context: " + why);
    owner_ = std::this_thread::get_id();
  }

  py::array stylize(const py::array& image) {
    if (!options_.vectorOnly.empty())
      raiseValue("stylize: '" + options_.vectorOnly.front() + "' is for SVG, PDF only (to_svg)");
    still::StillJobResult r = run(image, options_, false);
    return arrayOf(r.picture);
  }

  py::object toSvg(const py::array& image, bool shapes) {
    still::StillJobResult r = run(image, options_, true);
    if (shapes) return shapesOf(r.scene);
    return py::str(r.document);
  }

  std::string renderer() const { return ctx_->info().renderer + " (" + ctx_->info().platform + ")"; }

 private:
  still::StillJobResult run(const py::array& image, const Options& o, bool shapes) {
    // The EGL context is current on the thread that made it.
    if (std::this_thread::get_id() != owner_)
      throw std::runtime_error("hedcut: a Stylizer is used from the thread that made it");
    const cv::Mat bgr = pictureOf(image);
    still::StillJobOptions job = app::stillJobOf(o.run, "<array>", "");
    job.shapesInMemory = shapes;
    if (static_cast<std::uint64_t>(bgr.total()) > o.run.maxPixels)
      raiseValue("the picture's " + std::to_string(bgr.total()) + " pixels are over max_pixels (" +
                 std::to_string(o.run.maxPixels) + ")");
    const PipelineParams params = app::paramsForPicture(o.run, bgr.cols, bgr.rows);
    // The CLI's hint for a mostly dark picture, as a warning.
    if (const double dark = core::darkShare(bgr); !params.tone.autoLevels && dark > core::kMostlyDark) {
      const std::string hint = "the picture is " + std::to_string(static_cast<int>(dark * 100.0 + 0.5)) +
                               " % darker than a quarter of white, so its hedcut is mostly ink: auto_levels=True "
                               "stretches its tone";
      if (PyErr_WarnEx(PyExc_UserWarning, hint.c_str(), 1) != 0) throw py::error_already_set();
    }
    try {
      py::gil_scoped_release release;
      ctx_->makeCurrent();  // another Stylizer made or ended since leaves this one not current
      return still::convertStill(job, params, bgr, *ctx_);
    } catch (const still::StillJobError& e) {
      const std::string name = e.field == "size" ? "the output size" : e.field == "input" ? "the picture" : "'" + o.keyword(e.field) + "'";
      raiseValue(name + ": " + e.what());
    } catch (const PathError& e) {
      if (!e.field().empty()) raiseValue("'" + o.keyword(e.field()) + "': " + e.what());
      if (e.path() == "<array>") raiseValue(std::string("the picture ") + e.what());
      raiseOsError(e.path(), e.what());
    } catch (const std::invalid_argument& e) {
      raiseValue(e.what());
    } catch (const gpu::GlError& e) {
      throw std::runtime_error(std::string("hedcut: the GPU failed: ") + e.what());
    }
  }

  Options options_;
  std::optional<gpu::GpuContext> ctx_;
  std::thread::id owner_;
};

// --- video ------------------------------------------------------------------------------

py::dict convertVideo(const std::string& src, const std::string& dst, const py::object& progress, bool overwrite,
                      const py::kwargs& kwargs) {
  const bool vectorFrames = io::isVectorPath(dst);
  const Options o(kwargs, app::kVideo | (vectorFrames ? app::kVector : 0u), "convert_video");
  if (io::isStillImagePath(dst) && !io::isSequencePattern(dst))
    raiseValue(dst + ": a clip's output is a video (.mp4, .mkv, .gif) or numbered frames (frames/%04d.png)");
  if (vectorFrames && !io::isSequencePattern(dst))
    raiseValue(dst + ": a clip's SVG or PDF frames need a numbered name, such as frames/%04d.svg");
  io::SequenceFolder folder(dst);
  if (const std::error_code& ec = folder.error(); ec)
    raiseOsError(fs::path(dst).parent_path().string(), "cannot make the folder for the frames: " + ec.message());
  io::OutputLock lock(dst);
  if (lock.contended()) raiseOsError(dst, "another hedcut run is writing it");
  if (const std::string existing = io::existingOutput(dst); !existing.empty() && !overwrite)
    raiseOsError(existing, "exists (overwrite=True replaces it)");
  job::VideoJobOptions job = o.run.video;
  job.input = src;
  job.output = vectorFrames ? std::string() : dst;
  job.maxPixels = o.run.maxPixels;
  job.quiet = true;
  std::atomic<bool> stop{false};
  std::optional<py::error_already_set> raised;  // the progress callable's, or a signal's
  job::VideoJobCallbacks cb;
  cb.warn = [](const std::string& line) {
    py::gil_scoped_acquire gil;
    PyErr_WarnEx(PyExc_RuntimeWarning, line.c_str(), 1);
  };
  cb.progress = [&](const job::VideoJobProgress& p) {
    py::gil_scoped_acquire gil;
    if (raised) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!progress.is_none()) progress(p.done, p.total);
    } catch (py::error_already_set& e) {
      raised.emplace(std::move(e));
      stop = true;
    }
  };
  job::VideoJobResult r;
  try {
    py::gil_scoped_release release;
    std::optional<video::VideoReader> reader(std::in_place, src, 0.0, &stop);
    app::sizeClip(o.run, job, reader->info().width, reader->info().height);
    job::checkVideoJob(job, reader->info());
    std::string why;
    std::optional<gpu::GpuContext> ctx = gpu::GpuContext::create(why);
    if (!ctx) throw GpuUnavailable("no GPU context: " + why);
    job.maxTextureSize = ctx->info().maxTextureSize;
    const int w = reader->info().width, h = reader->info().height;
    const PipelineParams params = app::paramsForPicture(o.run, w, h);
    const still::VectorOptions shapes = app::vectorOptionsOf(o.run);
    std::function<void(const Pipeline&, const job::VideoJobProgress&)> onFrame;
    if (vectorFrames)
      onFrame = [&](const Pipeline& pl, const job::VideoJobProgress& p) {
        still::writeVector(pl, params, io::sequenceFrame(dst, static_cast<long long>(p.done)), w, h, o.run.size, shapes);
      };
    r = job::runVideoJob(job, params, *reader, stop, cb, onFrame);
  } catch (const still::OutputSizeError& e) {
    raiseValue("convert_video: '" + o.keyword(e.field) + "': " + e.what());
  } catch (const PathError& e) {
    if (raised) throw *raised;
    if (!e.field().empty()) raiseValue("convert_video: '" + o.keyword(e.field()) + "': " + e.what());
    raiseOsError(e.path(), e.what());
  } catch (const GpuUnavailable& e) {
    throw std::runtime_error(std::string("hedcut: ") + e.what());
  } catch (const gpu::GlError& e) {
    throw std::runtime_error(std::string("hedcut: the GPU failed: ") + e.what());
  }
  if (raised) throw *raised;
  py::dict d;
  d["frames_written"] = r.framesWritten;
  d["frames_expected"] = r.framesExpected;
  d["scene_cuts"] = r.sceneCuts;
  d["corrupt_packets"] = r.corruptPackets;
  d["warm_flow"] = r.warmFlow;
  d["truncated"] = r.truncated;
  d["seconds"] = r.seconds;
  return d;
}

// A still file as an RGB array (8-bit; a transparent one composited over white), read as
// the command line reads it.
py::array imread(const std::string& path, std::uint64_t maxPixels) {
  cv::Mat bgr;
  try {
    py::gil_scoped_release release;
    bgr = io::loadImage(path, maxPixels);
  } catch (const PathError& e) {
    raiseOsError(e.path().empty() ? path : e.path(), e.what());
  }
  return arrayOf(bgr);
}

// An array (gray, RGB, RGBA; uint8) written as the command line writes its output: by the
// extension, to a temporary name renamed when whole; with dpi, the resolution it prints at
// (as a --print-size raster records it).
void imwrite(const std::string& path, const py::array& image, double dpi) {
  auto u = py::array_t<std::uint8_t, py::array::c_style>::ensure(image);
  if (!u || (u.ndim() != 2 && u.ndim() != 3)) throw py::type_error("imwrite: a uint8 (H, W) or (H, W, 3 or 4) array");
  const int c = u.ndim() == 3 ? static_cast<int>(u.shape(2)) : 1;
  if (c != 1 && c != 3 && c != 4) raiseValue("imwrite: a picture has 1, 3 or 4 channels, not " + std::to_string(c));
  if (!std::isfinite(dpi) || dpi < 0 || dpi > 1e5) raiseValue("imwrite: 'dpi': not 0 (none) or a resolution up to 100000");
  const cv::Mat m(static_cast<int>(u.shape(0)), static_cast<int>(u.shape(1)), CV_8UC(c),
                  const_cast<std::uint8_t*>(u.data()));
  cv::Mat out = c == 1 ? m : cv::Mat();  // a conversion into a Mat of its own, not the caller's array
  if (c == 3) cv::cvtColor(m, out, cv::COLOR_RGB2BGR);
  else if (c == 4) cv::cvtColor(m, out, cv::COLOR_RGBA2BGRA);
  try {
    py::gil_scoped_release release;
    io::writeImageAtomic(path, out, dpi);
  } catch (const PathError& e) {
    raiseOsError(e.path().empty() ? path : e.path(), e.what());
  }
}

// Every keyword, with its default, what it applies to and its help, from the table.
py::dict optionsTable() {
  app::RunOptions run;
  CLI::App cli;
  py::dict d;
  for (const auto& b : app::addRunOptions(cli, run)) {
    const std::string name = app::longName(*b.option);
    if (commandLineOnly(name) || b.option->get_group().empty()) continue;
    py::dict row;
    row["default"] = b.option->get_default_str();
    row["applies_to"] = app::appliesText(b.applies);
    row["help"] = b.option->get_description();
    d[py::str(keywordOf(name))] = row;
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(hedcut, m) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  av_log_set_level(AV_LOG_QUIET);
  m.doc() =
      "hedcut: photographs and video clips to hedcut illustrations, after \"Structure grid for directional "
      "stippling\". Pictures are numpy arrays (uint8, or float in [0, 1]; (H, W) gray, (H, W, 3) RGB, (H, W, 4) "
      "RGBA); options are the command line's, by keyword (smax_rel for --smax-rel; hedcut.options() lists them).";
  m.attr("__version__") = HEDCUT_VERSION;
  py::class_<PyStylizer>(m, "Stylizer",
                         "Stylizer(**options): a GPU context and the options, kept across calls (use it from the "
                         "thread that made it)")
      .def(py::init<const py::kwargs&>())
      .def("stylize", &PyStylizer::stylize, py::arg("image"),
           "the hedcut of `image` as a uint8 array: (H, W) gray, (H, W, 3) RGB with ink or paper colours, "
           "(H, W, 4) RGBA with paper='none'")
      .def("to_svg", &PyStylizer::toSvg, py::arg("image"), py::arg("shapes") = false,
           "the hedcut as SVG text, or with shapes=True as a dict of numpy arrays: dots (N, 3) of x, y, r; "
           "hatching, line_strokes, line_outlines and dot_strokes as lists of (n, 2) point arrays, with their widths")
      .def_property_readonly("renderer", &PyStylizer::renderer, "the GPU that runs it and the EGL platform");
  m.def(
      "stylize",
      [](const py::array& image, const py::kwargs& kwargs) { return PyStylizer(kwargs, "stylize").stylize(image); },
      py::arg("image"), "stylize(image, **options): the hedcut of a picture (a Stylizer made for one call)");
  m.def(
      "to_svg",
      [](const py::array& image, bool shapes, const py::kwargs& kwargs) {
        return PyStylizer(kwargs, "to_svg").toSvg(image, shapes);
      },
      py::arg("image"), py::arg("shapes") = false,
      "to_svg(image, shapes=False, **options): the hedcut as SVG text or, with shapes=True, numpy shapes");
  m.def("convert_video", &convertVideo, py::arg("src"), py::arg("dst"), py::arg("progress") = py::none(),
        py::arg("overwrite") = false,
        "convert_video(src, dst, progress=None, overwrite=False, **options): a clip to a hedcut clip (.mp4, .mkv, "
        ".gif, frames/%04d.png or .svg), warm-started frame to frame; progress(done, total) after each frame (total 0 "
        "when unknown), and an exception it raises (or Ctrl-C) stops the run, leaving a playable file of the frames "
        "done. Returns a dict of what was written.");
  m.def("imread", &imread, py::arg("path"), py::arg("max_pixels") = std::uint64_t{40'000'000},
        "imread(path): a still (PNG, JPEG, BMP, TIFF, WebP, PNM) as a uint8 RGB array, read as the command line "
        "reads it");
  m.def("imwrite", &imwrite, py::arg("path"), py::arg("image"), py::arg("dpi") = 0.0,
        "imwrite(path, image, dpi=0): a uint8 array written by the extension (.png, .jpg, .tif), whole or not at all; "
        "dpi > 0 records the resolution it prints at");
  m.def("options", &optionsTable, "every keyword: its default, what it applies to, and its help");
}
