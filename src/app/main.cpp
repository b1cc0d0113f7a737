// hedcut: turns a photograph into a hedcut illustration (the paper's §3-§6.3 on the GPU).
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <atomic>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <signal.h>
#include <unistd.h>
#include <string>

#include "app/run_options.h"
#include "app/subcommands.h"
#include "app/video_job.h"
#include "video/av.h"
#include "video/reader.h"
#include "gpu/context.h"
#include "gpu/gl.h"
#include "io/image_io.h"
#include "io/temp_name.h"
#include "pipeline/debug_views.h"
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
}

// --loglevel: what reaches stderr.
enum class LogLevel { Quiet, Error, Warning, Info };
LogLevel gLog = LogLevel::Info;

int fail(const std::string& what, const std::string& why, int code = 1) {
  if (gLog >= LogLevel::Error) std::fprintf(stderr, "hedcut: error: %s: %s\n", what.c_str(), why.c_str());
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
  } catch (const std::exception& e) {
    return fail(input, e.what());
  }
}

// The first file an image-sequence pattern (frames/%04d.png) names, frame 1.
std::string firstOfSequence(const std::string& pattern) {
  const size_t pct = pattern.find('%');
  size_t end = pct + 1;
  while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end]))) ++end;
  if (pct == std::string::npos || end >= pattern.size() || pattern[end] != 'd') return pattern;
  const std::string width = pattern.substr(pct + 1, end - pct - 1);
  std::string number = "1";
  const size_t w = width.empty() ? 0 : static_cast<size_t>(std::stoul(width));
  if (number.size() < w) number.insert(0, w - number.size(), '0');
  return pattern.substr(0, pct) + number + pattern.substr(end + 1);
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  installSignalHandlers();

  hedcut::app::RunOptions o;
  auto& params = o.params;
  auto& vopt = o.video;
  std::string &input = o.input, &output = o.output, &debugDir = o.debugDir, &logLevel = o.logLevel;
  const std::uint64_t& maxPixels = o.maxPixels;
  const bool &gpuInfo = o.gpuInfo, &timings = o.timings, &overwrite = o.overwrite, &noOverwrite = o.noOverwrite;

  CLI::App app{"hedcut: video clips and photographs to hedcut illustrations, after \"Structure grid for\n"
               "directional stippling\" (dots of fixed spacing and varying size along the feature flow, hatching\n"
               "for dark tone, feature lines on top). Runs on the GPU through headless EGL + OpenGL 4.5; video\n"
               "frames are warm-started from the previous frame's grid warped by optical flow.",
               "hedcut"};
  hedcut::app::addRunOptions(app, o);

  const auto metricsCommand = hedcut::app::addMetricsCommand(app);
  const auto diffCommand = hedcut::app::addDiffCommand(app);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hedcut: error: %s\n", e.what());
    return 2;
  }
  gLog = logLevel == "quiet" ? LogLevel::Quiet : logLevel == "error" ? LogLevel::Error
         : logLevel == "warning" ? LogLevel::Warning : LogLevel::Info;
  if (vopt.quiet && gLog > LogLevel::Warning) gLog = LogLevel::Warning;
  vopt.quiet = gLog < LogLevel::Info;

  for (const auto& cmd : {metricsCommand, diffCommand})
    if (const int rc = guarded(input, cmd); rc >= 0) return rc;
  if (gpuInfo) return guarded(input, [&]() -> int {
      std::string why;
      auto ctx = hedcut::gpu::GpuContext::create(why);
      if (!ctx) return fail("GPU", why);
      const auto& i = ctx->info();
      std::printf("platform: %s\nvendor:   %s\nrenderer: %s\nversion:  %s\nmax texture: %d px\n", i.platform.c_str(),
                  i.vendor.c_str(), i.renderer.c_str(), i.version.c_str(), i.maxTextureSize);
      return 0;
    });
  if (input.empty()) return fail("input", "missing (usage: hedcut INPUT -o OUTPUT [options]; see --help)", 2);
  if (output.empty()) return fail("--output", "missing (usage: hedcut INPUT -o OUTPUT [options])", 2);

  std::error_code ec;
  if (std::filesystem::is_directory(input, ec)) return fail(input, "is a folder, not an image or a video");
  const bool still = hedcut::io::isStillImagePath(input);
  // Options of the other kind of input are refused rather than silently ignored.
  for (const char* name : {"--crf", "--preset", "--start", "--frames", "--warmup", "--cold", "--warm-flow",
                           "--warm-iterations", "--field-blend", "--refine-threshold", "--refresh-period",
                           "--etf-warm-iterations", "--style-hysteresis", "--line-hysteresis"})
    if (still && app.count(name) > 0) return fail(name, "applies to video only, and " + input + " is a still image", 2);
  if (!still && !debugDir.empty()) return fail("--debug-dir", "applies to stills only, and " + input + " is a video", 2);

  // Nothing lost: never the input, never an existing file without -y, and a killed
  // run's temporary of this output cleared once its process is gone.
  const bool sequenceOut = output.find('%') != std::string::npos;
  const std::string firstOut = sequenceOut ? firstOfSequence(output) : output;
  if (output == input || hedcut::io::sameFile(input, firstOut))
    return fail(output, "is the input; choose another output name", 2);
  if (std::filesystem::exists(firstOut, ec) && !overwrite)
    return fail(firstOut, noOverwrite ? "exists, and -n never replaces it" : "exists (-y replaces it)");
  if (!sequenceOut) hedcut::io::removeStaleTemporaries(output);

  if (!still) {
    // Video: frames streamed through libav (video/), warm-started frame to frame.
    av_log_set_level(AV_LOG_QUIET);
    if (hedcut::io::isStillImagePath(output)) return fail(output, "a video input needs a video output (.mp4, .mkv, or frames/%04d.png)", 2);
    gGraceful.store(true);
    vopt.input = input;
    vopt.output = output;
    vopt.timings = timings;
    vopt.maxPixels = maxPixels;
    return guarded(input, [&]() -> int {
      hedcut::video::VideoReader reader(input);  // bad input is told before any GPU work
      hedcut::app::checkVideoJob(vopt, reader.info());
      std::string why;
      auto ctx = hedcut::gpu::GpuContext::create(why);
      if (!ctx) return fail("GPU", why);
      vopt.maxTextureSize = ctx->info().maxTextureSize;
      const auto r = hedcut::app::runVideoJob(vopt, params, reader, gStop, warnLine);
      if (r.corruptPackets > 0)
        warnLine(input + ": " + std::to_string(r.corruptPackets) + " corrupt packet(s) or lost frame(s) skipped");
      if (r.truncated) warnLine(input + ": the file ends early (truncated?); wrote the frames that decoded");
      if (r.interrupted && r.framesWritten == 0) {
        if (gLog >= LogLevel::Error)
          std::fprintf(stderr, "hedcut: interrupted before the first frame; %s left as it was\n", output.c_str());
        return 130;
      }
      if (!vopt.quiet)
        std::fprintf(stderr, "hedcut: %lld frames in %.1f s (%.2f fps)%s\n", static_cast<long long>(r.framesWritten),
                     r.seconds, r.seconds > 0 ? static_cast<double>(r.framesWritten) / r.seconds : 0.0,
                     vopt.cold ? ", cold" : (", " + std::to_string(r.sceneCuts) + " scene cut(s)").c_str());
      for (const auto& [name, ms] : r.meanMs) std::fprintf(stderr, "  %-16s %8.2f ms/frame\n", name.c_str(), ms);
      if (r.warmFrames > 0)
        std::fprintf(stderr, "  refined %.1f %% of the grid's blocks on %lld warm frames (the rest kept as warped)\n",
                     100.0 * r.refinedShare, static_cast<long long>(r.warmFrames));
      if (r.interrupted) {
        if (gLog >= LogLevel::Error)
          std::fprintf(stderr, "hedcut: interrupted: wrote %lld of %s frames to %s\n",
                       static_cast<long long>(r.framesWritten),
                       r.framesExpected > 0 ? std::to_string(r.framesExpected).c_str() : "?", output.c_str());
        return 130;
      }
      return 0;
    });
  }

  return guarded(input, [&]() -> int {
    const cv::Mat bgr = hedcut::io::loadImage(input, maxPixels, warnLine);
    hedcut::io::checkWritable(output);  // before the work, so a typo costs nothing
    if (!debugDir.empty()) {
      std::filesystem::create_directories(debugDir, ec);
      if (ec) return fail(debugDir, "cannot create folder: " + ec.message());
    }

    std::string why;
    auto ctx = hedcut::gpu::GpuContext::create(why);
    if (!ctx) return fail("GPU", why);
    const int maxSide = ctx->info().maxTextureSize;
    if (maxSide > 0 && std::max(bgr.cols, bgr.rows) > maxSide)
      return fail(input, std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
                             " is larger than this GPU's largest texture (" + std::to_string(maxSide) + " px a side)");

    hedcut::Pipeline pipeline(params);
    pipeline.setSynchronousTiming(timings);
    const cv::Mat out = pipeline.run(bgr);
    hedcut::io::writeImageAtomic(output, hedcut::io::toU8(out));

    if (!debugDir.empty())
      for (const auto& v : hedcut::debugViews(pipeline))
        hedcut::io::writeImageAtomic((std::filesystem::path(debugDir) / v.name).string(), v.image);

    if (timings) {
      double total = 0.0;
      for (const auto& t : pipeline.takeTimings()) {
        std::fprintf(stderr, "  %-10s %8.2f ms\n", t.name.c_str(), t.wallMs);
        total += t.wallMs;
      }
      std::fprintf(stderr, "  %-10s %8.2f ms  (%d x %d, %s)\n", "total", total, bgr.cols, bgr.rows,
                   ctx->info().renderer.c_str());
    }
    return 0;
  });
}
