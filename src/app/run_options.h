#pragma once
// The main command's options (everything but the subcommands), bound to RunOptions: one
// table for them (option_table.h), so that the program, the option fuzzer
// (fuzz/fuzz_options.cpp), the refusals, presets and --help-markdown agree.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "app/options.h"
#include "io/image_io.h"
#include "still/output_size.h"
#include "still/still_job.h"
#include "vector/svg.h"
#include "app/preset.h"
#include "job/video_job.h"
#include "video/writer.h"
#include "core/params.h"

namespace hedcut::app {

using job::kX264Presets;

struct RunOptions {
  PipelineParams params;
  std::vector<std::string> inputs;
  std::string output, debugDir, logLevel = "info", progress = "auto";
  std::string stillsAs = "png", clipsAs = "mp4";  // a batch's output types, by extension
  std::uint64_t maxPixels = 40'000'000;
  int tile = 0;                 // stills: > 0 draws in tiles with cores this wide (pipeline/tiled.h)
  double gpuMemoryMiB = 4096;  // stills: a larger one is drawn in tiles (kDefaultStillBudgetBytes)
  int dotsAcross = 0;  // > 0: the spacing from each input's size (spacingForDotsAcross)
  // No --spacing or --dots-across: the spacing from each input's size (spacingForPicture).
  // Set by finishRunOptions once the command line is parsed.
  bool autoSpacing = false;
  bool gpuInfo = false, timings = false, overwrite = false, noOverwrite = false, helpMarkdown = false;
  bool helpMan = false, bashCompletion = false;  // print the manual page or the completion script (app/manual.h)
  job::VideoJobOptions video;
  still::OutputSizeOptions size;
  bool plotOrder = false;
  std::string dotStyle = "circle";
  std::string layers;  // --layers; empty: the job's default
  double penSpeed = 0.0;  // --pen-speed, mm/s; 0: no plot-time estimate
  std::string lineStyle;  // --line-style; empty: the job's default
  double maxInk = 1.0;    // --max-ink
};

// "dots,lines" as the layers it names; nullopt when a name is not a layer or none is given.
inline std::optional<::hedcut::vector::Layers> layersNamed(const std::string& list) {
  ::hedcut::vector::Layers l{false, false, false, false};
  size_t at = 0;
  bool any = false;
  while (at <= list.size()) {
    const size_t comma = std::min(list.find(',', at), list.size());
    const std::string name = list.substr(at, comma - at);
    if (name == "paper") l.paper = true;
    else if (name == "dots") l.dots = true;
    else if (name == "hatching") l.hatching = true;
    else if (name == "lines") l.lines = true;
    else return std::nullopt;
    any = true;
    at = comma + 1;
  }
  return any ? std::optional<::hedcut::vector::Layers>(l) : std::nullopt;
}

// The main command's own options, one row each (option_table.h; the pipeline's are
// pipelineRows()), none of them in presets, which hold the picture's settings: those
// before the pipeline's in --help, and those after.
inline const std::vector<OptionRow<RunOptions>>& runRowsFirst() {
  using O = RunOptions;
  static const std::vector<OptionRow<O>> rows{
      inGroup(kInputOutput, plainRow<O>(kAll, [](auto& o) -> auto& { return o.inputs; }, [](CLI::App& app, auto& v) {
        return app.add_option("input", v,
                     "input image (PNG, JPEG, BMP, TIFF, WebP, PNM; - for stdin) or video (anything libav reads; image "
                     "sequences as frames/%04d.png); several, or a folder, convert into the -o folder");
      })),
      inGroup(kInputOutput, plainRow<O>("output", kAll, [](auto& o) -> auto& { return o.output; }, [](CLI::App& app, auto& v) {
        return app.add_option("-o,--output", v,
                     "output: .png/.jpg/.jpeg/.tif for an image, .svg or .pdf for its vector shapes (- for PNG on stdout); .mp4, .mkv, "
                     ".gif (animated, 256 colours, no sound), frames/%04d.png (or .jpg, .tif), or frames/%04d.svg or .pdf (vector frames) for a video; a folder (ending in / to "
                     "create it) for several inputs, each named after its input");
      })),
      inGroup(kInputOutput, plainRow<O>(kStill, [](auto& o) -> auto& { return o.stillsAs; }, [](CLI::App& app, auto& v) {
        return app.add_option("--stills-as", v,
                              "a batch's stills (a folder or several inputs into -o DIR/): the type each is written as, "
                              "DIR/NAME.TYPE (svg or pdf: vector shapes, for a plotter)")
          ->transform(oneOf(io::stillOutputTypes()))
          ->capture_default_str();
      })),
      inGroup(kInputOutput, plainRow<O>(kVideo, [](auto& o) -> auto& { return o.clipsAs; }, [](CLI::App& app, auto& v) {
        return app.add_option("--clips-as", v, "a batch's clips: the type each is written as, DIR/NAME.TYPE")
          ->transform(oneOf(video::kClipOutputTypes))
          ->capture_default_str();
      })),
      inGroup(kInputOutput, plainRow<O>(kAll, [](auto& o) -> auto& { return o.overwrite; }, [](CLI::App& app, auto& v) {
        return app.add_flag("-y,--overwrite", v,
                               "replace an existing output. Without it an existing output is kept and hedcut exits 1: it "
                               "cannot ask (it runs in scripts), and a rerun must not replace earlier work by accident");
      })),
      inGroup(kInputOutput, plainRow<O>(kAll, [](auto& o) -> auto& { return o.noOverwrite; }, [](CLI::App& app, auto& v) {
        return app.add_flag("-n,--no-overwrite", v, "never replace an existing output (the default, made explicit)")
          ->excludes(app.get_option("--overwrite"));
      })),

  };
  return rows;
}

inline const std::vector<OptionRow<RunOptions>>& runRowsAfter() {
  using O = RunOptions;
  static const std::vector<OptionRow<O>> rows{
      inGroup(kLook, plainRow<O>(kAll, [](auto& o) -> auto& { return o.dotsAcross; }, [](CLI::App& app, auto& v) {
        return app.add_option("--dots-across", v,
                     "choose the spacing d for each input so that its shorter side is N dots across (d = side / N, "
                     "2 to 64 px): a thumbnail and a large scan both come out as hedcuts; excludes -d (of a preset "
                     "and the command line, the command line's wins)")
          ->check(range(2, 100000));
      })),
      inGroup(kDiagnostics, plainRow<O>(kStill, [](auto& o) -> auto& { return o.debugDir; }, [](CLI::App& app, auto& v) {
        return app.add_option("--debug-dir", v, "stills: write every intermediate stage as a PNG into this folder");
      })),
      inGroup(kLook, row<O>("workSpacing", kAll, [](auto& o) -> auto& { return o.video.workSpacing; }, [](CLI::App& app, auto& v) {
        return app.add_option("--work-spacing", v,
                     "draw a picture whose spacing d is above N px from a copy scaled by N / d: its grid, lines and tone "
                     "found there, at the paper's d = 6 by default, and its dots drawn from that grid at the output's "
                     "size, not enlarged; the same look in a fraction of the time and memory (a 4000 x 3000 photo, d = 30, "
                     "runs at 800 x 600). Pixel settings of the analysis, such as --tone-sigma, then count working pixels. "
                     "0: every pixel of the input")
          ->check(range(0, static_cast<int>(paramRange("spacing").hi)))->capture_default_str();
      })),
      inGroup(kInputOutput, plainRow<O>("maxPixels", kAll, [](auto& o) -> auto& { return o.maxPixels; }, [](CLI::App& app, auto& v) {
        return app.add_option("--max-pixels", v, "refuse a still, or a video's frames, with more pixels than this (checked "
                                                "from the file's header, before decoding)")
          ->check(range(std::uint64_t{1}, std::uint64_t{1} << 32))->capture_default_str();
      })),
      inGroup(kDiagnostics, plainRow<O>("tile", kStill, [](auto& o) -> auto& { return o.tile; }, [](CLI::App& app, auto& v) {
        return app.add_option("--gpu-tile", v,
                     "stills: draw on the GPU in overlapping tiles of N x N px (plus margins each side) instead of all at once, "
                     "with no seam; 0: only when the still is over the GPU's texture limit or --gpu-memory")
          ->check(CLI::Validator(
              [](std::string& text) -> std::string {
                // 0 (the default) leaves it to the still's size; a tile narrower than 16 px is all margin.
                const long n = std::strtol(text.c_str(), nullptr, 10);
                return text == "0" || (n >= 16 && n <= (1 << 20)) ? std::string() : "not 0 or 16 to 1048576: " + text;
              },
              "0 or 16 to 1048576"))
          ->capture_default_str();
      })),
      inGroup(kDiagnostics, plainRow<O>("gpuMemoryMiB", kStill, [](auto& o) -> auto& { return o.gpuMemoryMiB; }, [](CLI::App& app, auto& v) {
        return app.add_option("--gpu-memory", v,
                     "stills: the GPU memory in MiB a still may take (about 100 bytes a pixel); a larger still is drawn "
                     "in tiles")
          ->check(finite())->check(range(64.0, 1048576.0))->capture_default_str();
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.timings; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--timings", v,
                   "print each pass's time to stderr (per frame on average for video, with its CPU time and every "
                   "thread's CPU by what it does)");
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.logLevel; }, [](CLI::App& app, auto& v) {
        return app.add_option("--loglevel", v, "what reaches stderr: quiet (nothing), error, warning (no progress), info")
          ->transform(oneOf({"quiet", "error", "warning", "info"}))->capture_default_str();
      })),
      inGroup(kVideoGroup, plainRow<O>("warmFlow", kVideo, [](auto& o) -> auto& { return o.video.warmFlow; }, [](CLI::App& app, auto& v) {
        return app.add_option("--warm-flow", v,
                     "video: the warm start's optical flow between the input frames: DIS at its medium preset with "
                     "patches searched down to full resolution (medium-full), the preset as it is (medium: down to "
                     "half resolution, then upsampled), fast, or fast on frames halved from 640 px wide (fast-half); gpu: "
                     "our own DIS in compute shaders with the medium-full settings, computed on the GPU and free of the "
                     "CPU; auto: gpu on a real GPU, medium on a software renderer such as llvmpipe (where the GPU's "
                     "flow runs on the CPU, and slower)")
          ->transform(oneOf(hedcut::job::kWarmFlows))->capture_default_str();
      })),
      inGroup(kVideoGroup, plainRow<O>("warmMask", kVideo, [](auto& o) -> auto& { return o.video.warmMask; }, [](CLI::App& app, auto& v) {
        return app.add_option("--warm-mask", v,
                     "video: where the warm start trusts its flow: inverse (the backward flow checked against its own "
                     "inverse, which fails at disocclusions, folds and motion boundaries) or flows (against a second flow "
                     "computed the other way: the same coherence for twice the flow's time)")
          ->transform(oneOf(hedcut::job::kWarmMasks))->capture_default_str();
      })),
      inGroup(kVideoGroup, plainRow<O>(kVideo, [](auto& o) -> auto& { return o.video.cold; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--cold", v, "video: process every frame independently (no warm start)");
      })),
      inGroup(kVideoGroup, plainRow<O>("maxFrames", kVideo, [](auto& o) -> auto& { return o.video.maxFrames; }, [](CLI::App& app, auto& v) {
        return app.add_option("--frames", v, "video: stop after N frames")->check(range(int64_t{1}, int64_t{1} << 40));
      })),
      inGroup(kVideoGroup, plainRow<O>("maxSeconds", kVideo, [](auto& o) -> auto& { return o.video.maxSeconds; }, [](CLI::App& app, auto& v) {
        return app.add_option("--duration", v, "video: stop after this many seconds of the clip (from --start), as ffmpeg's -t")
            ->check(range(1e-3, 1e9))
            ->check(finite());
      })),
      inGroup(kVideoGroup, plainRow<O>("startSeconds", kVideo, [](auto& o) -> auto& { return o.video.startSeconds; }, [](CLI::App& app, auto& v) {
        return app.add_option("--start", v, "video: begin at this time, seconds")
          ->check(finite())->check(range(0.0, 1e9));
      })),
      inGroup(kVideoGroup, plainRow<O>("warmupFrames", kVideo, [](auto& o) -> auto& { return o.video.warmupFrames; }, [](CLI::App& app, auto& v) {
        return app.add_option("--warmup", v, "video: frames before --start stylised to prime the grid, not written")
          ->check(range(0, 1000))->capture_default_str();
      })),
      inGroup(kVideoGroup, plainRow<O>("crf", kVideo, [](auto& o) -> auto& { return o.video.crf; }, [](CLI::App& app, auto& v) {
        return app.add_option("--crf", v, "video: libx264 quality (0 best .. 51 worst)")->check(range(0, 51))
          ->capture_default_str();
      })),
      inGroup(kVideoGroup, plainRow<O>("preset", kVideo, [](auto& o) -> auto& { return o.video.preset; }, [](CLI::App& app, auto& v) {
        return app.add_option("--x264-preset", v, "video: libx264 preset (speed against size)")
          ->transform(oneOf(kX264Presets))
          ->capture_default_str();
      })),
      inGroup(kVideoGroup, plainRow<O>(kVideo, [](auto& o) -> auto& { return o.video.noAudio; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--no-audio", v, "video: write the video stream alone (no audio copied from the input)");
      })),
      inGroup(kVideoGroup, plainRow<O>(kVideo, [](auto& o) -> auto& { return o.video.joinable; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--joinable", v,
                   "video: H.264 without B-frames, so that parts made apart join by stream copy (what hedcut run-segment "
                   "writes)");
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.video.quiet; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--quiet", v, "no progress display (--loglevel warning)");
      })),
      inGroup(kVideoGroup, plainRow<O>(kVideo, [](auto& o) -> auto& { return o.progress; }, [](CLI::App& app, auto& v) {
        return app.add_option("--progress", v,
                     "video: the progress display: auto (a line redrawn on a terminal, a line every 5 s into a file or "
                     "pipe), frames (a line \"frame N/M\" for every frame written, for a program reading stderr)")
          ->transform(oneOf({"auto", "frames"}))->capture_default_str();
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.helpMarkdown; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--help-markdown", v,
                            "print the options as a Markdown table (the README's is made from it), then exit");
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.helpMan; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--help-man", v, "print the manual page (man(7) markup, what man shows once installed), then exit");
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.bashCompletion; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--bash-completion", v,
                            "print the bash completion script (installed under share/bash-completion), then exit");
      })),
      inGroup(kDiagnostics, plainRow<O>(kAll, [](auto& o) -> auto& { return o.gpuInfo; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--gpu-info", v, "print the GPU platform, vendor and renderer, then exit");
      })),
      inGroup(kInputOutput, plainRow<O>("size.width", kAll, [](auto& o) -> auto& { return o.size.width; }, [](CLI::App& app, auto& v) {
        return app.add_option("--width", v,
                     "output width in pixels (the input's aspect kept): a larger still or clip is drawn at that size "
                     "from the grid, not enlarged, a smaller one area-averaged down; an SVG or PDF takes it as its "
                     "page size")
          ->check(range(1, 65536));
      })),
      inGroup(kInputOutput, plainRow<O>("size.height", kAll, [](auto& o) -> auto& { return o.size.height; }, [](CLI::App& app, auto& v) {
        return app.add_option("--height", v, "output height in pixels (with --width: the largest size inside both)")
          ->check(range(1, 65536));
      })),
      inGroup(kInputOutput, plainRow<O>("size.printSize", kAll, [](auto& o) -> auto& { return o.size.printSize; }, [](CLI::App& app, auto& v) {
        return app.add_option("--print-size", v,
                     "the printed size, such as 10cm, 4in, 150x100mm or a sheet, A4 (the largest inside both; a sheet turned to the picture): an SVG's or PDF's page, "
                     "and with --dpi (300 if not given) a raster's pixels");
      })),
      inGroup(kInputOutput, plainRow<O>("size.dpi", kAll, [](auto& o) -> auto& { return o.size.dpi; }, [](CLI::App& app, auto& v) {
        return app.add_option("--dpi", v, "pixels per inch of a raster printed at --print-size")
          ->check(finite())->check(range(1.0, 10000.0));
      })),
      inGroup(kVectorGroup, plainRow<O>(kVector, [](auto& o) -> auto& { return o.plotOrder; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--plot-order", v,
                   "SVG/PDF: order each group's shapes for a pen plotter (nearest neighbour, then 2-opt) and print the "
                   "pen-up travel before and after");
      })),
      inGroup(kVectorGroup, plainRow<O>(kVector, [](auto& o) -> auto& { return o.dotStyle; }, [](CLI::App& app, auto& v) {
        return app.add_option("--dot-style", v,
                     "SVG/PDF: how a dot is drawn: circle (filled; with --pen-width, rings a pen width apart), spiral or "
                     "hatch (one pen stroke each; need --pen-width)")
          ->transform(oneOf({"circle", "spiral", "hatch"}))->capture_default_str();
      })),
      inGroup(kVectorGroup, plainRow<O>("size.penWidth", kVector, [](auto& o) -> auto& { return o.size.penWidth; }, [](CLI::App& app, auto& v) {
        return app.add_option("--pen-width", v,
                     "SVG/PDF: the plotter pen's width, in output pixels (2) or with a unit and --print-size or --page "
                     "(0.3mm): dots are drawn as strokes of this pen (--dot-style), hatching as strokes of it side by "
                     "side, and the paper is left out (a plotter draws on the paper itself; --layers keeps it)");
      })),
      inGroup(kVectorGroup, plainRow<O>("size.page", kVector, [](auto& o) -> auto& { return o.size.page; }, [](CLI::App& app, auto& v) {
        return app.add_option("--page", v,
                     "SVG/PDF: the sheet the picture is centred on, inside --margin, its aspect kept: A5, A4, A3, A2, "
                     "Letter, Legal, Tabloid, or WxH with a unit (210x297mm); --print-size is then the picture's own "
                     "size, which must fit");
      })),
      inGroup(kVectorGroup, plainRow<O>("size.margin", kVector, [](auto& o) -> auto& { return o.size.margin; }, [](CLI::App& app, auto& v) {
        return app.add_option("--margin", v, "SVG/PDF: the page's margin on every side, a length (default 10mm)");
      })),
      inGroup(kVectorGroup, plainRow<O>("size.landscape", kVector, [](auto& o) -> auto& { return o.size.landscape; }, [](CLI::App& app, auto& v) {
        return app.add_flag("--landscape", v, "SVG/PDF: the page turned, its long side across");
      })),
      inGroup(kVectorGroup, plainRow<O>(kVector, [](auto& o) -> auto& { return o.penSpeed; }, [](CLI::App& app, auto& v) {
        return app.add_option("--pen-speed", v,
                     "SVG/PDF with --plot-order and a print size or page: the plotter's speed in mm/s, for an estimate of "
                     "the plot's time before and after the order (pen-up moves at the same speed, each pen-down 0.25 s "
                     "more for the lift)")
          ->check(finite())->check(range(0.1, 10000.0));
      })),
      inGroup(kVectorGroup, plainRow<O>(kVector, [](auto& o) -> auto& { return o.lineStyle; }, [](CLI::App& app, auto& v) {
        return app.add_option("--line-style", v,
                     "SVG/PDF: the feature lines as centreline strokes of their widths (what a pen draws; the default "
                     "with --pen-width, where a wide line is several strokes of the pen) or as filled outlines (the "
                     "default without)")
          ->transform(oneOf({"centreline", "outline"}));
      })),
      inGroup(kVectorGroup, plainRow<O>(kVector, [](auto& o) -> auto& { return o.maxInk; }, [](CLI::App& app, auto& v) {
        return app.add_option("--max-ink", v,
                     "SVG/PDF: at most this share of the dark areas (tone below 0.25) inked: the dots and hatching there "
                     "trimmed until it holds, so that a broad pen does not flood them (with a pen width, the share is "
                     "reported)")
          ->check(finite())->check(range(0.05, 1.0))->capture_default_str();
      })),
      inGroup(kVectorGroup, plainRow<O>(kVector, [](auto& o) -> auto& { return o.layers; }, [](CLI::App& app, auto& v) {
        return app.add_option("--layers", v,
                     "SVG/PDF: the layers to write, a comma list of paper, dots, hatching and lines (default: all, "
                     "without paper when a pen draws)")
          ->type_name("LIST");
      })),
  };
  return rows;
}

