// hedcut-bench: the time of each pass and of the whole pipeline on a 450 x 600 image at
// the paper's settings (d = r = 6, 5 iterations; §7.2 reports about 1.0 s on a GeForce
// GTX 285). Every pass is timed by the wall clock between glFinish calls, so the figure
// is what the pass costs, also on llvmpipe where GPU timestamps say little.
//   hedcut-bench [--benchmark_filter=...] [--image PATH]
#include <benchmark/benchmark.h>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/mba.h"
#include "gpu/context.h"
#include "pipeline/pipeline.h"

namespace {

std::optional<hedcut::gpu::GpuContext> gContext;
cv::Mat gImage;

using PassFn = std::function<void(hedcut::Pipeline&)>;

hedcut::PipelineParams withWindow(hedcut::StripeWindow window) {
  hedcut::PipelineParams p;
  p.window = window;
  return p;
}

// The MBA on the CPU (§4.2) alone, for N feature points spread over a 1920 x 1080 frame
// (a 1080p frame of the bundled clip gives about 100 000 at one point per 2 x 2 block):
// on warm video frames nothing runs on the GPU while it does, so its time is the frame's.
void benchMba(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), w = 1920, h = 1080;
  std::vector<hedcut::core::MbaPoint> pts;
  uint32_t r = 1;
  auto next = [&r] { return (r = r * 1664525u + 1013904223u) >> 8; };
  for (int i = 0; i < n; ++i) {
    const float a = static_cast<float>(next() % 6283u) * 1e-3f, c = std::cos(a), s = std::sin(a);
    pts.push_back({static_cast<float>(next() % w), static_cast<float>(next() % h), {c * c, c * s, s * s}});
  }
  for (auto _ : state) benchmark::DoNotOptimize(hedcut::core::mbaApproximate(pts, w, h, 32).phi.data());
  state.SetItemsProcessed(state.iterations() * n);
}

double finishMs(const std::chrono::steady_clock::time_point& t0) {
  glFinish();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Times one pass; the pipeline has run once on the image, so every input is in place.
void benchPass(benchmark::State& state, hedcut::StripeWindow window, PassFn pass) {
  hedcut::Pipeline p(withWindow(window));
  p.run(gImage);
  glFinish();
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    pass(p);
    state.SetIterationTime(finishMs(t0) / 1000.0);
  }
  p.takeTimings();
}

void benchTotal(benchmark::State& state, hedcut::StripeWindow window) {
  hedcut::Pipeline p(withWindow(window));
  p.run(gImage);  // first run compiles the shaders in the driver
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    cv::Mat out = p.run(gImage);
    benchmark::DoNotOptimize(out.data);
    state.SetIterationTime(finishMs(t0) / 1000.0);
    p.takeTimings();
  }
  state.counters["Mpx/s"] = benchmark::Counter(static_cast<double>(gImage.total()) * 1e-6 * static_cast<double>(state.iterations()),
                                               benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  std::string image = std::string(HEDCUT_CLIPS_DIR) + "/coffee.png";
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--image=", 8) == 0) image = argv[i] + 8;
  cv::Mat src = cv::imread(image, cv::IMREAD_COLOR);
  if (src.empty()) {
    std::fprintf(stderr, "hedcut-bench: error: %s: cannot read image\n", image.c_str());
    return 1;
  }
  cv::resize(src, gImage, cv::Size(450, 600), 0, 0, cv::INTER_AREA);
  std::string why;
  gContext = hedcut::gpu::GpuContext::create(why);
  if (!gContext) {
    std::fprintf(stderr, "hedcut-bench: error: GPU: %s\n", why.c_str());
    return 1;
  }
  benchmark::AddCustomContext("renderer", gContext->info().renderer);
  benchmark::AddCustomContext("platform", gContext->info().platform);
  benchmark::AddCustomContext("image", image + " resized to 450x600");

  using W = hedcut::StripeWindow;
  const int n = hedcut::PipelineParams{}.iterations;
  struct Named {
    const char* name;
    PassFn fn;
  };
  const Named passes[] = {
      {"upload", [](hedcut::Pipeline& p) { p.upload(gImage); }},
      {"tone", [](hedcut::Pipeline& p) { p.tonePass(); }},
      {"etf", [](hedcut::Pipeline& p) { p.etfPass(); }},
      {"fdog", [](hedcut::Pipeline& p) { p.lineMapPass(); }},
      {"features", [](hedcut::Pipeline& p) { p.featurePass(); }},
      {"mba+field", [](hedcut::Pipeline& p) { p.fieldPass(); }},
      {"jfa", [](hedcut::Pipeline& p) { p.jfaPass(); }},
      {"grid-init", [](hedcut::Pipeline& p) { p.gridInitPass(); }},
      {"stripe-t0", [n](hedcut::Pipeline& p) { p.stripePass(0, n); }},
      {"stripe-t1", [n](hedcut::Pipeline& p) { p.stripePass(1, n); }},
      {"render", [](hedcut::Pipeline& p) { p.renderPass(); }},
      {"download", [](hedcut::Pipeline& p) { benchmark::DoNotOptimize(p.download(hedcut::Stage::Output).data); }},
  };
  for (const auto& ps : passes)
    benchmark::RegisterBenchmark((std::string("pass/") + ps.name).c_str(), benchPass, W::Split, ps.fn)
        ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.5);
  for (int pat : {0, 1})
    benchmark::RegisterBenchmark((std::string("pass/stripe-t") + std::to_string(pat) + "/paper-window").c_str(),
                                 benchPass, W::Paper, [n, pat](hedcut::Pipeline& p) { p.stripePass(pat, n); })
        ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(0.5);
  benchmark::RegisterBenchmark("mba/points", benchMba)->Arg(25000)->Arg(100000)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("total/split-window", benchTotal, W::Split)
      ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);
  benchmark::RegisterBenchmark("total/paper-window", benchTotal, W::Paper)
      ->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  gContext.reset();
  return 0;
}
