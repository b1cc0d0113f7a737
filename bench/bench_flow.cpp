// The GPU optical flow (src/motion/gpu_flow.h) against the CPU's DIS, for docs/benchmarks.md
// and docs/coherence.md: per frame pair of a clip, the backward flow (frame t to t - 1, what
// the warm start samples) by
//   cpu-medium-full  OpenCV's DIS, medium preset searched to full resolution (the default),
//   cpu-medium, cpu-fast  the presets as they are, with --cpu (a comma-separated list of
//                    medium-full, medium, fast: the CPU flows compared),
//   gpu              ours, with the same parameters,
// each judged by yardsticks it does not share: the exact motion where the clip was
// rendered from a still (hedcut-make-clip --motion), the end-point error against DIS fine
// (the yardstick of hedcut metrics; a relative of both, so a tie-breaker only), and the
// photometric error |I_t(x) - I_t-1(x + u)| of the input frames. Times are per flow,
// the GPU's with glFinish, after one warm-up pair.
// Usage: hedcut-flow-bench CLIP [--motion FILE] [--pairs N] [--json] [--timings] [--gpu KEY=VALUE,...]
//                           [--cpu LIST] [--synthetic DX,DY,DEG,SCALE]
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "motion/gpu_flow.h"
#include "gpu/context.h"
#include "metrics/dot_motion.h"
#include "motion/motion.h"
#include "video/reader.h"

using namespace hedcut;

