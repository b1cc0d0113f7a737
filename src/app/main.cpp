// hedcut: video clips and photographs to hedcut illustrations. The program parses its
// options (one table, app/run_options.h), dispatches to a subcommand or to the jobs
// (app/convert.h), and reports in one line what went wrong.
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/console.h"
#include "app/convert.h"
#include "app/manual.h"
#include "app/run_options.h"
#include "app/segments.h"
#include "app/subcommands.h"
#include "gpu/context.h"
#include "job/video_job.h"
#include "video/av.h"

namespace {

// --gpu-info: what the context is, and which flow `--warm-flow auto` takes on it.
int printGpuInfo() {
  std::string why;
  auto ctx = hedcut::gpu::GpuContext::create(why);
  if (!ctx) return hedcut::app::fail("GPU", why);
  const auto& i = ctx->info();
  std::printf("platform: %s\nvendor:   %s\nrenderer: %s\nversion:  %s\nmax texture: %d px\nwarm flow (auto): %s\n",
              i.platform.c_str(), i.vendor.c_str(), i.renderer.c_str(), i.version.c_str(), i.maxTextureSize,
              hedcut::job::resolvedWarmFlow("auto", i.renderer).c_str());
  return 0;
}

// The manual page's text besides the options (app/manual.h makes the rest from the table).
hedcut::app::ManPage manualPage() {
  using hedcut::app::ManSection;
  std::string presets;
  for (const std::string& n : hedcut::app::namedPresets()) presets += (presets.empty() ? "" : ", ") + n;
  return {"hedcut",
          "video clips and photographs to hedcut illustrations",
          std::string("hedcut ") + HEDCUT_VERSION,
          {"INPUT... -o OUTPUT [OPTIONS]", "COMMAND [OPTIONS] ARGUMENTS (COMMANDS below)"},
          {ManSection{"EXAMPLES",
                      "A portrait, as a picture and as a vector drawing for an A4 sheet:\n\n"
                      "  hedcut portrait.jpg -o portrait.png\n"
                      "  hedcut portrait.jpg -o portrait.pdf --print-size A4\n\n"
                      "A clip in the newspaper look; its first five seconds as numbered frames:\n\n"
                      "  hedcut clip.mp4 -o clip-hedcut.mp4 --preset newspaper\n"
                      "  hedcut clip.mp4 -o frames/%04d.png --duration 5\n\n"
                      "A folder of photographs into another folder, each named after its input:\n\n"
                      "  hedcut photos/ -o hedcuts/\n\n"
                      "A long clip cut into segments for a Slurm cluster, then joined:\n\n"
                      "  hedcut plan film.mp4 --segments 64 -o film.seg -- --spacing 5\n"
                      "  sbatch film.seg/hedcut.sbatch\n"
                      "  hedcut join film.seg/manifest.json -o film-hedcut.mp4"},
           ManSection{"EXIT STATUS",
                      "Every error is one line on standard error, naming the file or option and the reason.\n\n"
                      "0\tsuccess\n"
                      "1\ta file or a run failed\n"
                      "2\ta usage error: an option out of range, a missing argument\n"
                      "130\tinterrupted (SIGINT, SIGTERM or SIGHUP); a video output keeps the frames done"},
           ManSection{"ENVIRONMENT",
                      "HEDCUT_PRESET_DIR\ta folder searched first for a named look (--preset NAME)\n"
                      "TMPDIR\twhere a still read from standard input is buffered\n"
                      "HEDCUT_AVFORMAT_LIBRARY\tthe libavformat to load at a video's first use, instead of the one "
                      "hedcut was built against"},
           ManSection{"FILES",
                      "PREFIX/share/hedcut/presets/NAME.json\tthe named looks --preset takes: " + presets +
                          "; --save-preset of hedcut-preview writes a file of the same form"},
           ManSection{"SEE ALSO",
                      "hedcut-preview(1), hedcut-quality(1). The method, the video pipeline, the errors, the "
                      "benchmarks and the Python module are described in docs/ of the source tree."}}};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hedcut::app;
  // OpenCV and libav log nothing: hedcut says what went wrong in its own one line.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  av_log_set_level(AV_LOG_QUIET);
  installSignalHandlers();

  RunOptions o;
  CLI::App app{"hedcut: video clips and photographs to hedcut illustrations, after \"Structure grid for\n"
               "directional stippling\" (dots of fixed spacing and varying size along the feature flow, hatching\n"
               "for dark tone, feature lines on top). Runs on the GPU through headless EGL + OpenGL 4.5; video\n"
               "frames are warm-started from the previous frame's grid warped by optical flow.",
               "hedcut"};
  app.footer("The manual page (man hedcut, once installed) has these options, the subcommands' own, examples, the exit "
             "status and the files.");
  const std::vector<BoundOption> bound = addRunOptions(app, o);
  const std::vector<std::function<int()>> commands{addMetricsCommand(app), addDiffCommand(app), addPlanCommand(app),
                                                   addRunSegmentCommand(app), addJoinCommand(app)};
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
    finishRunOptions(app, o);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string unknown = unknownOptionText(app, e);
    std::fprintf(stderr, "hedcut: error: %s\n", unknown.empty() ? presetErrorText(e.what()).c_str() : unknown.c_str());
    return 2;
  }
  applyLogLevel(o);
  if (o.helpMarkdown) {
    std::fputs(optionsMarkdown(bound).c_str(), stdout);
    return 0;
  }
  if (const int rc = printManual(app, o.helpMan, o.bashCompletion, manualPage(), {{"preset", namedPresets()}}); rc >= 0)
    return rc;
  if (const int rc = checkParams(bound, o.params); rc != 0) return rc;
  // The subcommands' errors have no input of the main command's to name.
  for (const auto& command : commands)
    if (const int rc = guarded("", command); rc >= 0) return rc;
  if (o.gpuInfo) return guarded("", printGpuInfo);
  if (o.inputs.empty()) return fail("input", "missing (usage: hedcut INPUT... -o OUTPUT [options]; see --help)", 2);
  // A mistyped subcommand ("hedcut metric a b") reads as inputs: named as such when the
  // first is no file and near a subcommand's name.
  if (std::error_code ec; !std::filesystem::exists(o.inputs.front(), ec)) {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
    if (const std::string near = nearestName(o.inputs.front(), names); !near.empty())
      return fail(o.inputs.front(), "no such file or subcommand (did you mean the subcommand " + near + "?)", 2);
  }
  if (o.output.empty()) return fail("--output", "missing (usage: hedcut INPUT -o OUTPUT [options])", 2);
  return runJobs(o, bound);
}
