// hedcut-quality: the quality figures of a hedcut rendering of one image, as JSON.
//   alignment and spacing: on a --no-lines --smax 100 rendering (pure stippling)
//   the same two within 3 d of the flow field's singular points (index +-1/2)
//   tone: PSNR of the rendering with the given options, blurred at sigma = 4, against the
//         blurred input luminance
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/utils/logger.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/manual.h"
#include "app/options.h"
#include "app/run_options.h"
#include "gpu/context.h"
#include "io/image_io.h"
#include "metrics/quality.h"
#include "pipeline/pipeline.h"

namespace {
// "Near a singularity": within this many grid spacings of one, the first rings of dots.
constexpr double kNearSingular = 3.0;
}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  hedcut::PipelineParams params;
  CLI::App app{"hedcut-quality: grid alignment, spacing and tone figures of hedcut renderings, as JSON",
               "hedcut-quality"};
  // Its own options, one row each (app/option_table.h), beside the pipeline's rows.
  struct QualityOptions {
    std::vector<std::string> inputs;
    std::string dotMapDir;
  };
  QualityOptions qo;
  using Q = QualityOptions;
  static const std::vector<hedcut::app::OptionRow<Q>> qualityRows{
      hedcut::app::plainRow<Q>(hedcut::app::kAll, [](auto& o) -> auto& { return o.inputs; }, [](CLI::App& a, auto& v) {
        return a.add_option("inputs", v, "input images")->required();
      }),
      hedcut::app::plainRow<Q>(hedcut::app::kAll, [](auto& o) -> auto& { return o.dotMapDir; }, [](CLI::App& a, auto& v) {
        return a.add_option("--dot-map-dir", v, "write each input's measured dots, coloured by deviation, as a PNG here");
      }),
  };
  hedcut::app::bindRows(app, qo, qualityRows, hedcut::app::kAll);
  const std::vector<std::string>& inputs = qo.inputs;
  const std::string& dotMapDir = qo.dotMapDir;
  hedcut::app::addPipelineOptions(app, params, hedcut::app::kStill);  // stills: no video options
  hedcut::app::RunOptions run;  // --help-man and --bash-completion, as hedcut has them
  hedcut::app::addRunOptionsNamed(app, run, {"help-man", "bash-completion"});
  const hedcut::app::ManPage page{
      "hedcut-quality", "grid alignment, spacing and tone figures of hedcut renderings",
      std::string("hedcut ") + HEDCUT_VERSION, {"INPUT... [OPTIONS]"},
      {hedcut::app::ManSection{"OUTPUT",
                               "A JSON array on standard output, one object an input: the dots' alignment and "
                               "spacing on a rendering of pure stippling (no lines, no hatching), the same two near "
                               "the flow field's singular points, and the tone's PSNR against the input, both "
                               "blurred."},
       hedcut::app::ManSection{"SEE ALSO", "hedcut(1); docs/quality.md of the source tree"}}};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (const int rc = hedcut::app::printManual(app, run.helpMan, run.bashCompletion, page); rc >= 0) return rc;
    std::fprintf(stderr, "hedcut-quality: error: %s\n", e.what());
    return 2;
  }
  if (const int rc = hedcut::app::printManual(app, run.helpMan, run.bashCompletion, page); rc >= 0) return rc;
  try {
    std::string why;
    auto ctx = hedcut::gpu::GpuContext::create(why);
    if (!ctx) {
      std::fprintf(stderr, "hedcut-quality: error: GPU: %s\n", why.c_str());
      return 1;
    }
    nlohmann::json report = nlohmann::json::array();
    const bool autoSpacing = !hedcut::app::spacingGiven(app);
    for (const auto& in : inputs) {
      const cv::Mat bgr = hedcut::io::loadImage(in, 40'000'000);
      // The spacing as hedcut takes it for this picture.
      if (autoSpacing) params.spacing = hedcut::spacingForPicture(bgr.cols, bgr.rows);
      hedcut::Pipeline toned(params);
      const cv::Mat out = toned.run(bgr);
      const double psnr = hedcut::metrics::blurredPsnr(out, hedcut::metrics::luminance(bgr), 4.0);
      hedcut::PipelineParams dotsOnly = params;
      dotsOnly.drawLines = false;
      dotsOnly.sMax = 100.0f;
      hedcut::Pipeline dots(dotsOnly);
      const cv::Mat dotRender = dots.run(bgr);
      const auto st = hedcut::metrics::measureDots(dotRender, params.spacing);
      // Near the field's singularities, where §6.4 says the grid deforms most: the dots
      // within kNearSingular spacings of one.
      const auto singular = hedcut::metrics::fieldSingularities(dots.download(hedcut::Stage::Field));
      const auto near = hedcut::metrics::dotsNear(st, singular, kNearSingular * params.spacing);
      if (!dotMapDir.empty())
        hedcut::io::writeImageAtomic(
            (std::filesystem::path(dotMapDir) / (std::filesystem::path(in).stem().string() + "-dots.png")).string(),
            hedcut::metrics::drawDotMap(dotRender, st));
      report.push_back({{"input", in},
                        {"width", bgr.cols},
                        {"height", bgr.rows},
                        {"window", params.window == hedcut::StripeWindow::Split ? "split" : "paper"},
                        {"tone_psnr_db", psnr},
                        {"dots", st.dots},
                        {"dots_measured", st.measured},
                        {"alignment_median_deg", st.medianDeviationDeg},
                        {"alignment_median_all_dots_deg", st.medianDeviationAllDeg},
                        {"spacing_mean_px", st.spacingMean},
                        {"spacing_cv", st.spacingCv},
                        {"field_singularities", singular.size()},
                        {"near_singularities",
                         {{"within_px", kNearSingular * params.spacing},
                          {"dots_measured", near.measured},
                          {"alignment_median_deg", near.medianDeviationDeg},
                          {"spacing_cv", near.spacingCv}}},
                        {"renderer", ctx->info().renderer}});
    }
    std::cout << report.dump(2) << "\n";
    return 0;
  } catch (const hedcut::io::IoError& e) {
    std::fprintf(stderr, "hedcut-quality: error: %s: %s\n", e.path().c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hedcut-quality: error: %s\n", e.what());
    return 1;
  }
}
