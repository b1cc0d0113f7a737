#pragma once
// The main command's options (everything but the subcommands), bound to RunOptions: one
// place for them, so that the option fuzzer (fuzz/fuzz_options.cpp) parses exactly what
// the program does.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "app/options.h"
#include "app/output_size.h"
#include "app/preset.h"
#include "job/video_job.h"
#include "core/params.h"

namespace hedcut::app {

// libx264's presets, fastest first (--x264-preset, and hedcut plan's).
inline const std::vector<std::string> kX264Presets{"ultrafast", "superfast", "veryfast", "faster", "fast",
                                                   "medium",    "slow",      "slower",   "veryslow", "placebo"};

struct RunOptions {
  PipelineParams params;
  std::vector<std::string> inputs;
  std::string output, debugDir, logLevel = "info", progress = "auto";
  std::uint64_t maxPixels = 40'000'000;
  int tile = 0;                 // stills: > 0 draws in tiles with cores this wide (pipeline/tiled.h)
  double gpuMemoryMiB = 4096;  // stills: a larger one is drawn in tiles (kDefaultStillBudgetBytes)
  int dotsAcross = 0;  // > 0: the spacing from each input's size (spacingForDotsAcross)
  bool gpuInfo = false, timings = false, overwrite = false, noOverwrite = false;
  job::VideoJobOptions video;
  OutputSizeOptions size;
  bool plotOrder = false;
  std::string dotStyle = "circle";
};

inline void addRunOptions(CLI::App& app, RunOptions& o) {
  app.set_version_flag("--version", std::string("hedcut ") + HEDCUT_VERSION);
  app.add_option("input", o.inputs,
                 "input image (PNG, JPEG, BMP, TIFF, WebP, PNM; - for stdin) or video (anything libav reads; image "
                 "sequences as frames/%04d.png); several, or a folder, convert into the -o folder");
  app.add_option("-o,--output", o.output,
                 "output: .png/.jpg/.jpeg for an image, .svg or .pdf for its vector shapes (- for PNG on stdout); .mp4, .mkv, "
                 "frames/%04d.png, or frames/%04d.svg or .pdf (vector frames) for a video; a folder (ending in / to "
                 "create it) for several inputs, each named after its input");
  auto* yes = app.add_flag("-y,--overwrite", o.overwrite,
                           "replace an existing output. Without it an existing output is kept and hedcut exits 1: it "
                           "cannot ask (it runs in scripts), and a rerun must not replace earlier work by accident");
  app.add_flag("-n,--no-overwrite", o.noOverwrite, "never replace an existing output (the default, made explicit)")
      ->excludes(yes);
  addPipelineOptions(app, o.params);
  app.add_option("--dots-across", o.dotsAcross,
                 "choose the spacing d for each input so that its shorter side is N dots across (d = side / N, "
                 "2 to 64 px): a thumbnail and a large scan both come out as hedcuts; excludes -d")
      ->check(CLI::Range(2, 100000))
      ->excludes(app.get_option("--spacing"));
  addPresetOption(app);
  app.add_option("--debug-dir", o.debugDir, "stills: write every intermediate stage as a PNG into this folder");
  app.add_option("--max-pixels", o.maxPixels, "refuse a still, or a video's frames, with more pixels than this (checked "
                                            "from the file's header, before decoding)")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 32))->capture_default_str();
  app.add_option("--gpu-tile", o.tile,
                 "stills: draw on the GPU in overlapping tiles of N x N px (plus margins each side) instead of all at once, "
                 "with no seam; 0: only when the still is over the GPU's texture limit or --gpu-memory")
      ->check(CLI::Range(16, 1 << 20))->capture_default_str();
  app.add_option("--gpu-memory", o.gpuMemoryMiB,
                 "stills: the GPU memory in MiB a still may take (about 100 bytes a pixel); a larger still is drawn "
                 "in tiles")
      ->check(finite())->check(CLI::Range(64.0, 1048576.0))->capture_default_str();
  app.add_flag("--timings", o.timings,
               "print each pass's time to stderr (per frame on average for video, with its CPU time and every "
               "thread's CPU by what it does)");
  app.add_option("--loglevel", o.logLevel, "what reaches stderr: quiet (nothing), error, warning (no progress), info")
      ->check(CLI::IsMember({"quiet", "error", "warning", "info"}))->capture_default_str();
  app.add_option("--warm-iterations", o.params.warmIterations, "video: stripe iterations from the warped previous grid")
      ->check(CLI::Range(0, 100))->capture_default_str();
  app.add_option("--field-blend", o.params.fieldBlend, "video: weight of the warped previous field tensors (0 = none)")
      ->check(finite())->check(CLI::Range(0.0f, 1.0f))->capture_default_str();
  app.add_option("--etf-blend", o.params.etfBlend,
                 "video: weight of the warped previous edge tangent flow in each frame's start (0 = none)")
      ->check(finite())->check(CLI::Range(0.0f, 1.0f))->capture_default_str();
  app.add_option("--field-turn", o.params.fieldTurnReach,
                 "video: turn the warped previous field by the flow's local rotation, measured over this many px "
                 "(0 = off): a turning picture's field then turns with it, so that the heavy --field-blend does "
                 "not make it lag")
      ->check(CLI::Range(0, 64))->capture_default_str();
  app.add_option("--refine-threshold", o.params.refineThreshold,
                 "video: re-synthesise a 4 x 4 block of the warped grid only where its phase-gradient error rose by "
                 "more than this (phase per pixel, block mean) since it was last synthesised, or its flow is not "
                 "valid; the rest is kept as warped; 0 = everywhere")
      ->check(finite())->check(CLI::Range(0.0f, 10.0f))->capture_default_str();
  app.add_option("--refine-rise-weight", o.params.refineRiseWeight,
                 "video: weight of the match per stripe iteration on blocks re-synthesised because their error rose "
                 "(flow valid): below 1 they ease back into a good grid over a few frames instead of popping; "
                 "disocclusions take the full match")
      ->check(finite())->check(CLI::Range(0.0f, 1.0f))->capture_default_str();
  app.add_option("--edge-reach", o.params.edgeReach,
                 "video: content entering at the frame's edge, up to this many spacings d a frame, takes the "
                 "previous grid continued past the edge, eased in by a damped refinement, instead of a new "
                 "synthesis (0 = a new synthesis)")
      ->check(finite())->check(CLI::Range(0.0f, 4.0f))->capture_default_str();
  app.add_option("--refresh-period", o.params.refreshPeriod,
                 "video: each block of the kept grid is synthesised again once in this many frames (0 = never)")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  app.add_option("--carry-tolerance", o.params.carryTolerance,
                 "video: compute the edge tangent flow, line map and feature map of a warm frame again only near the "
                 "16 x 16 blocks where the tone changed by more than this many grey levels (of 255) since they were "
                 "last computed, and the rest keep their results; a frame where no block changed and nothing moved "
                 "keeps the last picture whole (0 = every block, every frame)")
      ->check(finite())->check(CLI::Range(0.0f, 64.0f))->capture_default_str();
  app.add_option("--warm-flow", o.video.warmFlow,
                 "video: the warm start's optical flow between the input frames: DIS at its medium preset with "
                 "patches searched down to full resolution (medium-full), the preset as it is (medium: down to "
                 "half resolution, then upsampled), fast, or fast on frames halved from 640 px wide (fast-half); gpu: "
                 "our own DIS in compute shaders with the medium-full settings, computed on the GPU and free of the "
                 "CPU; auto: gpu on a real GPU, medium on a software renderer such as llvmpipe (where the GPU's "
                 "flow runs on the CPU, and slower)")
      ->check(CLI::IsMember(hedcut::job::kWarmFlows))->capture_default_str();
  app.add_option("--warm-mask", o.video.warmMask,
                 "video: where the warm start trusts its flow: inverse (the backward flow checked against its own "
                 "inverse, which fails at disocclusions, folds and motion boundaries) or flows (against a second flow "
                 "computed the other way: the same coherence for twice the flow's time)")
      ->check(CLI::IsMember(hedcut::job::kWarmMasks))->capture_default_str();
  app.add_flag("--cold", o.video.cold, "video: process every frame independently (no warm start)");
  app.add_option("--frames", o.video.maxFrames, "video: stop after N frames")->check(CLI::Range(int64_t{1}, int64_t{1} << 40));
  app.add_option("--start", o.video.startSeconds, "video: begin at this time, seconds")
      ->check(finite())->check(CLI::Range(0.0, 1e9));
  app.add_option("--warmup", o.video.warmupFrames, "video: frames before --start stylised to prime the grid, not written")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  app.add_option("--crf", o.video.crf, "video: libx264 quality (0 best .. 51 worst)")->check(CLI::Range(0, 51))
      ->capture_default_str();
  app.add_option("--x264-preset", o.video.preset, "video: libx264 preset (speed against size)")
      ->check(CLI::IsMember(kX264Presets))
      ->capture_default_str();
  app.add_flag("--no-audio", o.video.noAudio, "video: write the video stream alone (no audio copied from the input)");
  app.add_flag("--joinable", o.video.joinable,
               "video: H.264 without B-frames, so that parts made apart join by stream copy (what hedcut run-segment "
               "writes)");
  // hedcut run-segment's: a segment's first and last frames into files of their own, for
  // the join's cross-fades (docs/segments.md). Not in --help: run-segment sets them.
  app.add_option("--segment-head", o.video.segmentHeadFrames)->check(CLI::Range(0, 100000))->group("");
  app.add_option("--segment-tail", o.video.segmentTailFrames)->check(CLI::Range(0, 100000))->group("");
  app.add_option("--segment-head-file", o.video.segmentHeadPath)->group("");
  app.add_option("--segment-tail-file", o.video.segmentTailPath)->group("");
  app.add_flag("--quiet", o.video.quiet, "no progress display (--loglevel warning)");
  app.add_option("--progress", o.progress,
                 "video: the progress display: auto (a line redrawn on a terminal, a line every 5 s into a file or "
                 "pipe), frames (a line \"frame N/M\" for every frame written, for a program reading stderr)")
      ->check(CLI::IsMember({"auto", "frames"}))->capture_default_str();
  app.add_flag("--gpu-info", o.gpuInfo, "print the GPU platform, vendor and renderer, then exit");
  app.add_option("--width", o.size.width,
                 "output width in pixels (the input's aspect kept): a larger raster is drawn at that size from the "
                 "grid, not enlarged; an SVG or PDF takes it as its page size")
      ->check(CLI::Range(1, 65536));
  app.add_option("--height", o.size.height, "output height in pixels (with --width: the largest size inside both)")
      ->check(CLI::Range(1, 65536));
  app.add_option("--print-size", o.size.printSize,
                 "the printed size, such as 10cm, 4in or 150x100mm (the largest inside both): an SVG's or PDF's page, "
                 "and with --dpi (300 if not given) a raster's pixels");
  app.add_option("--dpi", o.size.dpi, "pixels per inch of a raster printed at --print-size")
      ->check(finite())->check(CLI::Range(1.0, 10000.0));
  app.add_flag("--plot-order", o.plotOrder,
               "SVG/PDF: order each group's shapes for a pen plotter (nearest neighbour, then 2-opt) and print the "
               "pen-up travel before and after");
  app.add_option("--dot-style", o.dotStyle,
                 "SVG/PDF: how a dot is drawn: circle (filled; with --pen-width, rings a pen width apart), spiral or "
                 "hatch (one pen stroke each; need --pen-width)")
      ->check(CLI::IsMember({"circle", "spiral", "hatch"}))->capture_default_str();
  app.add_option("--pen-width", o.size.penWidth,
                 "SVG/PDF: the plotter pen's width, in output pixels (2) or with a unit and --print-size (0.3mm): dots "
                 "are drawn as strokes of this pen (--dot-style), hatching as strokes of it side by side");

}

}  // namespace hedcut::app
