#include "job/video_job.h"
#include "core/levels.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <future>
#include <optional>
#include <stdexcept>
#include <thread>
#include <variant>

#include "motion/gpu_motion.h"
#include "job/bounded_queue.h"
#include "job/thread_cpu.h"
#include "gpu/context.h"
#include "io/image_io.h"
#include "pipeline/pipeline.h"
#include "motion/motion.h"
#include "video/reader.h"
#include "video/writer.h"

namespace hedcut::job {
namespace {

// --timings groups the threads' CPU time by these names (job/thread_cpu.h); every other
// thread is the GPU thread's or the driver's.
const std::string kDecodeThread = "hedcut-decode", kEncodeThread = "hedcut-encode";

struct FrameWork {
  video::DecodedFrame frame;
  motion::MotionEstimate motion;  // empty for the first frame and after a cut; valid as 8-bit
  cv::Mat gray;                     // --warm-flow gpu: the frame the GPU thread's flow takes
  bool warm = false;
  bool write = true;                // false for warm-up frames
};
struct Rendered {
  cv::Mat gray;
  int64_t pts = 0;
};
struct AudioPacket {
  video::PacketPtr pkt;
};
using Upstream = std::variant<FrameWork, AudioPacket>;
using Downstream = std::variant<Rendered, AudioPacket>;

}  // namespace

std::vector<ParamError> validate(const VideoJobOptions& opt) {
  std::vector<ParamError> errors;
  const auto known = [](const std::vector<std::string>& all, const std::string& v) {
    return std::find(all.begin(), all.end(), v) != all.end();
  };
  if (!known(kWarmFlows, opt.warmFlow)) errors.push_back({"warmFlow", "\"" + opt.warmFlow + "\" is not a flow hedcut knows"});
  if (!known(kWarmMasks, opt.warmMask)) errors.push_back({"warmMask", "\"" + opt.warmMask + "\" is not inverse or flows"});
  if (opt.maxFrames == 0 || opt.maxFrames < -1) errors.push_back({"maxFrames", "a count of frames, or -1 for all"});
  if (!(opt.maxSeconds == -1.0 || (std::isfinite(opt.maxSeconds) && opt.maxSeconds > 0.0)))
    errors.push_back({"maxSeconds", "a positive duration in seconds, or -1 for all"});
  if (opt.outputWidth < 0 || opt.outputHeight < 0 || opt.outputWidth > 65536 || opt.outputHeight > 65536 ||
      (opt.outputWidth > 0) != (opt.outputHeight > 0))
    errors.push_back({"outputWidth", "an output size is a width and a height of 1 to 65536 px, or 0 x 0 for the input's"});
  if (!std::isfinite(opt.startSeconds) || opt.startSeconds < 0.0)
    errors.push_back({"startSeconds", "not a time from the start, in seconds"});
  if (opt.warmupFrames < 0) errors.push_back({"warmupFrames", "a count of frames"});
  if (opt.crf < 0 || opt.crf > 51) errors.push_back({"crf", std::to_string(opt.crf) + " is not in 0 to 51"});
  if (!known(kX264Presets, opt.preset)) errors.push_back({"preset", "\"" + opt.preset + "\" is not a libx264 preset"});
  if (opt.segmentHeadFrames < 0 || opt.segmentTailFrames < 0)
    errors.push_back({opt.segmentHeadFrames < 0 ? "segmentHeadFrames" : "segmentTailFrames", "a count of frames"});
  if (opt.maxPixels == 0) errors.push_back({"maxPixels", "no frame could be read"});
  if (const std::string why = workSpacingProblem(opt.workSpacing); !why.empty()) errors.push_back({"workSpacing", why});
  return errors;
}

void checkVideoJob(const VideoJobOptions& opt, const video::VideoInfo& info) {
  const std::string size = std::to_string(info.width) + "x" + std::to_string(info.height);
  if (static_cast<std::uint64_t>(info.width) * static_cast<std::uint64_t>(info.height) > opt.maxPixels)
    throw video::VideoError(opt.input, size + " exceeds the limit of " + std::to_string(opt.maxPixels) + " pixels a frame",
                            "maxPixels");
  if (const std::string why = gpu::textureLimitReason(info.width, info.height, opt.maxTextureSize); !why.empty())
    throw video::VideoError(opt.input, why);
  if (opt.outputWidth > 0) {
    const std::string out = std::to_string(opt.outputWidth) + "x" + std::to_string(opt.outputHeight);
    if (static_cast<std::uint64_t>(opt.outputWidth) * static_cast<std::uint64_t>(opt.outputHeight) > opt.maxPixels)
      throw video::VideoError(opt.input, "the output size " + out + " exceeds the limit of " +
                                             std::to_string(opt.maxPixels) + " pixels a frame", "maxPixels");
    if (const std::string why = gpu::textureLimitReason(opt.outputWidth, opt.outputHeight, opt.maxTextureSize);
        !why.empty())
      throw video::VideoError(opt.input, "the output size: " + why, "outputWidth");
  }
  // (The CLI checks these as it parses; a library caller may pass anything.)
  if (const auto errors = validate(opt); !errors.empty())
    throw video::VideoError(opt.input, errors.front().reason, errors.front().field);
  if (opt.startSeconds > 0.0 && info.durationSeconds > 0.0 && opt.startSeconds >= info.durationSeconds) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the start, %.3g s, is past the end of the clip (duration %.3g s)", opt.startSeconds,
                  info.durationSeconds);
    throw video::VideoError(opt.input, buf, "startSeconds");
  }
}

