#include "app/subcommands.h"

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "io/image_io.h"
#include "metrics/quality.h"
#include "metrics/temporal_metrics.h"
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
  auto* cmd = app.add_subcommand("metrics", "quality and temporal-coherence figures of a stylised still or clip, as JSON");
  struct Opts {
    std::string input, output;
    int spacing = 6;
    int every = 10;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("input", o->input, "the original still or clip")->required();
  cmd->add_option("stylised", o->output, "hedcut's output of it")->required();
  cmd->add_option("-d,--spacing", o->spacing, "grid spacing the output was made with")->check(CLI::Range(2, 64))
      ->capture_default_str();
  cmd->add_option("--every", o->every, "grid figures on every N-th frame")->check(CLI::Range(1, 100000))
      ->capture_default_str();
  return [cmd, o]() -> int {
    if (!cmd->parsed()) return -1;
    FrameSource in(o->input), out(o->output);
    metrics::WarpError warp;
    cv::Mat inBgr, outBgr, prevIn, prevOut;
    double psnrSum = 0.0, alignSum = 0.0, cvSum = 0.0;
    int frames = 0, gridFrames = 0;
    // A shorter stylised clip (a --frames or interrupted run) is compared over its
    // frames.
    while (in.next(inBgr)) {
      if (!out.next(outBgr)) break;
      if (inBgr.size() != outBgr.size()) {
        std::fprintf(stderr, "hedcut: error: %s: frame size differs from %s\n", o->output.c_str(), o->input.c_str());
        return 1;
      }
      const cv::Mat o32 = grayFloat(outBgr);
      psnrSum += metrics::blurredPsnr(o32, metrics::luminance(inBgr), 4.0);
      if (frames % o->every == 0) {
        const auto st = metrics::measureDots(o32, o->spacing);
        alignSum += st.medianDeviationDeg;
        cvSum += st.spacingCv;
        ++gridFrames;
      }
      cv::Mat inGray;
      cv::cvtColor(inBgr, inGray, cv::COLOR_BGR2GRAY);
      if (!prevIn.empty()) warp.add(prevIn, inGray, prevOut, o32);
      prevIn = inGray;
      prevOut = o32;
      ++frames;
    }
    nlohmann::json j{{"input", o->input},
                     {"stylised", o->output},
                     {"frames", frames},
                     {"tone_psnr_db", frames ? psnrSum / frames : 0.0},
                     {"alignment_median_deg", gridFrames ? alignSum / gridFrames : 0.0},
                     {"spacing_cv", gridFrames ? cvSum / gridFrames : 0.0},
                     {"grid_frames", gridFrames},
                     {"e_warp_raw", warp.raw()},
                     {"e_warp_blurred_sigma3", warp.blurred()},
                     {"frame_pairs", warp.pairs()}};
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
  cmd->add_option("expected", o->a)->required();
  cmd->add_option("actual", o->b)->required();
  cmd->add_option("--max", o->maxDiff, "largest allowed per-pixel difference, 8-bit levels")->capture_default_str();
  cmd->add_option("--mean", o->meanDiff, "largest allowed mean difference, 8-bit levels")->capture_default_str();
  cmd->add_option("--blur", o->blur, "Gaussian blur (sigma, px) on both before comparing, to tolerate small shifts")
      ->capture_default_str();
  cmd->add_option("--diff-dir", o->diffDir, "write actual and diff images of failing frames here");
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