// The main command's own rows named (long names) in `names`, bound to `o`: a program that
// takes some of them beside the pipeline's (the preview's --dots-across).
inline std::vector<BoundOption> addRunOptionsNamed(CLI::App& app, RunOptions& o, const std::vector<std::string>& names) {
  std::vector<BoundOption> out;
  // Each row's name, from the rows bound in order to a scratch command (one may refer to
  // an earlier one, as -n to -y).
  CLI::App scratch;
  RunOptions unused;
  for (const auto* rows : {&runRowsFirst(), &runRowsAfter()})
    for (const auto& r : *rows) {
      if (std::find(names.begin(), names.end(), longName(*r.bind(scratch, unused))) == names.end()) continue;
      CLI::Option* opt = r.bind(app, o);
      if (r.group) opt->group(r.group);
      out.push_back({opt, r.applies, r.field});
    }
  return out;
}

// Binds every option of the main command (the subcommands have their own) and returns
// them with what each applies to.
inline std::vector<BoundOption> addRunOptions(CLI::App& app, RunOptions& o) {
  app.set_version_flag("--version", std::string("hedcut ") + HEDCUT_VERSION);
  std::vector<BoundOption> all = bindRows(app, o, runRowsFirst(), kStill | kVideo | kVector);
  for (const auto& b : addPipelineOptions(app, o.params)) all.push_back(b);
  for (const auto& b : bindRows(app, o, runRowsAfter(), kStill | kVideo | kVector)) all.push_back(b);
  addPresetOption(app);
  all.push_back({app.get_config_ptr(), kAll});
  // --help and --version head the first section (a section's place is its first option's).
  app.get_help_ptr()->group(kInputOutput);
  if (CLI::Option* v = app.get_option_no_throw("--version")) v->group(kInputOutput);
  return all;
}

