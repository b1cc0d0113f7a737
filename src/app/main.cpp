// hedcut: turns a photograph into a hedcut illustration (the paper's §3-§6.3 on the GPU).
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "app/options.h"
#include "app/subcommands.h"
#include "app/video_job.h"
#include "video/av.h"
#include "video/reader.h"
#include "gpu/context.h"
#include "gpu/gl.h"
#include "io/image_io.h"
#include "pipeline/debug_views.h"
#include "pipeline/pipeline.h"

namespace {

// Set by SIGINT/SIGTERM; the video loop polls it between frames. A signal handler can
// only reach a global.
std::atomic<bool> gStop{false};
extern "C" void onSignal(int) { gStop.store(true); }


int fail(const std::string& what, const std::string& why, int code = 1) {
  std::fprintf(stderr, "hedcut: error: %s: %s\n", what.c_str(), why.c_str());
  return code;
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
  } catch (const std::exception& e) {
    return fail(input, e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);

  hedcut::PipelineParams params;
  std::string input, output, debugDir;
  std::uint64_t maxPixels = 40'000'000;
  bool gpuInfo = false, timings = false;

  CLI::App app{"hedcut: video clips and photographs to hedcut illustrations, after \"Structure grid for\n"
               "directional stippling\" (dots of fixed spacing and varying size along the feature flow, hatching\n"
               "for dark tone, feature lines on top). Runs on the GPU through headless EGL + OpenGL 4.5; video\n"
               "frames are warm-started from the previous frame's grid warped by optical flow.",
               "hedcut"};
  app.set_version_flag("--version", std::string("hedcut ") + HEDCUT_VERSION);
  app.add_option("input", input, "input image (PNG, JPEG, ...) or video (anything libav reads; image sequences as frames/%04d.png)");
  app.add_option("-o,--output", output, "output: .png/.jpg/.jpeg for an image; .mp4, .mkv or frames/%04d.png for a video");
  hedcut::app::addPipelineOptions(app, params);
  app.add_option("--debug-dir", debugDir, "write every intermediate stage as a PNG into this folder");
  app.add_option("--max-pixels", maxPixels, "refuse inputs with more pixels than this")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 32))->capture_default_str();
  app.add_flag("--timings", timings, "print each pass's time to stderr (per frame on average for video)");
  hedcut::app::VideoJobOptions vopt;
  app.add_option("--warm-iterations", params.warmIterations, "video: stripe iterations from the warped previous grid")
      ->check(CLI::Range(0, 100))->capture_default_str();
  app.add_option("--field-blend", params.fieldBlend, "video: weight of the warped previous field tensors and edge flow (0 = none)")
      ->check(CLI::Range(0.0f, 1.0f))->capture_default_str();
  app.add_option("--refine-threshold", params.refineThreshold,
                 "video: re-synthesise a 4 x 4 block of the warped grid only where its phase-gradient error rose by "
                 "more than this (phase per pixel, block mean) since it was last synthesised, or its flow is not "
                 "valid; the rest is kept as warped; 0 = everywhere")
      ->check(CLI::Range(0.0f, 10.0f))->capture_default_str();
  app.add_option("--refresh-period", params.refreshPeriod,
                 "video: each block of the kept grid is synthesised again once in this many frames (0 = never)")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  app.add_option("--warm-flow", vopt.warmFlow,
                 "video: the warm start's optical flow: DIS medium or fast at full resolution, or fast at half "
                 "resolution from 640 px wide (fast-half)")
      ->check(CLI::IsMember({"medium", "fast", "fast-half"}))->capture_default_str();
  app.add_flag("--cold", vopt.cold, "video: process every frame independently (no warm start)");
  app.add_option("--frames", vopt.maxFrames, "video: stop after N frames")->check(CLI::Range(int64_t{0}, int64_t{1} << 40));
  app.add_option("--start", vopt.startSeconds, "video: begin at this time, seconds")->check(CLI::Range(0.0, 1e9));
  app.add_option("--warmup", vopt.warmupFrames, "video: frames before --start stylised to prime the grid, not written")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  app.add_option("--crf", vopt.crf, "video: libx264 quality (0 best .. 51 worst)")->check(CLI::Range(0, 51))
      ->capture_default_str();
  app.add_option("--preset", vopt.preset, "video: libx264 preset")->capture_default_str();
  app.add_flag("--quiet", vopt.quiet, "video: no progress display");
  app.add_flag("--gpu-info", gpuInfo, "print the GPU platform, vendor and renderer, then exit");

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

  for (const auto& cmd : {metricsCommand, diffCommand})
    if (const int rc = guarded(input, cmd); rc >= 0) return rc;
  if (!gpuInfo) {
    if (input.empty()) return fail("input", "missing (usage: hedcut INPUT -o OUTPUT [options]; see --help)", 2);
    if (output.empty()) return fail("--output", "missing (usage: hedcut INPUT -o OUTPUT [options])", 2);
  }

  if (!gpuInfo) {
    std::error_code ec;
    if (std::filesystem::is_directory(input, ec)) return fail(input, "is a folder, not an image or a video");
  }
  if (!gpuInfo && !hedcut::io::isStillImagePath(input)) {
    // Video: frames streamed through libav (video/), warm-started frame to frame.
    av_log_set_level(AV_LOG_QUIET);
    if (hedcut::io::isStillImagePath(output)) return fail(output, "a video input needs a video output (.mp4, .mkv, or frames/%04d.png)", 2);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    vopt.input = input;
    vopt.output = output;
    vopt.timings = timings;
    return guarded(input, [&]() -> int {
      { hedcut::video::VideoReader check(input); }  // bad input is told before any GPU work
      std::string why;
      auto ctx = hedcut::gpu::GpuContext::create(why);
      if (!ctx) return fail("GPU", why);
      const auto warn = [](const std::string& m) { std::fprintf(stderr, "hedcut: warning: %s\n", m.c_str()); };
      const auto r = hedcut::app::runVideoJob(vopt, params, gStop, warn);
      if (r.corruptPackets > 0)
        warn(input + ": " + std::to_string(r.corruptPackets) + " corrupt packet(s) or lost frame(s) skipped");
      if (r.truncated) warn(input + ": the file ends early (truncated?); wrote the frames that decoded");
      if (!vopt.quiet)
        std::fprintf(stderr, "hedcut: %lld frames in %.1f s (%.2f fps)%s\n", static_cast<long long>(r.framesWritten),
                     r.seconds, r.seconds > 0 ? static_cast<double>(r.framesWritten) / r.seconds : 0.0,
                     vopt.cold ? ", cold" : (", " + std::to_string(r.sceneCuts) + " scene cut(s)").c_str());
      for (const auto& [name, ms] : r.meanMs) std::fprintf(stderr, "  %-16s %8.2f ms/frame\n", name.c_str(), ms);
      if (r.warmFrames > 0)
        std::fprintf(stderr, "  refined %.1f %% of the grid's blocks on %lld warm frames (the rest kept as warped)\n",
                     100.0 * r.refinedShare, static_cast<long long>(r.warmFrames));
      if (r.interrupted) {
        std::fprintf(stderr, "hedcut: interrupted: wrote %lld of %s frames to %s\n", static_cast<long long>(r.framesWritten),
                     r.framesExpected > 0 ? std::to_string(r.framesExpected).c_str() : "?", output.c_str());
        return 130;
      }
      return 0;
    });
  }

  return guarded(input, [&]() -> int {
    cv::Mat bgr;
    if (!gpuInfo) {
      bgr = hedcut::io::loadImage(input, maxPixels);
      hedcut::io::checkWritable(output);  // before the work, so a typo costs nothing
      if (!debugDir.empty()) {
        std::error_code ec;
        std::filesystem::create_directories(debugDir, ec);
        if (ec) return fail(debugDir, "cannot create folder: " + ec.message());
      }
    }

    std::string why;
    auto ctx = hedcut::gpu::GpuContext::create(why);
    if (!ctx) return fail("GPU", why);
    if (gpuInfo) {
      const auto& i = ctx->info();
      std::printf("platform: %s\nvendor:   %s\nrenderer: %s\nversion:  %s\n", i.platform.c_str(), i.vendor.c_str(),
                  i.renderer.c_str(), i.version.c_str());
      return 0;
    }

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
