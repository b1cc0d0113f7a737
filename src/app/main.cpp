// hedcut: turns a photograph into a hedcut illustration (the paper's §3-§6.3 on the GPU).
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>
#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <future>
#include <iostream>
#include <signal.h>
#include <unistd.h>
#include <string>

#include "app/run_options.h"
#include "app/segments.h"
#include "app/subcommands.h"
#include "job/video_job.h"
#include "video/av.h"
#include "video/reader.h"
#include "gpu/context.h"
#include "gpu/gl.h"
#include "io/image_io.h"
#include "still/still_job.h"
#include "io/sequence_name.h"
#include "io/temp_name.h"
#include "pipeline/pipeline.h"

namespace {

// Set by the first SIGINT, SIGTERM or SIGHUP of a video run; the frame loop polls it
// between frames and ends with a playable file of the frames done. A second signal, or
// the first during a still, removes the temporary output and exits at once. A signal
// handler can only reach globals.
std::atomic<bool> gStop{false};
std::atomic<bool> gGraceful{false};
std::atomic<int> gSignals{0};
extern "C" void onSignal(int) {
  if (gSignals.fetch_add(1) == 0 && gGraceful.load()) {
    gStop.store(true);
    return;
  }
  hedcut::io::removeAllTemporaries();
  static const char msg[] = "hedcut: interrupted; the unfinished output removed\n";
  [[maybe_unused]] const ssize_t n = ::write(2, msg, sizeof msg - 1);
  ::_exit(130);
}

void installSignalHandlers() {
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
  // A file-size limit (ulimit -f) would kill the process with SIGXFSZ mid-write and
  // leave the temporary file; ignored, the write fails with EFBIG and is reported.
  std::signal(SIGXFSZ, SIG_IGN);
  // A reader of `-o -` that goes away (| head) gives EPIPE on the write, reported, instead
  // of a silent kill.
  std::signal(SIGPIPE, SIG_IGN);
}

// --loglevel: what reaches stderr.
enum class LogLevel { Quiet, Error, Warning, Info };
LogLevel gLog = LogLevel::Info;

int fail(const std::string& what, const std::string& why, int code = 1) {
  // One line: a library's text may run on (OpenCV's ends in a newline), and a message
  // without a file or option to name has no empty field.
  std::string line = why.substr(0, why.find('\n'));
  if (gLog >= LogLevel::Error) {
    if (what.empty()) std::fprintf(stderr, "hedcut: error: %s\n", line.c_str());
    else std::fprintf(stderr, "hedcut: error: %s: %s\n", what.c_str(), line.c_str());
  }
  return code;
}

void warnLine(const std::string& m) {
  if (gLog >= LogLevel::Warning) std::fprintf(stderr, "hedcut: warning: %s\n", m.c_str());
}

// Runs `body`, turning what it throws into the one error line: a file's error names the
// file, a GL error the GPU, anything else the input.
template <typename Body>
int guarded(const std::string& input, Body&& body) {
  try {
    return body();
  } catch (const hedcut::PathError& e) {
    return fail(e.path(), e.what());
  } catch (const hedcut::gpu::GlError& e) {
    return fail("GPU", e.what());
  } catch (const std::bad_alloc&) {
    return fail(input, "out of memory");
  } catch (const cv::Exception& e) {
    // OpenCV's own words without its file and line: what went wrong, in one line.
    return fail(input, e.err.empty() ? std::string(e.what()) : e.err);
  } catch (const std::exception& e) {
    return fail(input, e.what());
  }
}

// m:ss, or --:-- while unknown (the progress line's ETA).
std::string clockText(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const int t = static_cast<int>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d:%02d", t / 60, t % 60);
  return buf;
}

using hedcut::io::isVectorPath;
using hedcut::io::sequenceFrame;

}  // namespace

static int runCli(int argc, char** argv);

// hedcut run-segment: the ordinary conversion, on the command line the manifest gives.
static int runCommandLine(const std::vector<std::string>& args) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  return runCli(static_cast<int>(copy.size()), argv.data());
}

int main(int argc, char** argv) { return runCli(argc, argv); }

