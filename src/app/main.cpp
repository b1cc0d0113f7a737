// hedcut: turns a photograph into a hedcut illustration (the paper's §3-§6.3 on the GPU).
#include <CLI/CLI.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include "app/options.h"
#include "gpu/context.h"
#include "gpu/gl.h"
#include "io/image_io.h"
#include "pipeline/debug_views.h"
#include "pipeline/pipeline.h"

namespace {

int fail(const std::string& what, const std::string& why, int code = 1) {
  std::fprintf(stderr, "hedcut: error: %s: %s\n", what.c_str(), why.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);

  hedcut::PipelineParams params;
  std::string input, output, debugDir;
  std::uint64_t maxPixels = 40'000'000;
  bool gpuInfo = false, timings = false;

  CLI::App app{"hedcut: photographs to hedcut illustrations, after \"Structure grid for directional stippling\"\n"
               "(dots of fixed spacing and varying size along the feature flow, hatching for dark tone,\n"
               "feature lines on top). Runs on the GPU through headless EGL + OpenGL 4.5.",
               "hedcut"};
  app.set_version_flag("--version", std::string("hedcut ") + HEDCUT_VERSION);
  app.add_option("input", input, "input image (PNG, JPEG, or another format OpenCV reads)");
  app.add_option("-o,--output", output, "output image; .png or .jpg/.jpeg by extension");
  hedcut::app::addPipelineOptions(app, params);
  app.add_option("--debug-dir", debugDir, "write every intermediate stage as a PNG into this folder");
  app.add_option("--max-pixels", maxPixels, "refuse inputs with more pixels than this")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 32))->capture_default_str();
  app.add_flag("--timings", timings, "print each pass's time to stderr");
  app.add_flag("--gpu-info", gpuInfo, "print the GPU platform, vendor and renderer, then exit");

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

  if (!gpuInfo) {
    if (input.empty()) return fail("input", "missing (usage: hedcut INPUT -o OUTPUT [options]; see --help)", 2);
    if (output.empty()) return fail("--output", "missing (usage: hedcut INPUT -o OUTPUT [options])", 2);
  }

  try {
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
  } catch (const hedcut::io::IoError& e) {
    return fail(e.path(), e.what());
  } catch (const hedcut::gpu::GlError& e) {
    return fail("GPU", e.what());
  } catch (const std::exception& e) {
    return fail(input, e.what());
  }
}