namespace {

double now() { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double photometric(const cv::Mat& cur, const cv::Mat& prev, const cv::Mat& backward, int margin) {
  cv::Mat p32, c32;
  prev.convertTo(p32, CV_32F);
  cur.convertTo(c32, CV_32F);
  const cv::Mat warped = motion::warpBackward(p32, backward, cv::INTER_LINEAR);
  const cv::Rect inner(margin, margin, cur.cols - 2 * margin, cur.rows - 2 * margin);
  return cv::mean(cv::abs(c32(inner) - warped(inner)))[0];
}

struct Tally {
  std::string name;
  double ms = 0.0, exact = 0.0, fine = 0.0, farneback = 0.0, photo = 0.0;
  int n = 0, timed = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: hedcut-flow-bench CLIP [--motion FILE] [--pairs N] [--json] [--timings] [--gpu K=V,...] [--cpu LIST] [--synthetic DX,DY,DEG,SCALE]\n");
    return 2;
  }
  std::string clip = argv[1], motionPath, synthetic, cpuList = "medium-full";
  int pairs = 12;
  bool json = false, timings = false;
  motion::GpuFlowParams gp;
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--motion") && i + 1 < argc) motionPath = argv[++i];
    else if (!std::strcmp(argv[i], "--pairs") && i + 1 < argc) pairs = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--json")) json = true;
    else if (!std::strcmp(argv[i], "--timings")) timings = true;
    else if (!std::strcmp(argv[i], "--synthetic") && i + 1 < argc) synthetic = argv[++i];
    else if (!std::strcmp(argv[i], "--cpu") && i + 1 < argc) cpuList = argv[++i];
    else if (!std::strcmp(argv[i], "--gpu") && i + 1 < argc) {
      // NAME=VALUE,...: GpuFlowParams fields, to try settings (e.g. refine=0,alpha=10)
      std::string spec = argv[++i];
      for (size_t a = 0; a < spec.size();) {
        const size_t comma = std::min(spec.find(',', a), spec.size()), eq = spec.find('=', a);
        const std::string key = spec.substr(a, eq - a);
        const double v = std::atof(spec.substr(eq + 1, comma - eq - 1).c_str());
        if (key == "patch") gp.patchSize = static_cast<int>(v);
        else if (key == "stride") gp.patchStride = static_cast<int>(v);
        else if (key == "iterations") gp.iterations = static_cast<int>(v);
        else if (key == "damping") gp.damping = static_cast<float>(v);
        else if (key == "propagation") gp.propagation = static_cast<int>(v);
        else if (key == "pit") gp.propagationIterations = static_cast<int>(v);
        else if (key == "refine") gp.refineIterations = static_cast<int>(v);
        else if (key == "sor") gp.sorIterations = static_cast<int>(v);
        else if (key == "alpha") gp.alpha = static_cast<float>(v);
        else if (key == "gamma") gp.gamma = static_cast<float>(v);
        else if (key == "delta") gp.delta = static_cast<float>(v);
        else if (key == "zeta") gp.zeta = static_cast<float>(v);
        else if (key == "omega") gp.omega = static_cast<float>(v);
        else {
          std::fprintf(stderr, "hedcut-flow-bench: unknown --gpu key %s\n", key.c_str());
          return 2;
        }
        a = comma + 1;
      }
    }
    else {
      std::fprintf(stderr, "hedcut-flow-bench: unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  std::string why;
  auto ctx = gpu::GpuContext::create(why);
  if (!ctx) {
    std::fprintf(stderr, "no GPU context: %s\n", why.c_str());
    return 77;
  }
  metrics::KnownMotion known;
  if (!motionPath.empty()) known = metrics::readKnownMotion(motionPath);

  video::VideoReader reader(clip);
  std::vector<cv::Mat> gray;
  video::DecodedFrame f;
  while (static_cast<int>(gray.size()) <= pairs && reader.read(f)) {
    cv::Mat g;
    cv::cvtColor(f.bgr, g, cv::COLOR_BGR2GRAY);
    gray.push_back(g);
  }
  if (gray.size() < 2) {
    std::fprintf(stderr, "%s: fewer than two frames\n", clip.c_str());
    return 1;
  }
  const int margin = 8;
  if (!synthetic.empty()) {
    // The clip's first frame against itself moved by a known map: a turn of DEG degrees
    // and a zoom by SCALE about the centre, then a shift by (DX, DY).
    double dx = 0, dy = 0, angle = 0, scale = 1;
    std::sscanf(synthetic.c_str(), "%lf,%lf,%lf,%lf", &dx, &dy, &angle, &scale);
    cv::Mat moved;
    cv::Mat rot = cv::getRotationMatrix2D(cv::Point2f(0.5f * static_cast<float>(gray[0].cols), 0.5f * static_cast<float>(gray[0].rows)), angle, scale);
    rot.at<double>(0, 2) += dx;
    rot.at<double>(1, 2) += dy;
    const cv::Matx23d M(rot);
    cv::warpAffine(gray[0], moved, rot, gray[0].size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
    const cv::Mat ex = motion::affineBackwardFlow(M, gray[0].size());
    motion::GpuFlow g(gp);
    motion::FlowPyramid a, b;
    g.build(gray[0], a);
    g.build(moved, b);
    const cv::Mat u = g.computeMat(b, a);
    cv::Mat c;
    motion::MotionEstimator(1.0, motion::FlowMethod::DisMediumFull).flow(moved, gray[0], c);
    const cv::Rect inner(24, 24, u.cols - 48, u.rows - 48);
    const cv::Scalar mg = cv::mean(u(inner)), mc = cv::mean(c(inner));
    std::printf("moved by (%.2f, %.2f), %.2f deg, x %.3f: mean flow gpu (%.3f, %.3f), cpu (%.3f, %.3f); "
                "EPE exact gpu %.4f, cpu-medium-full %.4f px\n",
                dx, dy, angle, scale, mg[0], mg[1], mc[0], mc[1], motion::meanEndPointError(u, ex, 24), motion::meanEndPointError(c, ex, 24));
    return 0;
  }
  motion::MotionEstimator farneback(1.0, motion::FlowMethod::Farneback);
  motion::MotionEstimator fine(1.0, motion::FlowMethod::DisFine);
  // The CPU flows compared (--cpu, comma-separated): the warm start's choices.
  std::vector<std::unique_ptr<motion::MotionEstimator>> cpus;
  std::vector<Tally> tallies;
  for (size_t a = 0; a <= cpuList.size();) {
    const size_t comma = std::min(cpuList.find(',', a), cpuList.size());
    const std::string name = cpuList.substr(a, comma - a);
    a = comma + 1;
    if (name.empty()) continue;
    motion::FlowMethod m;
    if (name == "medium-full") m = motion::FlowMethod::DisMediumFull;
    else if (name == "medium") m = motion::FlowMethod::DisMedium;
    else if (name == "fast") m = motion::FlowMethod::DisFast;
    else {
      std::fprintf(stderr, "hedcut-flow-bench: unknown --cpu flow %s\n", name.c_str());
      return 2;
    }
    cpus.push_back(std::make_unique<motion::MotionEstimator>(1.0, m));
    tallies.push_back({"cpu-" + name});
  }
  tallies.push_back({"gpu"});
  motion::GpuFlow gpuFlow(gp);
  gpu::PassTimer timer;
  timer.setSynchronous(true);
  if (timings) gpuFlow.setTimer(&timer);
  motion::FlowPyramid prevPyr, curPyr;
  auto add = [&](Tally& tally, const cv::Mat& flowMat, double ms, size_t t, const cv::Mat& ref, const cv::Mat& fb,
                 const cv::Mat& cur, const cv::Mat& prev, const cv::Mat& exact) {
    if (t > 1) {
      tally.ms += ms;
      ++tally.timed;
    }
    tally.fine += motion::meanEndPointError(flowMat, ref, margin);
    tally.farneback += motion::meanEndPointError(flowMat, fb, margin);
    tally.photo += photometric(cur, prev, flowMat, margin);
    if (!exact.empty()) tally.exact += motion::meanEndPointError(flowMat, exact, margin);
    ++tally.n;
  };
  for (size_t t = 1; t < gray.size(); ++t) {
    const cv::Mat &prev = gray[t - 1], &cur = gray[t];
    cv::Mat ref, fb, exact;
    fine.flow(cur, prev, ref);
    farneback.flow(cur, prev, fb);
    if (!known.sourceToFrame.empty() && t < known.sourceToFrame.size())
      exact = motion::affineBackwardFlow(known.pairMap(t), cur.size());
    for (size_t k = 0; k < cpus.size(); ++k) {
      cv::Mat bc;
      const double t0 = now();
      cpus[k]->flow(cur, prev, bc);
      add(tallies[k], bc, now() - t0, t, ref, fb, cur, prev, exact);
    }
    glFinish();
    const double t0 = now();
    gpuFlow.build(prev, prevPyr);
    gpuFlow.build(cur, curPyr);
    const cv::Mat bg = gpuFlow.computeMat(curPyr, prevPyr);
    add(tallies.back(), bg, now() - t0, t, ref, fb, cur, prev, exact);
  }
  if (timings)
    for (const gpu::PassTime& p : timer.collect())
      std::printf("  %-14s %8.1f ms/flow\n", p.name.c_str(), p.wallMs / static_cast<double>(gray.size() - 1));
  for (const Tally& t : tallies) {
    const double n = t.n, timed = std::max(t.timed, 1);
    if (json)
      std::printf("{\"clip\":\"%s\",\"flow\":\"%s\",\"width\":%d,\"height\":%d,\"pairs\":%d,\"ms\":%.2f,"
                  "\"epe_exact\":%s,\"epe_fine\":%.4f,\"epe_farneback\":%.4f,\"photometric\":%.4f,\"renderer\":\"%s\"}\n",
                  clip.c_str(), t.name.c_str(), gray[0].cols, gray[0].rows, t.n, t.ms / timed,
                  known.sourceToFrame.empty() ? "null" : std::to_string(t.exact / n).c_str(), t.fine / n,
                  t.farneback / n, t.photo / n, ctx->info().renderer.c_str());
    else
      std::printf("%-16s %7.1f ms/flow  EPE exact %s  EPE vs fine %.4f  vs Farneback %.4f px  photometric %.3f\n", t.name.c_str(),
                  t.ms / timed, known.sourceToFrame.empty() ? "-" : std::to_string(t.exact / n).c_str(),
                  t.fine / n, t.farneback / n, t.photo / n);
  }
  return 0;
}