video::WriterConfig writerConfig(const VideoJobOptions& opt, const video::VideoReader& reader, bool colour) {
  const video::VideoInfo& info = reader.info();
  video::WriterConfig wc;
  wc.width = opt.outputWidth > 0 ? opt.outputWidth : info.width;
  wc.height = opt.outputHeight > 0 ? opt.outputHeight : info.height;
  wc.timeBase = info.timeBase;
  wc.frameRate = info.frameRate;
  wc.crf = opt.crf;
  wc.preset = opt.preset;
  wc.noBFrames = opt.joinable;
  wc.startSeconds = opt.startSeconds;
  wc.originSeconds = info.startSeconds;
  wc.colorRange = info.colorRange;
  wc.colorPrimaries = info.colorPrimaries;
  wc.colorTransfer = info.colorTransfer;
  wc.colorSpace = info.colorSpace;
  wc.colour = colour;
  wc.ptsOffset = static_cast<int64_t>(std::llround(opt.startSeconds / av_q2d(info.timeBase)));
  if (reader.format()->streams[reader.videoStreamIndex()]->start_time != AV_NOPTS_VALUE)
    wc.ptsOffset += reader.format()->streams[reader.videoStreamIndex()]->start_time;
  return wc;
}

namespace {

// Frames [0, H) to the head file, [H, N − T) to the part, the last T to the tail file:
// the head and tail lossless (x264 at crf 0, Matroska), each file's timestamps from 0.
class SegmentWriter : public video::VideoWriter {
 public:
  SegmentWriter(const VideoJobOptions& opt, const video::WriterConfig& wc, std::function<void(const std::string&)> warn)
      : VideoWriter(opt.output, wc, nullptr, warn), head_(opt.segmentHeadFrames), tail_(opt.segmentTailFrames),
        body_(opt.maxFrames - opt.segmentHeadFrames - opt.segmentTailFrames) {
    video::WriterConfig lossless = wc;
    lossless.crf = 0;
    if (head_ > 0) headWriter_ = std::make_unique<video::VideoWriter>(opt.segmentHeadPath, lossless, nullptr, warn);
    if (tail_ > 0) tailWriter_ = std::make_unique<video::VideoWriter>(opt.segmentTailPath, lossless, nullptr, warn);
  }
  void write(const cv::Mat& frame, int64_t pts) override {
    if (n_ == 0) first_ = pts;
    if (n_ < head_) headWriter_->write(frame, pts);
    else if (n_ < head_ + body_) {
      if (n_ == head_) bodyShift_ = pts - first_;
      VideoWriter::write(frame, pts - bodyShift_);
    } else {
      if (n_ == head_ + body_) tailShift_ = pts - first_;
      tailWriter_->write(frame, pts - tailShift_);
    }
    ++n_;
  }
  void finish() override {
    if (headWriter_ && headWriter_->framesWritten() > 0) headWriter_->finish();
    VideoWriter::finish();
    if (tailWriter_ && tailWriter_->framesWritten() > 0) tailWriter_->finish();
  }

