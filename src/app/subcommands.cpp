#include "app/subcommands.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/options.h"
#include "hedcut/errors.h"
#include "io/image_io.h"
#include "metrics/dot_motion.h"
#include "metrics/quality.h"
#include "metrics/temporal_metrics.h"
#include "motion/contrib_flow.h"
#include "video/reader.h"

namespace hedcut::app {
namespace {


// Frames of a still (one) or a clip, as 8-bit BGR, in order.
class FrameSource {
 public:
  explicit FrameSource(const std::string& path) : path_(path) {
    if (io::isStillImagePath(path)) still_ = io::loadImage(path, 1ull << 32);
    else reader_ = std::make_unique<video::VideoReader>(path);
  }
  bool next(cv::Mat& bgr) {
    if (reader_) {
      video::DecodedFrame f;
      if (!reader_->read(f)) return false;
      bgr = f.bgr;
      return true;
    }
    if (done_) return false;
    done_ = true;
    bgr = still_;
    return true;
  }

 private:
  std::string path_;
  std::unique_ptr<video::VideoReader> reader_;
  cv::Mat still_;
  bool done_ = false;
};

cv::Mat grayFloat(const cv::Mat& bgr) {
  cv::Mat g, f;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  g.convertTo(f, CV_32F, 1.0 / 255.0);
  return f;
}

}  // namespace

std::function<int()> addMetricsCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "metrics",
      "quality and temporal-coherence figures of stylised stills or clips against their input, as JSON; give\n"
      "several stylised clips (warm and --cold runs, say) to compare them over the same frames and flow");
  struct Opts {
    std::string input, plot, flow = "dis-fine", errorMaps, motion;
    std::vector<std::string> outputs, labels;
    int spacing = 6;
    int every = 10;
  };
  auto o = std::make_shared<Opts>();
  // One row an option (app/option_table.h), as the main command's.
  static const std::vector<OptionRow<Opts>> optionRows{
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.input; }, [](CLI::App& c, auto& v) {
        return c.add_option("input", v, "the original still or clip")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.outputs; }, [](CLI::App& c, auto& v) {
        return c.add_option("stylised", v, "hedcut's output(s) of it")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.spacing; }, [](CLI::App& c, auto& v) {
        return c.add_option("-d,--spacing", v, "grid spacing the output was made with")->check(range(2, 64))
      ->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.every; }, [](CLI::App& c, auto& v) {
        return c.add_option("--every", v, "grid figures on every N-th frame (from the first)")->check(range(1, 100000))
      ->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.flow; }, [](CLI::App& c, auto& v) {
        return c.add_option("--flow", v,
                  "the yardstick's optical flow, computed on the input at full resolution, both ways: dis-fine (DIS past "
                  "its medium preset: stronger than the warm start's DIS medium), deepflow or tvl1 (of another family "
                  "than every DIS setting of the warm start, so favouring none of them; OpenCV's contrib optflow, "
                  "many times slower than DIS), farneback (another method, a cross-check), or "
                  "dis-medium (the warm start's own: for comparison only, it cannot see that flow's errors)")
      ->transform(oneOf({"dis-fine", "dis-medium", "farneback", "deepflow", "tvl1"}))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.labels; }, [](CLI::App& c, auto& v) {
        return c.add_option("--labels", v, "names of the stylised clips in the JSON and the plot")->delimiter(',');
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.plot; }, [](CLI::App& c, auto& v) {
        return c.add_option("--plot", v, "write the per-frame warping-error curves as a PNG");
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.errorMaps; }, [](CLI::App& c, auto& v) {
        return c.add_option("--error-maps", v,
                  "write, for every frame pair, DIR/NNNN.png: each stylised frame beside its blurred warping error "
                  "(x 20, white = 0.05 or more), one row per clip")
      ->check(CLI::ExistingDirectory);
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.motion; }, [](CLI::App& c, auto& v) {
        return c.add_option("--motion", v,
                  "the input's exact motion (a clip made from a still by hedcut-make-clip --motion FILE): adds, per "
                  "output, the warping error with that motion instead of a flow, and each dot's own motion against it "
                  "(how far it lands from where the picture took it, how much its ink changes: percentiles)")
      ->check(CLI::ExistingFile);
      }),
  };
  bindRows(*cmd, *o, optionRows, kAll);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    const size_t n = o->outputs.size();
    if (std::string why; (o->flow == "deepflow" || o->flow == "tvl1") && !motion::contribFlowAvailable(&why)) {
      std::fprintf(stderr, "hedcut: error: --flow %s: %s\n", o->flow.c_str(), why.c_str());
      return 1;
    }
    std::optional<metrics::KnownMotion> known;
    if (!o->motion.empty()) {
      try {
        known = metrics::readKnownMotion(o->motion);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "hedcut: error: --motion: %s\n", e.what());
        return 1;
      }
    }
    std::vector<metrics::DotMotionMeter> dotMeters(n, metrics::DotMotionMeter(o->spacing));
    metrics::DotMotionMeter inputMeter(o->spacing, false);
    std::vector<std::string> labels = o->labels;
    for (size_t k = labels.size(); k < n; ++k) labels.push_back(n == 1 ? "output" : "output" + std::to_string(k + 1));
    labels.resize(n);
    FrameSource in(o->input);
    std::vector<std::unique_ptr<FrameSource>> outs;
    for (const auto& path : o->outputs) outs.push_back(std::make_unique<FrameSource>(path));
    const motion::FlowMethod method = o->flow == "farneback"  ? motion::FlowMethod::Farneback
                                        : o->flow == "deepflow" ? motion::FlowMethod::DeepFlow
                                        : o->flow == "tvl1"     ? motion::FlowMethod::TvL1
                                        : o->flow == "dis-fine" ? motion::FlowMethod::DisFine
                                                                : motion::FlowMethod::DisMedium;
    metrics::WarpError warp(method, static_cast<int>(n));
    warp.keepMaps(!o->errorMaps.empty());
    struct PerOutput {
      double psnrSum = 0.0, alignSum = 0.0, cvSum = 0.0;
      nlohmann::json grid = nlohmann::json::array();
    };
    std::vector<PerOutput> per(n);
    cv::Mat inBgr, prevIn, prevLum;
    std::vector<cv::Mat> prevOut(n), curOut(n);
    int frames = 0, gridFrames = 0;
    // Stylised clips shorter than the input (a --frames or interrupted run) are compared
    // over the frames they all have.
    while (in.next(inBgr)) {
      bool all = true;
      for (size_t k = 0; k < n && all; ++k) {
        cv::Mat outBgr;
        if (!outs[k]->next(outBgr)) {
          all = false;
          break;
        }
        if (inBgr.size() != outBgr.size()) {
          std::fprintf(stderr, "hedcut: error: %s: frame size differs from %s\n", o->outputs[k].c_str(), o->input.c_str());
          return 1;
        }
        curOut[k] = grayFloat(outBgr);
      }
      if (!all) break;
      const cv::Mat lum = metrics::luminance(inBgr);
      if (known && frames > 0) {
        if (static_cast<size_t>(frames) >= known->sourceToFrame.size() || known->width != lum.cols || known->height != lum.rows) {
          std::fprintf(stderr, "hedcut: error: --motion: %s does not describe %s (its frames or their size differ)\n",
                       o->motion.c_str(), o->input.c_str());
          return 1;
        }
        const cv::Matx23d map = known->pairMap(static_cast<size_t>(frames));
        for (size_t k = 0; k < n; ++k) dotMeters[k].add(prevOut[k], curOut[k], map);
        inputMeter.add(prevLum, lum, map);
      }
      prevLum = lum;
      const bool grid = frames % o->every == 0;
      for (size_t k = 0; k < n; ++k) {
        per[k].psnrSum += metrics::blurredPsnr(curOut[k], lum, 4.0);
        if (grid) {
          const auto st = metrics::measureDots(curOut[k], o->spacing);
          per[k].alignSum += st.medianDeviationDeg;
          per[k].cvSum += st.spacingCv;
          per[k].grid.push_back({{"frame", frames + 1}, {"alignment_median_deg", st.medianDeviationDeg},
                                 {"spacing_cv", st.spacingCv}, {"dots_measured", st.measured}});
        }
      }
      if (grid) ++gridFrames;
      cv::Mat inGray;
      cv::cvtColor(inBgr, inGray, cv::COLOR_BGR2GRAY);
      // The flow's own limits (DIS takes no frame under 12 px on both sides) are told by the
      // input, in OpenCV's words without its file and line.
      bool added = false;
      try {
        added = !prevIn.empty() && warp.add(prevIn, inGray, prevOut, curOut);
      } catch (const cv::Exception& e) {
        throw PathError(o->input, "the --flow " + o->flow + " yardstick cannot be taken on its frames: " + e.err);
      }
      if (added && !o->errorMaps.empty()) {
        std::vector<cv::Mat> rows;
        for (size_t k = 0; k < n; ++k) {
          cv::Mat row;
          cv::hconcat(curOut[k], cv::min(warp.lastBlurredError(static_cast<int>(k)) * 20.0, 1.0), row);
          rows.push_back(row);
        }
        cv::Mat sheet, sheet8;
        cv::vconcat(rows, sheet);
        sheet.convertTo(sheet8, CV_8U, 255.0);
        char name[32];
        std::snprintf(name, sizeof name, "/%04d.png", frames + 1);
        io::writeImageAtomic(o->errorMaps + name, sheet8);
      }
      prevIn = inGray;
      prevOut = curOut;  // grayFloat makes a new buffer each frame: no copy needed
      ++frames;
    }
    auto figures = [](const metrics::WarpFigures& f) {
      return nlohmann::json{{"mae_raw", f.maeRaw}, {"mse_raw", f.mseRaw}, {"mae_blurred_sigma3", f.maeBlurred},
                            {"mse_blurred_sigma3", f.mseBlurred}};
    };
    const metrics::WarpFigures inputErr = warp.inputMean();
    const metrics::DotMotion inputKnown = known ? inputMeter.result() : metrics::DotMotion{};
    nlohmann::json outputs = nlohmann::json::array();
    for (size_t k = 0; k < n; ++k) {
      const metrics::WarpFigures e = warp.mean(static_cast<int>(k));
      nlohmann::json perPair = nlohmann::json::array();
      for (size_t i = 0; i < warp.perPair(static_cast<int>(k)).size(); ++i) {
        const auto& f = warp.perPair(static_cast<int>(k))[i];
        perPair.push_back({{"frame", warp.frameOf()[i] + 1}, {"mae_raw", f.maeRaw}, {"mae_blurred_sigma3", f.maeBlurred}});
      }
      outputs.push_back({{"stylised", o->outputs[k]},
                         {"label", labels[k]},
                         {"tone_psnr_db", frames ? per[k].psnrSum / frames : 0.0},
                         {"alignment_median_deg", gridFrames ? per[k].alignSum / gridFrames : 0.0},
                         {"spacing_cv", gridFrames ? per[k].cvSum / gridFrames : 0.0},
                         {"grid", per[k].grid},
                         {"e_warp", figures(e)},
                         {"blurred_over_input", inputErr.maeBlurred > 0 ? e.maeBlurred / inputErr.maeBlurred : 0.0},
                         {"raw_over_input", inputErr.maeRaw > 0 ? e.maeRaw / inputErr.maeRaw : 0.0},
                         {"resampling_floor", {{"mae_raw", e.floorMaeRaw}, {"mae_blurred_sigma3", e.floorMaeBlurred}}},
                         {"per_pair", perPair}});
      if (known) {
        const metrics::DotMotion dm = dotMeters[k].result();
        auto pct = [](const metrics::Percentiles& p) {
          return nlohmann::json{{"mean", p.mean}, {"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}};
        };
        outputs.back()["known_motion"] = {
            {"e_warp", {{"mae_raw", dm.maeRaw}, {"mae_blurred_sigma3", dm.maeBlurred}}},
            {"blurred_over_input", inputKnown.maeBlurred > 0 ? dm.maeBlurred / inputKnown.maeBlurred : 0.0},
            {"dots_tracked", dm.tracked},
            {"dots_lost_share", dm.lostShare},
            {"dot_residual_px", pct(dm.residualPx)},
            {"dot_ink_change", pct(dm.inkChange)}};
      }
    }
    nlohmann::json j{{"input", o->input},
                     {"flow", o->flow + ", full resolution, both ways"},
                     {"frames", frames},
                     {"frame_pairs", warp.pairs()},
                     {"scene_cuts_skipped", warp.sceneCuts()},
                     {"grid_frames", gridFrames},
                     {"input_e_warp", figures(inputErr)},
                     {"outputs", outputs}};
    if (known)
      j["known_motion"] = {{"motion", o->motion},
                           {"input_e_warp", {{"mae_raw", inputKnown.maeRaw}, {"mae_blurred_sigma3", inputKnown.maeBlurred}}}};
    if (n >= 2) {
      const double a = warp.mean(0).maeRaw, b = warp.mean(1).maeRaw;
      j["raw_ratio_first_over_second"] = b > 0 ? a / b : 0.0;
    }
    if (!o->plot.empty()) io::writeImageAtomic(o->plot, metrics::plotWarpCurves(warp, labels));
    std::cout << j.dump(2) << "\n";
    return 0;
  };
}