// What the parse leaves to be worked out from the options given (call after app.parse).
// Throws CLI::ParseError.
inline void finishRunOptions(const CLI::App& app, RunOptions& o) {
  // --spacing and --dots-across: one of them on the command line wins over the other in a
  // preset (the newspaper look's dots across, a -d given with it); both on the command
  // line, or both in the preset, cannot be.
  const CLI::Option* across = app.get_option_no_throw("--dots-across");
  if (spacingGiven(app) && across != nullptr && across->count() > 0) {
    const std::vector<std::string> keys = presetKeys(app);
    const bool spacingPreset = std::count(keys.begin(), keys.end(), "spacing") > 0;
    const bool acrossPreset = std::count(keys.begin(), keys.end(), "dots-across") > 0;
    if (spacingPreset == acrossPreset) throw CLI::ExcludesError("--spacing", "--dots-across");
    if (acrossPreset) o.dotsAcross = 0;  // the command line's -d
  }
  o.autoSpacing = o.dotsAcross == 0 && !spacingGiven(app);
}

// How a vector output draws its shapes, from --dot-style, --plot-order, --layers,
// --line-style and --max-ink.
inline still::VectorOptions vectorOptionsOf(const RunOptions& o) {
  return {o.dotStyle == "spiral"  ? vector::DotStyle::Spiral
          : o.dotStyle == "hatch" ? vector::DotStyle::Hatch
                                  : vector::DotStyle::Circle,
          o.plotOrder, o.layers.empty() ? std::nullopt : layersNamed(o.layers),
          o.lineStyle.empty() ? std::nullopt : std::optional<bool>(o.lineStyle == "centreline"), o.maxInk};
}