static int runCli(int argc, char** argv) {
  // OpenCV and libav log nothing: hedcut says what went wrong in its own one line.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  av_log_set_level(AV_LOG_QUIET);
  installSignalHandlers();

  hedcut::app::RunOptions o;
  auto& params = o.params;
  auto& vopt = o.video;
  std::vector<std::string>& inputs = o.inputs;
  const std::string input = "";  // the subcommands' error prefix
  std::string &output = o.output, &debugDir = o.debugDir, &logLevel = o.logLevel;
  const std::uint64_t& maxPixels = o.maxPixels;
  const bool &gpuInfo = o.gpuInfo, &timings = o.timings, &overwrite = o.overwrite, &noOverwrite = o.noOverwrite;

  CLI::App app{"hedcut: video clips and photographs to hedcut illustrations, after \"Structure grid for\n"
               "directional stippling\" (dots of fixed spacing and varying size along the feature flow, hatching\n"
               "for dark tone, feature lines on top). Runs on the GPU through headless EGL + OpenGL 4.5; video\n"
               "frames are warm-started from the previous frame's grid warped by optical flow.",
               "hedcut"};
  const std::vector<hedcut::app::BoundOption> bound = hedcut::app::addRunOptions(app, o);

  const auto metricsCommand = hedcut::app::addMetricsCommand(app);
  const auto diffCommand = hedcut::app::addDiffCommand(app);
  const auto planCommand = hedcut::app::addPlanCommand(app);
  const auto runSegmentCommand = hedcut::app::addRunSegmentCommand(app, runCommandLine);
  const auto joinCommand = hedcut::app::addJoinCommand(app);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hedcut: error: %s\n", hedcut::app::presetErrorText(e.what()).c_str());
    return 2;
  }
  gLog = logLevel == "quiet" ? LogLevel::Quiet : logLevel == "error" ? LogLevel::Error
         : logLevel == "warning" ? LogLevel::Warning : LogLevel::Info;
  if (vopt.quiet && gLog > LogLevel::Warning) gLog = LogLevel::Warning;
  vopt.quiet = gLog < LogLevel::Info;

  if (o.helpMarkdown) {
    std::fputs(hedcut::app::optionsMarkdown(bound).c_str(), stdout);
    return 0;
  }
  // The library's own check, in its terms, told by the option the table binds to the
  // field (the options' checks take the same ranges, so this is a backstop).
  // The option the table binds to a field the library names (validate()'s, a job's).
  auto optionNamed = [&](const std::string& field) -> std::string {
    for (const auto& b : bound)
      if (b.field && field == b.field) return b.option->get_name(false, false);
    return field;
  };
  for (const auto& e : hedcut::validate(params)) return fail(optionNamed(e.field), e.reason, 2);
  for (const auto& cmd : {metricsCommand, diffCommand, planCommand, runSegmentCommand, joinCommand})
    if (const int rc = guarded(input, cmd); rc >= 0) return rc;
  if (gpuInfo) return guarded(input, [&]() -> int {
      std::string why;
      auto ctx = hedcut::gpu::GpuContext::create(why);
      if (!ctx) return fail("GPU", why);
      const auto& i = ctx->info();
      std::printf("platform: %s\nvendor:   %s\nrenderer: %s\nversion:  %s\nmax texture: %d px\nwarm flow (auto): %s\n",
                  i.platform.c_str(), i.vendor.c_str(), i.renderer.c_str(), i.version.c_str(), i.maxTextureSize,
                  hedcut::job::resolvedWarmFlow("auto", i.renderer).c_str());
      return 0;
    });
  if (inputs.empty()) return fail("input", "missing (usage: hedcut INPUT... -o OUTPUT [options]; see --help)", 2);
  if (output.empty()) return fail("--output", "missing (usage: hedcut INPUT -o OUTPUT [options])", 2);

  // The jobs: one input to one output, or a batch (several inputs, or a folder of them)
  // into an output folder, each output named after its input.
  std::error_code ec;
  auto isStill = [](const std::string& in) { return in == "-" || hedcut::io::isStillImagePath(in); };
  std::vector<std::pair<std::string, std::string>> jobs;
  const bool batch = inputs.size() > 1 || std::filesystem::is_directory(inputs[0], ec);
  if (!batch) {
    jobs.emplace_back(inputs[0], output);
  } else {
    if (output == "-") return fail("--output", "a batch cannot go to stdout; give a folder", 2);
    if (!std::filesystem::is_directory(output, ec)) {
      if (output.back() != '/')
        return fail(output, std::string(inputs.size() > 1 ? "several inputs need" : "a folder of inputs needs") +
                                " an output folder (end it with / to create it)", 2);
      std::filesystem::create_directories(output, ec);
      if (ec) return fail(output, "cannot create folder: " + ec.message());
    }
    std::vector<std::string> files;
    for (const auto& in : inputs) {
      if (!std::filesystem::is_directory(in, ec)) {
        files.push_back(in);
        continue;
      }
      // A folder's stills and clips, sorted, not recursive. An entry the file system fails
      // on (a symbolic-link loop, a vanished file, no permission) is said and passed over:
      // the rest of the folder is still converted.
      std::vector<std::string> found;
      std::filesystem::directory_iterator it(in, ec), end;
      if (ec) warnLine(in + ": cannot read the folder: " + ec.message());
      for (; !ec && it != end; it.increment(ec)) {
        const std::string path = it->path().string();
        std::error_code entryEc;
        const bool regular = it->is_regular_file(entryEc);
        if (entryEc) {
          warnLine(path + ": passed over: " + entryEc.message());
          continue;
        }
        if (regular && (isStill(path) || hedcut::job::isVideoPath(path))) found.push_back(path);
      }
      if (ec) warnLine(in + ": the folder's listing stopped: " + ec.message());
      std::sort(found.begin(), found.end());
      if (found.empty()) warnLine(in + ": no stills or clips in this folder");
      files.insert(files.end(), found.begin(), found.end());
    }
    // Each output is named after its input's stem; inputs whose stems meet (a.png and
    // a.jpg) take their whole names instead (a.png.png, a.jpg.png), and any two that still
    // meet (the same name in two folders) stop the batch before it starts.
    auto named = [&](const std::string& in, bool whole) {
      const std::filesystem::path p(in);
      return (std::filesystem::path(output) /
              ((whole ? p.filename() : p.stem()).string() + (isStill(in) ? ".png" : ".mp4"))).string();
    };
    std::map<std::string, int> uses;
    for (const auto& in : files) ++uses[named(in, false)];
    std::map<std::string, std::string> taken;
    for (const auto& in : files) {
      const std::string out = named(in, uses[named(in, false)] > 1);
      if (const auto [it, fresh] = taken.emplace(out, in); !fresh)
        return fail(out, "both " + it->second + " and " + in + " would be written here; convert them apart", 2);
      jobs.emplace_back(in, out);
    }
    if (jobs.empty()) return fail(inputs[0], "no inputs to convert", 1);
  }

  // Options of the other kind of input are refused rather than silently ignored (in a
  // batch: when no input is of the kind they apply to).
  const bool anyVideo = std::any_of(jobs.begin(), jobs.end(), [&](const auto& j) { return !isStill(j.first); });
  const bool anyStill = std::any_of(jobs.begin(), jobs.end(), [&](const auto& j) { return isStill(j.first); });
  // What each option applies to is its row's (app/option_table.h).
  for (const auto& b : bound) {
    if (b.option->count() == 0) continue;
    const std::string name = b.option->get_name(false, false);
    if (b.applies == hedcut::app::kVideo && !anyVideo)
      return fail(name, "applies to video only, and " + (batch ? std::string("every input") : inputs[0]) + " is a still image", 2);
    if (b.applies == hedcut::app::kStill && !anyStill)
      return fail(name, "applies to stills only, and " + (batch ? std::string("every input") : inputs[0]) + " is a video", 2);
  }
  // The output size and the plotter's options, against the outputs they apply to.
  const bool anyVector = std::any_of(jobs.begin(), jobs.end(), [&](const auto& j) { return isVectorPath(j.second); });
  const bool sizeGiven = o.size.width > 0 || o.size.height > 0 || o.size.dpi > 0 || !o.size.printSize.empty();
  // The option an error about the output size names: the first of them given.
  auto sizeOption = [&]() -> std::string {
    return o.size.width > 0 ? "--width" : o.size.height > 0 ? "--height" : !o.size.printSize.empty() ? "--print-size" : "--dpi";
  };
  for (const auto& b : bound)
    if (b.applies == hedcut::app::kVector && b.option->count() > 0 && !anyVector)
      return fail(b.option->get_name(false, false), "applies to SVG and PDF output only", 2);
  if ((o.dotStyle == "spiral" || o.dotStyle == "hatch") && o.size.penWidth.empty())
    return fail("--dot-style", o.dotStyle + " draws dots with a pen: give its width (--pen-width)", 2);
  if (sizeGiven && anyVideo && std::any_of(jobs.begin(), jobs.end(), [&](const auto& j) {
        return !isStill(j.first) && !isVectorPath(j.second);
      }))
    return fail(sizeOption(), "applies to stills and to a clip's SVG or PDF frames; a clip's video is written at its own size", 2);
  if (sizeGiven && params.style == hedcut::Style::Mosaic)
    return fail("--style", "mosaic is drawn at the input's size only (no --width, --height or --print-size)", 2);
  // One line per bad size option, before any work (each input's own size is checked again
  // when it is read).
  try {
    if (sizeGiven || !o.size.penWidth.empty()) {
      const auto r = hedcut::still::resolveOutputSize(100, 100, o.size, anyVector);
      hedcut::still::penWidthInputPx(o.size, r, 100);
    }
  } catch (const hedcut::still::OutputSizeError& e) {
    return fail(optionNamed(e.field), e.what(), 2);
  }

  // The hedcut as shapes (still/still_job.h), and the pen-up travel its ordering saved.
  const hedcut::still::VectorOptions vectorOptions{
      o.dotStyle == "spiral"  ? hedcut::vector::DotStyle::Spiral
      : o.dotStyle == "hatch" ? hedcut::vector::DotStyle::Hatch
                              : hedcut::vector::DotStyle::Circle,
      o.plotOrder};
  auto reportTravel = [&](const std::vector<hedcut::vector::TravelReport>& travel, const hedcut::still::ResolvedSize& size,
                          int inW) {
    if (travel.empty() || gLog < LogLevel::Info) return;
    // In output pixels, and in centimetres on paper when a print size is given.
    auto length = [&](double inputPx) {
      char buf[64];
      if (size.widthMm > 0) std::snprintf(buf, sizeof buf, "%.1f cm", inputPx * size.widthMm / inW / 10.0);
      else std::snprintf(buf, sizeof buf, "%.0f px", inputPx * size.scale);
      return std::string(buf);
    };
    double before = 0, after = 0;
    for (const auto& t : travel) {
      std::fprintf(stderr, "  pen-up travel, %-8s %6zu shapes: %12s -> %s\n", t.group.c_str(), t.shapes,
                   length(t.before).c_str(), length(t.after).c_str());
      before += t.before;
      after += t.after;
    }
    std::fprintf(stderr, "  pen-up travel, in all:         %12s -> %s (%.1f %% less)\n", length(before).c_str(),
                 length(after).c_str(), before > 0 ? 100.0 * (1.0 - after / before) : 0.0);
  };

  if (batch && !debugDir.empty()) return fail("--debug-dir", "takes one still, not a batch", 2);

  // One GPU context for every job, made at the first that needs it.
  std::optional<hedcut::gpu::GpuContext> ctx;
  std::string gpuWhy;
  // Tried once: a still asks for it beside its decode and again before its work, and a
  // batch for every input; a context that could not be made is not tried again.
  bool gpuTried = false;
  auto gpu = [&]() -> bool {
    if (!ctx && !gpuTried) ctx = hedcut::gpu::GpuContext::create(gpuWhy);
    gpuTried = true;
    return ctx.has_value();
  };

  // The parameters for an input of this size: --dots-across sets its spacing.
  auto paramsFor = [&](int width, int height) {
    hedcut::PipelineParams p = params;
    if (o.dotsAcross > 0) p.spacing = hedcut::spacingForDotsAcross(width, height, o.dotsAcross);
    return p;
  };

  auto runVideo = [&](const std::string& in, const std::string& out) -> int {
    // Video: frames streamed through libav (video/), warm-started frame to frame.
    if (hedcut::io::isStillImagePath(out) || out == "-")
      return fail(out, "a video input needs a video output (.mp4, .mkv, or frames/%04d.png)", 2);
    // Vector frames: one file per frame, written on the GPU thread as each is drawn (the
    // image2 muxer would write PNG data under any name).
    const bool vectorFrames = isVectorPath(out);
    if (vectorFrames && !hedcut::io::isSequencePattern(out))
      return fail(out, "a clip's SVG or PDF frames need a numbered name, such as frames/%04d.svg", 2);
    if (vectorFrames && params.style == hedcut::Style::Mosaic)
      return fail(out, "SVG and PDF output draw the hedcut style only, not --style mosaic", 2);
    if (vectorFrames) {
      const std::filesystem::path dir = std::filesystem::path(out).parent_path();
      if (!dir.empty() && !std::filesystem::is_directory(dir, ec)) return fail(dir.string(), "no such folder for the frames", 1);
    }
    // Graceful while this clip runs, whatever way it ends: a clip that fails must not leave
    // the next input's first signal swallowed.
    struct Graceful {
      Graceful() { gGraceful.store(true); }
      ~Graceful() { gGraceful.store(false); }
    } graceful;
    hedcut::job::VideoJobOptions job = vopt;
    job.input = in;
    job.output = vectorFrames ? std::string() : out;
    job.timings = timings;
    job.maxPixels = maxPixels;
    // Bad input is told before any GPU work. A pipe or FIFO whose writer stalls is waited
    // on only until a signal asks to stop (video/reader.h).
    std::optional<hedcut::video::VideoReader> opened;
    try {
      opened.emplace(in, 0.0, &gStop);
    } catch (const hedcut::video::VideoError&) {
      if (!gStop.load()) throw;
      if (gLog >= LogLevel::Error)
        std::fprintf(stderr, "hedcut: interrupted before the first frame; %s left as it was\n", out.c_str());
      return 130;
    }
    hedcut::video::VideoReader& reader = *opened;
    if (!reader.info().hdr.empty() && !vopt.quiet)
      std::fprintf(stderr, "hedcut: %s: HDR (%s): mapped to SDR BT.709 as it is read, and written as SDR\n", in.c_str(),
                   reader.info().hdr.c_str());
    if (const AVRational sar = reader.info().sampleAspect; sar.num != sar.den && !vopt.quiet)
      std::fprintf(stderr, "hedcut: %s: its pixels are %d:%d, not square: drawn at the display size, %d x %d\n",
                   in.c_str(), sar.num, sar.den, reader.info().width, reader.info().height);
    hedcut::job::checkVideoJob(job, reader.info());
    if (!gpu()) return fail("GPU", gpuWhy);
    job.maxTextureSize = ctx->info().maxTextureSize;
    // The progress line: a client of the job's callback, redrawn four times a second on a
    // terminal, a line every five seconds into a log, or (--progress frames) a line for
    // every frame, which a program (or a test) can follow.
    const bool perFrame = o.progress == "frames";
    const bool tty = !perFrame && ::isatty(2);
    double lastReport = -1e9;
    hedcut::job::VideoJobCallbacks cb;
    cb.warn = warnLine;
    if (!job.quiet)
      cb.progress = [&](const hedcut::job::VideoJobProgress& p) {
        if (!perFrame && p.elapsedSeconds - lastReport < (tty ? 0.25 : 5.0)) return;
        lastReport = p.elapsedSeconds;
        const double fps = static_cast<double>(p.done) / std::max(p.elapsedSeconds, 1e-9);
        const double eta = p.total > 0 ? static_cast<double>(p.total - p.done) / fps : NAN;
        std::fprintf(stderr, "%sframe %lld/%s  %.2f fps  ETA %s%s", tty ? "\r" : "", static_cast<long long>(p.done),
                     p.total > 0 ? std::to_string(p.total).c_str() : "?", fps, clockText(eta).c_str(),
                     tty ? "   " : "\n");
        if (perFrame) std::fflush(stderr);
      };
    const hedcut::PipelineParams clipParams = paramsFor(reader.info().width, reader.info().height);
    std::function<void(const hedcut::Pipeline&, const hedcut::job::VideoJobProgress&)> onFrame;
    if (vectorFrames)
      onFrame = [&](const hedcut::Pipeline& pl, const hedcut::job::VideoJobProgress& p) {
        const int inW = reader.info().width;
        const auto travel = hedcut::still::writeVector(pl, clipParams, sequenceFrame(out, static_cast<long long>(p.done)),
                                                       inW, reader.info().height, o.size, vectorOptions);
        if (p.done == 1)
          reportTravel(travel, hedcut::still::resolveOutputSize(inW, reader.info().height, o.size, true), inW);
      };
    const auto r = hedcut::job::runVideoJob(job, clipParams, reader, gStop, cb, onFrame);
    if (!job.quiet && tty && lastReport > -1e9) std::fprintf(stderr, "\r%60s\r", "");
    if (r.corruptPackets > 0)
      warnLine(in + ": " + std::to_string(r.corruptPackets) + " corrupt packet(s) or lost frame(s) skipped");
    if (r.truncated) warnLine(in + ": the file ends early (truncated?); wrote the frames that decoded");
    // A rerun into a sequence with fewer frames: the earlier run's later frames are not
    // this run's, and are named rather than left unsaid (or removed: they may be wanted).
    if (hedcut::io::isSequencePattern(out)) {
      const auto frames = hedcut::io::existingFrames(out);
      const auto later = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f.first > r.framesWritten; });
      if (later != frames.end())
        warnLine(later->second + ": " + std::to_string(frames.end() - later) + " frame file(s) from frame " +
                 std::to_string(later->first) + " on are not this run's (it wrote " + std::to_string(r.framesWritten) +
                 "); remove them if they belong to an earlier one");
    }
    if (r.interrupted && r.framesWritten == 0) {
      if (gLog >= LogLevel::Error)
        std::fprintf(stderr, "hedcut: interrupted before the first frame; %s left as it was\n", out.c_str());
      return 130;
    }
    if (!job.quiet)
      std::fprintf(stderr, "hedcut: %lld frames in %.1f s (%.2f fps)%s\n", static_cast<long long>(r.framesWritten),
                   r.seconds, r.seconds > 0 ? static_cast<double>(r.framesWritten) / r.seconds : 0.0,
                   job.cold ? ", cold"
                            : (", " + std::to_string(r.sceneCuts) + " scene cut(s)" +
                               (r.warmFlow.empty() ? std::string() : ", flow " + r.warmFlow))
                                  .c_str());
    for (size_t i = 0; i < r.meanMs.size(); ++i) {
      const double cpu = i < r.meanCpuMs.size() ? r.meanCpuMs[i].second : 0.0;
      if (cpu > 0.0)
        std::fprintf(stderr, "  %-16s %8.2f ms/frame  (CPU %7.2f ms)\n", r.meanMs[i].first.c_str(), r.meanMs[i].second,
                     cpu);
      else std::fprintf(stderr, "  %-16s %8.2f ms/frame\n", r.meanMs[i].first.c_str(), r.meanMs[i].second);
    }
    if (!r.threadCpuMs.empty()) {
      double total = 0.0;
      for (const auto& [name, ms] : r.threadCpuMs) total += ms;
      std::fprintf(stderr, "  CPU by thread, ms/frame over %.1f ms of wall time a frame:", r.measuredWallMs);
      for (const auto& [name, ms] : r.threadCpuMs)
        std::fprintf(stderr, " %s %.1f (%.0f %%),", name.c_str(), ms, total > 0 ? 100.0 * ms / total : 0.0);
      std::fprintf(stderr, " total %.1f (%.2f cores busy)\n", total, r.measuredWallMs > 0 ? total / r.measuredWallMs : 0.0);
    }
    if (r.warmFrames > 0)
      std::fprintf(stderr,
                   "  refined %.1f %% of the grid's blocks on %lld warm frames (the rest kept as warped); the match ran "
                   "on %.1f %%, the row averages on %.1f %%\n",
                   100.0 * r.refinedShare, static_cast<long long>(r.warmFrames), 100.0 * r.matchedShare,
                   100.0 * r.rowShare);
    if (r.warmFrames > 0 && o.params.carryTolerance > 0.0f)
      std::fprintf(stderr,
                   "  the tone changed in %.1f %% of the 16 x 16 blocks; the line passes computed %.1f %% and carried "
                   "the rest; %lld frames kept the MBA lattice, %lld computed every block (the gradient's maximum "
                   "moved), %lld were kept whole (nothing changed or moved)\n",
                   100.0 * r.carryChangedShare, 100.0 * r.carryComputedShare, static_cast<long long>(r.latticeKeptFrames),
                   static_cast<long long>(r.carryRefusedFrames), static_cast<long long>(r.keptFrames));
    if (r.interrupted) {
      if (gLog >= LogLevel::Error)
        std::fprintf(stderr, "hedcut: interrupted: wrote %lld of %s frames to %s\n", static_cast<long long>(r.framesWritten),
                     r.framesExpected > 0 ? std::to_string(r.framesExpected).c_str() : "?", out.c_str());
      return 130;
    }
    return 0;
  };

  // A batch keeps one heap room for all its stills (still/heap_room.h): the pages the first
  // still's textures faulted in stay, and the next still's textures reuse them.
  std::optional<hedcut::still::HeapRoom> batchRoom;
  auto runStill = [&](const std::string& in, const std::string& out) -> int {
    // "-": the still comes on stdin, kept in a temporary file for the header checks.
    hedcut::io::TempFile stdinCopy;
    std::string path = in;
    if (in == "-") {
      std::error_code tmpEc;
      const std::filesystem::path tmpDir = std::filesystem::temp_directory_path(tmpEc);
      if (tmpEc) {
        const char* env = std::getenv("TMPDIR");
        return fail("TMPDIR", std::string(env ? env : "") + ": not a folder hedcut can buffer stdin in (" +
                                  tmpEc.message() + ")");
      }
      stdinCopy = hedcut::io::TempFile((tmpDir / "hedcut-stdin.img").string());
      path = stdinCopy.path();
      FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) return fail("stdin", std::string("cannot buffer: ") + std::strerror(errno));
      char buf[65536];
      size_t n = 0, total = 0;
      while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0 && total <= maxPixels * 16) {
        total += n;
        if (std::fwrite(buf, 1, n, f) != n) break;
      }
      if (std::fclose(f) != 0) return fail("stdin", "cannot buffer the input");
    }
    // The decode runs beside the GPU context's creation, which the first still waits
    // for anyway (the driver's loading); a GPU failure is reported after the input's own
    // errors, as without the overlap.
    auto decoding = std::async(std::launch::async, [&] {
      return hedcut::io::loadImage(path, maxPixels, [&](const std::string& m) {
        warnLine(in == "-" ? "stdin" + m.substr(path.size()) : m);
      });
    });
    gpu();
    cv::Mat bgr;
    try {
      bgr = decoding.get();
    } catch (const hedcut::PathError& e) {
      // The buffer is hedcut's own file: the input the user gave is "-".
      if (in == "-" && e.path() == path) throw hedcut::PathError("-", e.what());
      throw;
    }
    if (out != "-") hedcut::io::checkWritable(out);  // before the work, so a typo costs nothing
    if (!gpu()) return fail("GPU", gpuWhy);
    hedcut::still::StillJobOptions job;
    job.input = in;
    job.output = out;
    job.size = o.size;
    job.vector = vectorOptions;
    job.tile = o.tile;
    job.gpuMemoryMiB = o.gpuMemoryMiB;
    job.maxPixels = maxPixels;
    job.debugDir = debugDir;
    job.timings = timings;
    // A progress line once a still takes more than a second (a large scan), on a terminal.
    bool progressShown = false;
    hedcut::still::StillJobCallbacks cb;
    if (gLog >= LogLevel::Info && ::isatty(2))
      cb.progress = [&](const hedcut::still::StillJobProgress& p) {
        if (p.elapsedSeconds < 1.0) return;
        progressShown = true;
        if (p.tiles > 1)
          std::fprintf(stderr, "\rhedcut: %s: tile %d of %d (%s) %-12s %5.1f s", in.c_str(), p.tile, p.tiles,
                       p.drawing ? "drawing" : "features", p.pass.c_str(), p.elapsedSeconds);
        else if (p.tiles == 0)
          std::fprintf(stderr, "\rhedcut: %s: %-12s %5.1f s", in.c_str(), p.pass.c_str(), p.elapsedSeconds);
      };
    hedcut::still::StillJobResult r;
    try {
      r = hedcut::still::convertStill(job, paramsFor(bgr.cols, bgr.rows), bgr, *ctx, batch ? &batchRoom : nullptr, cb);
    } catch (const hedcut::still::StillJobError& e) {
      if (progressShown) std::fprintf(stderr, "\r%*s\r", static_cast<int>(in.size()) + 64, "");
      // The output size as a whole is told by the first of its options given, the input
      // and output by their files.
      const std::string name = e.field == "size"     ? sizeOption()
                               : e.field == "output" ? out
                               : e.field == "input"  ? in
                                                     : optionNamed(e.field);
      return fail(name, e.what(), e.usage ? 2 : 1);
    }
    if (progressShown) std::fprintf(stderr, "\r%*s\r", static_cast<int>(in.size()) + 64, "");
    reportTravel(r.travel, r.size, bgr.cols);
    if (timings) {
      double total = 0.0;
      for (const auto& t : r.passTimes) {
        std::fprintf(stderr, "  %-10s %8.2f ms\n", t.name.c_str(), t.wallMs);
        total += t.wallMs;
      }
      std::fprintf(stderr, "  %-10s %8.2f ms  (%d x %d, %s)\n", "total", total, bgr.cols, bgr.rows,
                   ctx->info().renderer.c_str());
    }
    return 0;
  };

  int failed = 0, last = 0;
  for (const auto& [in, out] : jobs) {
    if (batch && gLog >= LogLevel::Info) std::fprintf(stderr, "hedcut: %s -> %s\n", in.c_str(), out.c_str());
    last = guarded(in, [&]() -> int {
      // Nothing lost: never the input, never an existing file without -y, never two runs
      // writing one output at once, and a killed run's temporary of this output cleared
      // once its process is gone.
      std::optional<hedcut::io::OutputLock> lock;
      if (out != "-") {
        lock.emplace(out);
        if (lock->contended())
          return fail(out, "another hedcut run is writing it" +
                               (lock->holder().empty() ? std::string() : " (pid " + lock->holder() + ")") +
                               "; wait for it, or choose another output");
        const bool sequenceOut = hedcut::io::isSequencePattern(out);
        const std::string firstOut = sequenceOut ? sequenceFrame(out, 1) : out;
        if (out == in || hedcut::io::sameFile(in, firstOut)) return fail(out, "is the input; choose another output name", 2);
        // A sequence would replace every frame file already under its pattern, not only
        // the first: -n and the default keep them all.
        std::string existing = std::filesystem::exists(firstOut, ec) ? firstOut : std::string();
        if (sequenceOut && existing.empty())
          if (const auto frames = hedcut::io::existingFrames(out); !frames.empty()) existing = frames.front().second;
        if (!existing.empty() && !overwrite)
          return fail(existing, noOverwrite ? "exists, and -n never replaces it" : "exists (-y replaces it)");
        if (!sequenceOut) hedcut::io::removeStaleTemporaries(out);
        // A segment's head and tail files (run-segment's) have temporaries of their own.
        for (const std::string* side : {&vopt.segmentHeadPath, &vopt.segmentTailPath})
          if (!side->empty()) hedcut::io::removeStaleTemporaries(*side);
      }
      return isStill(in) ? runStill(in, out) : runVideo(in, out);
    });
    // Interrupted: the batch stops too, even when the clip in hand ended some other way.
    if (last == 130 || gStop.load()) return 130;
    if (last != 0) ++failed;
  }
  if (!batch) return last;
  if (failed > 0) {
    if (gLog >= LogLevel::Error)
      std::fprintf(stderr, "hedcut: error: %d of %zu inputs failed\n", failed, jobs.size());
    return 1;
  }
  if (gLog >= LogLevel::Info) std::fprintf(stderr, "hedcut: %zu inputs converted\n", jobs.size());
  return 0;
}