 private:
  int64_t head_, tail_, body_, n_ = 0, first_ = 0, bodyShift_ = 0, tailShift_ = 0;
  std::unique_ptr<video::VideoWriter> headWriter_, tailWriter_;
};

}  // namespace

std::string resolvedWarmFlow(const std::string& choice, const std::string& renderer) {
  if (choice != "auto") return choice;
  return !renderer.empty() && !gpu::isSoftwareRenderer(renderer) ? "gpu" : "medium";
}

VideoJobResult runVideoJob(const VideoJobOptions& options, const PipelineParams& pictureParams,
                           video::VideoReader& reader, const std::atomic<bool>& stop, const VideoJobCallbacks& callbacks,
                           const std::function<void(const Pipeline&, const VideoJobProgress&)>& onFrame,
                           const MakeWriter& makeWriter) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::function<void(const std::string&)> warn = callbacks.warn ? callbacks.warn : [](const std::string&) {};
  VideoJobResult result;
  const video::VideoInfo& info = reader.info();
  const std::string size = std::to_string(info.width) + "x" + std::to_string(info.height);

  checkVideoJob(options, info);
  // A large spacing: the frames are scaled to the working size as they are decoded, and
  // everything up to the drawing runs there (the flow, the warm start, the passes); the
  // frames are drawn at the output size, the input's unless another is asked for.
  const WorkingSize work = workingSize(pictureParams, info.width, info.height, options.workSpacing);
  VideoJobOptions opt = options;
  if (work.reduced() && opt.outputWidth == 0) {
    opt.outputWidth = info.width;
    opt.outputHeight = info.height;
  }
  const PipelineParams params = workingParams(pictureParams, work, options.workSpacing);
  // DIS needs a few patches' worth of pixels at its coarsest level; smaller frames
  // would stop in an OpenCV assertion.
  const bool tooSmallForFlow = std::min(work.width, work.height) < kMinFlowSide;
  const bool cold = opt.cold || tooSmallForFlow;
  if (tooSmallForFlow && !opt.cold)
    warn(opt.input + ": " + size +
         (work.reduced() ? " (at its working size, " + std::to_string(work.width) + "x" + std::to_string(work.height) + ")"
                         : std::string()) +
         " is too small for the optical flow (" + std::to_string(kMinFlowSide) +
         " px a side or more); every frame runs cold");

  // Warm-up frames start that many frame durations before the segment.
  double readFrom = opt.startSeconds;
  const double rate = av_q2d(info.frameRate);
  if (opt.warmupFrames > 0 && rate > 0) readFrom = std::max(0.0, opt.startSeconds - opt.warmupFrames / rate);
  reader.seek(readFrom);
  result.framesExpected = info.frameCountEstimate;
  if (opt.maxFrames >= 0 && (result.framesExpected == 0 || opt.maxFrames < result.framesExpected))
    result.framesExpected = opt.maxFrames;
  if (opt.maxSeconds > 0.0 && rate > 0) {
    const auto inTime = static_cast<int64_t>(std::ceil(opt.maxSeconds * rate - 1e-6));
    if (result.framesExpected == 0 || inTime < result.framesExpected) result.framesExpected = inTime;
  }

  video::WriterConfig wc = writerConfig(opt, reader, params.colourOutput());
  wc.ink = params.ink;
  wc.paper = params.paper;
  if (params.style == Style::Mosaic && io::lowerExtension(opt.output) == ".gif")
    throw video::VideoError(opt.output, "a GIF holds 256 colours, and the mosaic style's tiles take any colour (use .mp4, "
                                        ".mkv or PNG frames)");
  // No output name: the frames go to onFrame alone (vector frames, written there).
  // A segment of a plan with fades (hedcut run-segment): its first and last frames go to
  // files of their own, for the join's cross-fades.
  const bool split = opt.segmentHeadFrames > 0 || opt.segmentTailFrames > 0;
  // The encoder's own threads (x264's) start as the writer opens it, here: they take the
  // encode thread's name for as long, so that --timings counts them with it.
  const std::string callerName = thisThreadName();
  nameThisThread(kEncodeThread);
  const std::unique_ptr<video::VideoWriter> writerPtr =
      opt.output.empty()     ? nullptr
      : split                ? std::make_unique<SegmentWriter>(opt, wc, warn)
      : makeWriter           ? makeWriter(opt.output, wc, opt.noAudio ? nullptr : &reader, warn)
                             : std::make_unique<video::VideoWriter>(opt.output, wc, opt.noAudio ? nullptr : &reader, warn);
  nameThisThread(callerName);
  video::VideoWriter* writer = writerPtr.get();

  const size_t depth = static_cast<size_t>(std::max(opt.queueDepth, 1));
  BoundedQueue<Upstream> up(depth);
  BoundedQueue<Downstream> down(depth);
  std::exception_ptr decodeError, encodeError;
  double decodeMs = 0.0, flowMs = 0.0, encodeMs = 0.0;
  std::atomic<bool> failed{false};  // no rename into place after an error
  // --timings: the decoder, done reading, stays until the GPU loop has taken its last CPU
  // sample, so that its CPU time (the flow's) is still there to read.
  std::promise<void> gpuLoopDone;
  std::shared_future<void> gpuLoopDoneFuture = gpuLoopDone.get_future().share();

  // --warm-flow gpu: the flow is computed on the GPU thread (motion::GpuMotion), from the
  // gray frames the decoder passes on. auto takes it on a real GPU; on a software
  // renderer the GPU's flow runs on the CPU, slower than the CPU's own.
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const std::string flowName = resolvedWarmFlow(opt.warmFlow, renderer ? renderer : "");
  const bool gpuFlow = flowName == "gpu";
  if (!cold) result.warmFlow = flowName;
  int64_t gpuCuts = 0;  // scene cuts the GPU thread found (too few valid pixels)

  // Decode and optical flow.
  std::thread decoder([&] {
    // Named, so that --timings counts this thread's CPU time (the flow's, with the OpenCV
    // workers it starts) apart from the GPU thread's and the encoder's.
    nameThisThread(kDecodeThread);
    try {
      if (!opt.noAudio) reader.setOtherPacketSink([&](const AVPacket& p) {
        video::PacketPtr c(av_packet_clone(&p));
        if (c) up.push(AudioPacket{std::move(c)});
      });
      // fast-half: frames halfFlowFromWidth wide or more get their flow at half
      // resolution (a quarter of the work), but its errors move a kept grid with them; the
      // medium preset's own half-resolution end, upsampled, keeps the suite's coherence
      // judged by a flow of another family (docs/video.md item 1).
      motion::MotionEstimator motion(flowName == "fast-half" && work.width >= opt.halfFlowFromWidth ? 0.5 : 1.0,
                                       flowName == "medium"        ? motion::FlowMethod::DisMedium
                                       : flowName == "medium-full" ? motion::FlowMethod::DisMediumFull
                                                                       : motion::FlowMethod::DisFast);
      motion.setOutsideReach(params.edgeReach * static_cast<float>(params.spacing));
      motion.setForwardByInversion(opt.warmMask == "inverse");
      using clk = std::chrono::steady_clock;
      cv::Mat prevGray;
      int64_t written = 0;
      bool sizeChangeSaid = false;
      int64_t jumpsSaid = 0;
      video::DecodedFrame f;
      for (;;) {
        if (stop.load()) break;
        const auto r0 = clk::now();
        if (!reader.read(f)) break;
        if (work.reduced()) {
          cv::Mat small;
          cv::resize(f.bgr, small, cv::Size(work.width, work.height), 0, 0, cv::INTER_AREA);
          f.bgr = small;
        }
        const auto r1 = clk::now();
        decodeMs += std::chrono::duration<double, std::milli>(r1 - r0).count();
        FrameWork w;
        w.write = f.seconds + 1e-9 >= opt.startSeconds;
        if (w.write && opt.maxFrames >= 0 && written >= opt.maxFrames) break;
        if (w.write && opt.maxSeconds > 0.0 && f.seconds + 1e-9 >= opt.startSeconds + opt.maxSeconds) break;
        cv::Mat gray;
        cv::cvtColor(f.bgr, gray, cv::COLOR_BGR2GRAY);
        if (!cold && !prevGray.empty()) {
          // With the GPU's flow, the flow and its share of valid pixels come on the GPU
          // thread; here only the histogram's half of the cut test (the share counted whole).
          double validShare = 1.0;
          if (!gpuFlow) {
            const auto f0 = clk::now();
            w.motion = motion.estimate(prevGray, gray);
            flowMs += std::chrono::duration<double, std::milli>(clk::now() - f0).count();
            // The forward flow served the mask alone, and the mask is 0 or 1: the queue
            // holds neither as floats for each frame waiting in it (docs/benchmarks.md,
            // memory).
            w.motion.forward.release();
            w.motion.valid.convertTo(w.motion.valid, CV_8U);
            validShare = w.motion.validFraction;
          }
          w.warm = !motion::isSceneCut(prevGray, gray, validShare);
          if (!w.warm) ++result.sceneCuts;
        }
        if (gpuFlow && !cold) w.gray = gray;
        prevGray = gray;
        if (reader.timestampJumps() > jumpsSaid) {
          // Said as it happens, once a jump: a spliced stream, whose parts each start their
          // own clock.
          jumpsSaid = reader.timestampJumps();
          warn(opt.input + ": the timestamps go back at frame " + std::to_string(f.index + 1) +
               " (streams spliced together?); the frames from there on follow the last one at the frame rate");
        }
        if (reader.resizedFrames() > 0 && !sizeChangeSaid) {
          sizeChangeSaid = true;
          warn(opt.input + ": the frame size changes at frame " + std::to_string(f.index + 1) + "; scaled to the first, " +
               size);
        }
        w.frame = std::move(f);
        f = {};
        if (w.write) ++written;
        if (!up.push(std::move(w))) break;
      }
      result.corruptPackets = reader.corruptPackets();
      result.truncated = reader.truncated();
    } catch (...) {
      decodeError = std::current_exception();
      failed.store(true);
    }
    up.close();
    if (opt.timings) gpuLoopDoneFuture.wait();
  });

  // Encode and mux.
  std::thread encoder([&] {
    nameThisThread(kEncodeThread);
    try {
      while (auto item = down.pop()) {
        if (!writer) continue;  // (audio packets, with nothing to mux them into)
        if (auto* r = std::get_if<Rendered>(&*item)) {
          const auto e0 = std::chrono::steady_clock::now();
          writer->write(r->gray, r->pts);
          encodeMs += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - e0).count();
        }
        else writer->writeOtherPacket(*std::get<AudioPacket>(*item).pkt);
      }
      // Stopped before any frame: nothing is renamed, and an existing output stays as it
      // was (the temporary is removed with the writer). With no frame and no stop,
      // finish() reports the empty run as an error.
      if (writer && !failed.load() && !(stop.load() && writer->framesWritten() == 0)) writer->finish();
    } catch (...) {
      encodeError = std::current_exception();
      failed.store(true);
    }
    // Whatever ended the loop, nothing more can be written: the GPU thread's next push
    // fails, and it closes the decoder's queue in turn.
    down.close();
  });

  // The GPU pipeline, on this thread.
  std::exception_ptr gpuError;
  try {
    Pipeline pipeline(params);
    pipeline.setSynchronousTiming(opt.timings);
    // --timings: each pass's CPU time, that of this thread and of the driver's (a software
    // renderer's work is theirs; none on a real GPU), and every thread's over the frames
    // measured.
    std::vector<pid_t> gpuThreads;
    if (opt.timings) {
      gpuThreads = threadsNotNamed({kDecodeThread, kEncodeThread});
      pipeline.setCpuClock([&gpuThreads] { return threadCpuMs(gpuThreads); });
    }
    std::vector<std::pair<std::string, double>> cpuFirst, cpuLast;
    std::chrono::steady_clock::time_point cpuFirstAt, cpuLastAt;
    std::optional<motion::GpuMotion> gpuMotion;
    gpu::PassTimer flowTimer;
    if (gpuFlow && !cold) {
      gpuMotion.emplace(motion::GpuFlowParams{}, params.edgeReach * static_cast<float>(params.spacing),
                        opt.warmMask == "inverse");
      flowTimer.setSynchronous(opt.timings);
      if (opt.timings) flowTimer.setCpuClock([&gpuThreads] { return threadCpuMs(gpuThreads); });
      if (opt.timings) gpuMotion->setTimer(&flowTimer);
    }
    // Per pass: milliseconds summed over the first two frames, and over the rest.
    struct Sums {
      double wall[2] = {0.0, 0.0}, cpu[2] = {0.0, 0.0};
    };
    std::vector<std::pair<std::string, Sums>> passSum;
    int64_t framesRun = 0;
    int64_t done = 0;
    while (auto item = up.pop()) {
      if (auto* a = std::get_if<AudioPacket>(&*item)) {
        if (!down.push(std::move(*a))) break;
        continue;
      }
      FrameWork& w = std::get<FrameWork>(*item);
      Pipeline::Motion m;
      if (gpuMotion) {
        if (!w.warm) gpuMotion->forget();
        const bool paired = gpuMotion->next(w.gray);
        if (paired && gpuMotion->validFraction() < motion::kMinValidShare) {
          w.warm = false;
          ++gpuCuts;
        }
        w.warm = w.warm && paired;
        m.backwardTexture = &gpuMotion->backward();
        m.validTexture = &gpuMotion->valid();
      } else if (w.warm) {
        m.backwardFlow = w.motion.backward;
        w.motion.valid.convertTo(m.valid, CV_32F);
        m.largest = w.motion.largest;
      }
      if (!w.warm) pipeline.dropPrevious();
      const cv::Mat out = pipeline.runFrame(w.frame.bgr, w.warm ? &m : nullptr);
      if (opt.timings && w.warm) {
        const detail::RefineShares s = pipeline.refineShares();
        result.refinedShare += s.flagged;
        result.matchedShare += s.matched;
        result.rowShare += s.rows;
        const detail::CarryShares c = pipeline.carryShares();
        result.carryChangedShare += c.changed;
        result.carryComputedShare += c.computed;
        result.latticeKeptFrames += c.latticeKept ? 1 : 0;
        result.carryRefusedFrames += c.refused ? 1 : 0;
        result.keptFrames += c.frameKept ? 1 : 0;
        ++result.warmFrames;
      }
      // The first frame (cold) and the second (the first warm one) include the driver's
      // shader compilation, which llvmpipe does at a program's first dispatch and which
      // would inflate a short clip's means: they are left out when there are more.
      const bool compiles = framesRun < 2;
      ++framesRun;
      std::vector<gpu::PassTime> times = flowTimer.collect();
      for (auto& t : pipeline.takeTimings()) times.push_back(std::move(t));
      for (const auto& t : times) {
        auto it = std::find_if(passSum.begin(), passSum.end(), [&](const auto& e) { return e.first == t.name; });
        if (it == passSum.end()) it = passSum.insert(passSum.end(), {t.name, Sums{}});
        it->second.wall[compiles ? 0 : 1] += t.wallMs;
        it->second.cpu[compiles ? 0 : 1] += t.cpuMs;
      }
      // Every thread's CPU time over the frames the means are taken over.
      if (opt.timings && framesRun >= 2) {
        (framesRun == 2 ? cpuFirst : cpuLast) = threadCpuByPrefix({kDecodeThread, kEncodeThread}, "gpu");
        (framesRun == 2 ? cpuFirstAt : cpuLastAt) = std::chrono::steady_clock::now();
      }
      if (!w.write) continue;
      if (writer) {
        cv::Mat drawn = out;
        if (opt.outputWidth > 0 && (opt.outputWidth != out.cols || opt.outputHeight != out.rows)) {
          if (opt.outputWidth > out.cols || opt.outputHeight > out.rows) drawn = pipeline.renderAt(opt.outputWidth, opt.outputHeight);
          else cv::resize(out, drawn, cv::Size(opt.outputWidth, opt.outputHeight), 0, 0, cv::INTER_AREA);
        }
        if (!down.push(Rendered{io::toOutput(drawn, params), w.frame.pts})) break;
      }
      ++done;
      const VideoJobProgress progress{done, result.framesExpected,
                                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                                      w.warm, done == 1 ? core::darkShare(w.frame.bgr) : -1.0};
      if (callbacks.progress) callbacks.progress(progress);
      if (onFrame) onFrame(pipeline, progress);
    }
    result.framesWritten = done;
    if (result.warmFrames > 0)
      for (double* s : {&result.refinedShare, &result.matchedShare, &result.rowShare, &result.carryChangedShare,
                        &result.carryComputedShare})
        *s /= static_cast<double>(result.warmFrames);
    if (opt.timings && framesRun > 0) {
      const bool later = framesRun > 2;
      const double n = static_cast<double>(later ? framesRun - 2 : framesRun);
      for (const auto& [name, s] : passSum) {
        result.meanMs.emplace_back(name, s.wall[later ? 1 : 0] / n);
        result.meanCpuMs.emplace_back(name, s.cpu[later ? 1 : 0] / n);
      }
    }
    if (opt.timings && framesRun > 2 && !cpuLast.empty()) {
      const double n = static_cast<double>(framesRun - 2);
      for (const auto& last : cpuLast) {
        auto it = std::find_if(cpuFirst.begin(), cpuFirst.end(), [&](const auto& e) { return e.first == last.first; });
        result.threadCpuMs.emplace_back(last.first, (last.second - (it == cpuFirst.end() ? 0.0 : it->second)) / n);
      }
      result.measuredWallMs = std::chrono::duration<double, std::milli>(cpuLastAt - cpuFirstAt).count() / n;
    }
  } catch (...) {
    gpuError = std::current_exception();
    failed.store(true);
  }
  // Every way out of the GPU loop (the end, an error here, the encoder gone) closes both
  // queues, so a decoder blocked on a full queue and an encoder waiting on an empty one
  // both wake and end: an encoder that failed used to leave the decoder waiting forever.
  up.close();
  down.close();
  gpuLoopDone.set_value();
  decoder.join();
  encoder.join();
  result.sceneCuts += gpuCuts;
  if (gpuError) std::rethrow_exception(gpuError);
  if (decodeError) std::rethrow_exception(decodeError);
  if (encodeError) std::rethrow_exception(encodeError);
  if (opt.timings && result.framesWritten > 0) {
    const double n = static_cast<double>(result.framesWritten);
    result.meanMs.emplace_back("decode (thread)", decodeMs / n);
    if (!gpuFlow) result.meanMs.emplace_back("flow (thread)", flowMs / n);
    result.meanMs.emplace_back("encode (thread)", encodeMs / n);
  }
  result.interrupted = stop.load();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace hedcut::job

namespace hedcut::job {

VideoJobResult convertVideo(const VideoJobOptions& options, const PipelineParams& params,
                            const std::atomic<bool>& stop, const VideoJobCallbacks& callbacks) {
  video::VideoReader reader(options.input);  // bad input is told before any GPU work
  checkVideoJob(options, reader.info());
  std::string why;
  std::optional<gpu::GpuContext> ctx = gpu::GpuContext::create(why);
  if (!ctx) throw GpuUnavailable("no GPU context: " + why);
  VideoJobOptions o = options;
  o.maxTextureSize = ctx->info().maxTextureSize;
  try {
    return runVideoJob(o, params, reader, stop, callbacks);
  } catch (const gpu::GlError& e) {
    throw GpuUnavailable(e.what());
  }
}

}  // namespace hedcut::job