// The still job of `input` into `output` (empty: kept in memory) with the options' output
// size, shapes, tiles, limits and debug views.
inline still::StillJobOptions stillJobOf(const RunOptions& o, const std::string& input, const std::string& output) {
  still::StillJobOptions job;
  job.input = input;
  job.output = output;
  job.size = o.size;
  job.vector = vectorOptionsOf(o);
  job.tile = o.tile;
  job.gpuMemoryMiB = o.gpuMemoryMiB;
  job.maxPixels = o.maxPixels;
  job.workSpacing = o.video.workSpacing;
  job.debugDir = o.debugDir;
  return job;
}

// A clip's output frame size from the output size options (--width, --height, --print-size
// with --dpi), as a still's raster is sized; nothing when they keep the input's. Throws
// still::OutputSizeError.
inline void sizeClip(const RunOptions& o, job::VideoJobOptions& job, int width, int height) {
  const still::ResolvedSize r = still::resolveOutputSize(width, height, o.size, false);
  if (r.width != width || r.height != height) {
    job.outputWidth = r.width;
    job.outputHeight = r.height;
  }
}

// The parameters for one input of width x height: the spacing from its size unless given.
inline PipelineParams paramsForPicture(const RunOptions& o, int width, int height) {
  PipelineParams p = o.params;
  if (o.dotsAcross > 0) p.spacing = spacingForDotsAcross(width, height, o.dotsAcross);
  else if (o.autoSpacing) p.spacing = spacingForPicture(width, height);
  return p;
}

// A command line of the main command's (no program name: a plan's conversion options, a
// segment's) parsed into `o` through `app`, which must outlive the returned bindings.
// Throws CLI::ParseError.
inline std::vector<BoundOption> parseRunOptions(CLI::App& app, RunOptions& o, std::vector<std::string> args) {
  std::vector<BoundOption> bound = addRunOptions(app, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  app.parse(args);
  finishRunOptions(app, o);
  return bound;
}

}  // namespace hedcut::app