std::function<int()> addDiffCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("diff", "compare two stills or two clips frame by frame; exit 0 if every frame passes, 1 if not");
  struct Opts {
    std::string a, b, diffDir;
    double maxDiff = 64.0, meanDiff = 1.5, blur = 0.0;
  };
  auto o = std::make_shared<Opts>();
  // One row an option (app/option_table.h), as the main command's.
  static const std::vector<OptionRow<Opts>> optionRows{
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.a; }, [](CLI::App& c, auto& v) {
        return c.add_option("expected", v, "the reference still or clip (a frame sequence as frames/%04d.png)")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.b; }, [](CLI::App& c, auto& v) {
        return c.add_option("actual", v, "the still or clip compared with it, frame by frame")->required();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.maxDiff; }, [](CLI::App& c, auto& v) {
        return c.add_option("--max", v, "largest allowed per-pixel difference, 8-bit levels")
      ->check(finite())->check(range(0.0, 255.0))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.meanDiff; }, [](CLI::App& c, auto& v) {
        return c.add_option("--mean", v, "largest allowed mean difference, 8-bit levels")
      ->check(finite())->check(range(0.0, 255.0))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.blur; }, [](CLI::App& c, auto& v) {
        return c.add_option("--blur", v, "Gaussian blur (sigma, px) on both before comparing, to tolerate small shifts")
      ->check(finite())->check(range(0.0, 64.0))->capture_default_str();
      }),
      plainRow<Opts>(kAll, [](auto& x) -> auto& { return x.diffDir; }, [](CLI::App& c, auto& v) {
        return c.add_option("--diff-dir", v, "write actual and diff images of failing frames here");
      }),
  };
  bindRows(*cmd, *o, optionRows, kAll);
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    FrameSource a(o->a), b(o->b);
    cv::Mat fa, fb;
    int frame = 0, failed = 0;
    for (;; ++frame) {
      const bool ha = a.next(fa), hb = b.next(fb);
      if (!ha && !hb) break;
      if (ha != hb) {
        std::printf("frame %d: only in %s\n", frame, ha ? o->a.c_str() : o->b.c_str());
        ++failed;
        break;
      }
      if (fa.size() != fb.size()) {
        std::printf("frame %d: sizes differ (%dx%d vs %dx%d)\n", frame, fa.cols, fa.rows, fb.cols, fb.rows);
        ++failed;
        continue;
      }
      cv::Mat ga, gb;
      cv::cvtColor(fa, ga, cv::COLOR_BGR2GRAY);
      cv::cvtColor(fb, gb, cv::COLOR_BGR2GRAY);
      if (o->blur > 0) {
        cv::GaussianBlur(ga, ga, cv::Size(0, 0), o->blur);
        cv::GaussianBlur(gb, gb, cv::Size(0, 0), o->blur);
      }
      cv::Mat d;
      cv::absdiff(ga, gb, d);
      double mx = 0;
      cv::minMaxLoc(d, nullptr, &mx);
      const double mean = cv::mean(d)[0];
      const bool ok = mx <= o->maxDiff && mean <= o->meanDiff;
      std::printf("frame %d: mean %.3f max %.0f%s\n", frame, mean, mx, ok ? "" : "  FAIL");
      if (!ok) {
        ++failed;
        if (!o->diffDir.empty()) {
          std::filesystem::create_directories(o->diffDir);
          char name[64];
          std::snprintf(name, sizeof name, "frame%05d", frame);
          const auto base = std::filesystem::path(o->diffDir) / name;
          io::writeImageAtomic(base.string() + "-actual.png", gb);
          cv::Mat vis;
          d.convertTo(vis, CV_8U, 4.0);
          io::writeImageAtomic(base.string() + "-diff.png", 255 - vis);
        }
      }
    }
    std::printf("%d frame(s) compared, %d failed (max %.1f, mean %.2f%s)\n", frame, failed, o->maxDiff, o->meanDiff,
                o->blur > 0 ? (", blur " + std::to_string(o->blur)).c_str() : "");
    return failed ? 1 : 0;
  };
}

}  // namespace hedcut::app
