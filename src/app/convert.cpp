#include "app/convert.h"

#include "core/levels.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <future>
#include <map>

#include <unistd.h>

#include "app/console.h"
#include "io/image_io.h"
#include "io/sequence_name.h"
#include "io/temp_name.h"
#include "job/video_job.h"
#include "pipeline/pipeline.h"
#include "video/av.h"
#include "video/reader.h"

namespace hedcut::app {
namespace {

namespace fs = std::filesystem;

bool isStill(const std::string& in) { return in == "-" || io::isStillImagePath(in); }

// Each pen-down is taken to cost this long besides its moves: the pen lifted and lowered
// (a plotter's servo; --pen-speed's estimate says it).
constexpr double kPenLiftSeconds = 0.25;

// What the plotter's ordering saved: each group's pen-up travel, then the plot's
// pen-downs, pen-down length and pen-up travel before and after the joins and the order,
// in output pixels, or in centimetres on paper when a print size is given; with a pen
// speed (mm/s), the plot's time.
void reportPlot(const still::PlotReport& plot, const still::ResolvedSize& size, int inW, double penSpeed) {
  if (logLevel() < LogLevel::Info) return;
  if (plot.ink)
    std::fprintf(stderr, "  ink: %.0f %% of the dark areas (tone below 0.25, %.0f %% of the picture) inked by the pen%s\n",
                 100.0 * plot.ink->dark, 100.0 * plot.ink->area,
                 plot.inkTrim < 1.0 ? (" (dark shapes trimmed to " + std::to_string(static_cast<int>(std::lround(100.0 * plot.inkTrim))) +
                                       " % by --max-ink)").c_str()
                                    : "");
  const auto& travel = plot.travel;
  if (travel.empty()) return;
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
  const vector::PenStats &b = plot.before, &a = plot.after;
  std::fprintf(stderr, "  plot: %zu pen-downs -> %zu (strokes joined where they meet), drawn %s -> %s, moved %s -> %s\n",
               b.penDowns, a.penDowns, length(b.downLength).c_str(), length(a.downLength).c_str(),
               length(b.upTravel).c_str(), length(a.upTravel).c_str());
  if (penSpeed > 0 && size.widthMm > 0) {
    const double mmPerPx = size.widthMm / inW;
    auto seconds = [&](const vector::PenStats& s) {
      return (s.downLength + s.upTravel) * mmPerPx / penSpeed + static_cast<double>(s.penDowns) * kPenLiftSeconds;
    };
    auto hours = [](double s) {
      char buf[32];
      const long t = std::lround(s);
      std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
      return std::string(buf);
    };
    std::fprintf(stderr, "  plot time at %g mm/s (and %.2f s a pen-down): %s -> %s\n", penSpeed, kPenLiftSeconds,
                 hours(seconds(b)).c_str(), hours(seconds(a)).c_str());
  }
}

// A clip's closing lines: the count and rate, then with --timings each pass, the threads'
// CPU and the shares of the grid refined and of the picture carried.
void reportClip(const job::VideoJobResult& r, const job::VideoJobOptions& job, float carryTolerance) {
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
  if (r.warmFrames > 0 && carryTolerance > 0.0f)
    std::fprintf(stderr,
                 "  the tone changed in %.1f %% of the 16 x 16 blocks; the line passes computed %.1f %% and carried "
                 "the rest; %lld frames kept the MBA lattice, %lld computed every block (the gradient's maximum "
                 "moved), %lld were kept whole (nothing changed or moved)\n",
                 100.0 * r.carryChangedShare, 100.0 * r.carryComputedShare, static_cast<long long>(r.latticeKeptFrames),
                 static_cast<long long>(r.carryRefusedFrames), static_cast<long long>(r.keptFrames));
}

// The option an error about the output size as a whole names: the first of them given.
std::string sizeOptionOf(const still::OutputSizeOptions& size) {
  return size.width > 0 ? "--width" : size.height > 0 ? "--height" : !size.printSize.empty() ? "--print-size" : "--dpi";
}

int interruptedBeforeFirstFrame(const std::string& out) {
  if (logLevel() >= LogLevel::Error)
    std::fprintf(stderr, "hedcut: interrupted before the first frame; %s left as it was\n", out.c_str());
  return 130;
}

}  // namespace

int listJobs(const RunOptions& o, std::vector<Job>& jobs, bool& batch) {
  const auto& inputs = o.inputs;
  const std::string& output = o.output;
  std::error_code ec;
  batch = inputs.size() > 1 || fs::is_directory(inputs[0], ec);
  if (!batch) {
    jobs.push_back({inputs[0], output});
    return 0;
  }
  if (output == "-") return fail("--output", "a batch cannot go to stdout; give a folder", 2);
  if (!fs::is_directory(output, ec)) {
    if (output.back() != '/')
      return fail(output, std::string(inputs.size() > 1 ? "several inputs need" : "a folder of inputs needs") +
                              " an output folder (end it with / to create it)", 2);
    fs::create_directories(output, ec);
    if (ec) return fail(output, "cannot create folder: " + ec.message());
  }
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (!fs::is_directory(in, ec)) {
      files.push_back(in);
      continue;
    }
    // A folder's stills and clips, sorted, not recursive. An entry the file system fails
    // on (a symbolic-link loop, a vanished file, no permission) is said and passed over:
    // the rest of the folder is still converted.
    std::vector<std::string> found;
    fs::directory_iterator it(in, ec), end;
    if (ec) warnLine(in + ": cannot read the folder: " + ec.message());
    for (; !ec && it != end; it.increment(ec)) {
      const std::string path = it->path().string();
      std::error_code entryEc;
      const bool regular = it->is_regular_file(entryEc);
      if (entryEc) {
        warnLine(path + ": passed over: " + entryEc.message());
        continue;
      }
      if (regular && (isStill(path) || job::isVideoPath(path))) found.push_back(path);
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
    const fs::path p(in);
    return (fs::path(output) / ((whole ? p.filename() : p.stem()).string() + "." + (isStill(in) ? o.stillsAs : o.clipsAs)))
        .string();
  };
  std::map<std::string, int> uses;
  for (const auto& in : files) ++uses[named(in, false)];
  std::map<std::string, std::string> taken;
  for (const auto& in : files) {
    const std::string out = named(in, uses[named(in, false)] > 1);
    if (const auto [it, fresh] = taken.emplace(out, in); !fresh)
      return fail(out, "both " + it->second + " and " + in + " would be written here; convert them apart", 2);
    jobs.push_back({in, out});
  }
  if (jobs.empty()) return fail(inputs[0], "no inputs to convert", 1);
  return 0;
}

int checkParams(const std::vector<BoundOption>& bound, const PipelineParams& params) {
  for (const auto& e : validate(params)) return fail(optionNamed(bound, e.field), e.reason, 2);
  return 0;
}

int checkOptions(const std::vector<BoundOption>& bound, const RunOptions& o, const std::vector<Job>& jobs, bool batch) {
  // Options of the other kind of input are refused rather than silently ignored (in a
  // batch: when no input is of the kind they apply to). What each option applies to is
  // its row's (app/option_table.h).
  const bool anyVideo = std::any_of(jobs.begin(), jobs.end(), [&](const Job& j) { return !isStill(j.input); });
  const bool anyStill = std::any_of(jobs.begin(), jobs.end(), [&](const Job& j) { return isStill(j.input); });
  const std::string which = batch ? std::string("every input") : jobs.front().input;
  for (const auto& b : bound) {
    if (b.option->count() == 0) continue;
    const std::string name = b.option->get_name(false, false);
    if (b.applies == kVideo && !anyVideo) return fail(name, "applies to video only, and " + which + " is a still image", 2);
    if (b.applies == kStill && !anyStill) return fail(name, "applies to stills only, and " + which + " is a video", 2);
  }
  // One output's own extension says its type.
  for (const auto& b : bound)
    if (const std::string name = b.option->get_name(false, false);
        !batch && b.option->count() > 0 && (name == "--stills-as" || name == "--clips-as"))
      return fail(name,
                  "names the types of a batch's outputs (a folder, or several inputs, into -o DIR/); " + jobs.front().output +
                      " takes the type of its own extension",
                  2);
  // The output size and the plotter's options, against the outputs they apply to.
  const bool anyVector = std::any_of(jobs.begin(), jobs.end(), [&](const Job& j) { return io::isVectorPath(j.output); });
  const bool sizeGiven = o.size.width > 0 || o.size.height > 0 || o.size.dpi > 0 || !o.size.printSize.empty();
  for (const auto& b : bound)
    if (b.applies == kVector && b.option->count() > 0 && !anyVector)
      return fail(b.option->get_name(false, false), "applies to SVG and PDF output only", 2);
  if (o.penSpeed > 0 && o.size.printSize.empty() && o.size.page.empty())
    return fail("--pen-speed", "needs a print size or a page (--print-size, --page): the plot's length in mm", 2);
  if (o.penSpeed > 0 && !o.plotOrder) return fail("--pen-speed", "is read with --plot-order, which counts the plot", 2);
  if (!o.layers.empty() && !layersNamed(o.layers))
    return fail("--layers", "'" + o.layers + "' is not a comma list of paper, dots, hatching and lines", 2);
  if ((o.dotStyle == "spiral" || o.dotStyle == "hatch") && o.size.penWidth.empty())
    return fail("--dot-style", o.dotStyle + " draws dots with a pen: give its width (--pen-width)", 2);
  if (o.params.style == Style::Tsp)
    for (const Job& j : jobs)
      if (!io::isVectorPath(j.output))
        return fail("--style", "tsp draws the dots as a pen's one line: it needs an SVG or PDF output, and " + j.output + " is not", 2);
  if (sizeGiven && o.params.style == Style::Mosaic)
    return fail("--style", "mosaic is drawn at the input's size only (no --width, --height or --print-size)", 2);
  // One line per bad size option, before any work (each input's own size is checked again
  // when it is read).
  try {
    if (sizeGiven || !o.size.penWidth.empty() || !o.size.page.empty() || !o.size.margin.empty() || o.size.landscape) {
      const auto r = still::resolveOutputSize(100, 100, o.size, anyVector);
      still::penWidthInputPx(o.size, r, 100);
    }
  } catch (const still::OutputSizeError& e) {
    return fail(optionNamed(bound, e.field), e.what(), 2);
  }
  if (batch && !o.debugDir.empty()) return fail("--debug-dir", "takes one still, not a batch", 2);
  // No paper: only outputs that hold transparency, or have no paper to leave out.
  if (o.params.paperNone) {
    if (o.params.style == Style::Mosaic) return fail("--paper", "none draws the hedcut style only, not --style mosaic", 2);
    for (const Job& j : jobs) {
      const std::string ext = io::lowerExtension(j.output);
      if (ext == ".jpg" || ext == ".jpeg")
        return fail("--paper", "none needs a PNG, TIFF, SVG or PDF output: " + j.output + " is a JPEG, which holds no transparency", 2);
      if (!isStill(j.input) && !io::isVectorPath(j.output))
        return fail("--paper", "none needs a clip's SVG or PDF frames: its video and picture frames are drawn on paper", 2);
    }
  }
  return 0;
}

Conversion::Conversion(const RunOptions& options, const std::vector<BoundOption>& bound, bool batch)
    : o_(options), bound_(bound), batch_(batch) {}

bool Conversion::gpu() {
  if (!ctx_ && !gpuTried_) ctx_ = gpu::GpuContext::create(gpuWhy_);
  gpuTried_ = true;
  return ctx_.has_value();
}

// The parameters for an input of this size: --dots-across sets its spacing.
PipelineParams Conversion::paramsFor(int width, int height) const { return paramsForPicture(o_, width, height); }

int Conversion::run(const Job& job) {
  const std::string &in = job.input, &out = job.output;
  return guarded(in, [&]() -> int {
    // Nothing lost: never the input, never an existing file without -y, never two runs
    // writing one output at once, and a killed run's temporary of this output cleared
    // once its process is gone.
    // A file whose name makes it neither a still nor a clip is opened first, so that a
    // text file is told as what it is rather than by what its output is. (Not a pipe:
    // what a probe reads from it would be lost to the run.)
    std::error_code kindEc;
    if (!isStill(in) && !io::isSequencePattern(in) && !job::isVideoPath(in) && fs::is_regular_file(in, kindEc)) {
      static const std::string unreadable = "cannot open as video: ";
      std::string why;
      try {
        video::VideoReader probe(in, 0.0, &stopRequested());
      } catch (const video::VideoError& e) {
        const std::string what = e.what();
        if (what.rfind(unreadable, 0) != 0) throw;  // libav reads it, and says what is wrong
        why = what.substr(unreadable.size());
      }
      if (!why.empty())
        return fail(in, "is neither a picture (PNG, JPEG, BMP, TIFF, WebP, PNM) nor a video libav can read (" + why + ")");
    }
    io::SequenceFolder folder(out);
    if (const std::error_code& ec = folder.error(); ec)
      return fail(fs::path(out).parent_path().string(), "cannot make the folder for the frames: " + ec.message());
    std::optional<io::OutputLock> lock;
    if (out != "-") {
      lock.emplace(out);
      if (lock->contended())
        return fail(out, "another hedcut run is writing it" +
                             (lock->holder().empty() ? std::string() : " (pid " + lock->holder() + ")") +
                             "; wait for it, or choose another output");
      const bool sequenceOut = io::isSequencePattern(out);
      const std::string firstOut = sequenceOut ? io::sequenceFrame(out, 1) : out;
      if (out == in || io::sameFile(in, firstOut)) return fail(out, "is the input; choose another output name", 2);
      // A sequence would replace every frame file already under its pattern, not only
      // the first: -n and the default keep them all.
      const std::string existing = io::existingOutput(out);
      if (!existing.empty() && !o_.overwrite)
        return fail(existing, o_.noOverwrite ? "exists, and -n never replaces it" : "exists (-y replaces it)");
      if (!sequenceOut) io::removeStaleTemporaries(out);
      // A segment's head and tail files (run-segment's) have temporaries of their own.
      for (const std::string* side : {&o_.video.segmentHeadPath, &o_.video.segmentTailPath})
        if (!side->empty()) io::removeStaleTemporaries(*side);
    }
    return isStill(in) ? runStill(in, out) : runVideo(in, out);
  }, [this](const std::string& field) { return optionNamed(bound_, field); });
}

int Conversion::runVideo(const std::string& in, const std::string& out) {
  // Video: frames streamed through libav (video/), warm-started frame to frame.
  if (io::isStillImagePath(out) || out == "-")
    return fail(out, "a video input needs a video output (.mp4, .mkv, .gif, or frames/%04d.png)", 2);
  // Vector frames: one file per frame, written on the GPU thread as each is drawn (the
  // image2 muxer would write PNG data under any name).
  const bool vectorFrames = io::isVectorPath(out);
  if (vectorFrames && !io::isSequencePattern(out))
    return fail(out, "a clip's SVG or PDF frames need a numbered name, such as frames/%04d.svg", 2);
  if (io::isSequencePattern(out) && !vectorFrames && !io::isRasterOutputPath(out))
    return fail(out, "a clip's frames are written as " + io::rasterOutputList() + " pictures or .svg, .pdf vectors, not " +
                         io::lowerExtension(out), 2);
  if (vectorFrames && o_.params.style == Style::Mosaic)
    return fail(out, "SVG and PDF output draw the hedcut style only, not --style mosaic", 2);
  // Graceful while this clip runs, whatever way it ends: a clip that fails must not leave
  // the next input's first signal swallowed.
  GracefulStop graceful;
  job::VideoJobOptions job = o_.video;
  job.input = in;
  job.output = vectorFrames ? std::string() : out;
  job.timings = o_.timings;
  job.maxPixels = o_.maxPixels;
  // Bad input is told before any GPU work. A pipe or FIFO whose writer stalls is waited
  // on only until a signal asks to stop (video/reader.h).
  std::optional<video::VideoReader> opened;
  try {
    opened.emplace(in, 0.0, &stopRequested());
  } catch (const video::VideoError&) {
    if (!stopRequested().load()) throw;
    return interruptedBeforeFirstFrame(out);
  }
  video::VideoReader& reader = *opened;
  const video::VideoInfo& info = reader.info();
  if (!info.hdr.empty() && !job.quiet)
    std::fprintf(stderr, "hedcut: %s: HDR (%s): mapped to SDR BT.709 as it is read, and written as SDR\n", in.c_str(),
                 info.hdr.c_str());
  if (const AVRational sar = info.sampleAspect; sar.num != sar.den && !job.quiet)
    std::fprintf(stderr, "hedcut: %s: its pixels are %d:%d, not square: drawn at the display size, %d x %d\n",
                 in.c_str(), sar.num, sar.den, info.width, info.height);
  try {
    sizeClip(o_, job, info.width, info.height);
  } catch (const still::OutputSizeError& e) {
    return fail(optionNamed(bound_, e.field), e.what(), 2);
  }
  job::checkVideoJob(job, info);
  if (!gpu()) return fail("GPU", gpuWhy_);
  job.maxTextureSize = ctx_->info().maxTextureSize;
  // The progress line: a client of the job's callback, redrawn four times a second on a
  // terminal, a line every five seconds into a log, or (--progress frames) a line for
  // every frame, which a program (or a test) can follow.
  const bool perFrame = o_.progress == "frames";
  const bool tty = !perFrame && ::isatty(2);
  double lastReport = -1e9;
  job::VideoJobCallbacks cb;
  cb.warn = warnLine;
  if (!job.quiet)
    cb.progress = [&](const job::VideoJobProgress& p) {
      if (p.darkShare >= 0.0) darkHint(in, p.darkShare, o_.params);
      if (!perFrame && p.elapsedSeconds - lastReport < (tty ? 0.25 : 5.0)) return;
      lastReport = p.elapsedSeconds;
      const double fps = static_cast<double>(p.done) / std::max(p.elapsedSeconds, 1e-9);
      const double eta = p.total > 0 ? static_cast<double>(p.total - p.done) / fps : NAN;
      std::fprintf(stderr, "%sframe %lld/%s  %.2f fps  ETA %s%s", tty ? "\r" : "", static_cast<long long>(p.done),
                   p.total > 0 ? std::to_string(p.total).c_str() : "?", fps, clockText(eta).c_str(), tty ? "   " : "\n");
      if (perFrame) std::fflush(stderr);
    };
  const PipelineParams clipParams = paramsFor(info.width, info.height);
  const still::VectorOptions shapes = vectorOptionsOf(o_);
  std::function<void(const Pipeline&, const job::VideoJobProgress&)> onFrame;
  if (vectorFrames)
    onFrame = [&](const Pipeline& pl, const job::VideoJobProgress& p) {
      const auto plot = still::writeVector(pl, clipParams, io::sequenceFrame(out, static_cast<long long>(p.done)),
                                             info.width, info.height, o_.size, shapes);
      if (p.done == 1)
        reportPlot(plot, still::resolveOutputSize(info.width, info.height, o_.size, true), info.width, o_.penSpeed);
    };
  const auto r = job::runVideoJob(job, clipParams, reader, stopRequested(), cb, onFrame);
  if (!job.quiet && tty && lastReport > -1e9) std::fprintf(stderr, "\r%60s\r", "");
  if (r.corruptPackets > 0)
    warnLine(in + ": " + std::to_string(r.corruptPackets) + " corrupt packet(s) or lost frame(s) skipped");
  if (r.truncated) warnLine(in + ": the file ends early (truncated?); wrote the frames that decoded");
  // A rerun into a sequence with fewer frames: the earlier run's later frames are not
  // this run's, and are named rather than left unsaid (or removed: they may be wanted).
  if (io::isSequencePattern(out)) {
    const auto frames = io::existingFrames(out);
    const auto later = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f.first > r.framesWritten; });
    if (later != frames.end())
      warnLine(later->second + ": " + std::to_string(frames.end() - later) + " frame file(s) from frame " +
               std::to_string(later->first) + " on are not this run's (it wrote " + std::to_string(r.framesWritten) +
               "); remove them if they belong to an earlier one");
  }
  if (r.interrupted && r.framesWritten == 0) return interruptedBeforeFirstFrame(out);
  reportClip(r, job, o_.params.carryTolerance);
  if (r.interrupted) {
    if (logLevel() >= LogLevel::Error)
      std::fprintf(stderr, "hedcut: interrupted: wrote %lld of %s frames to %s\n", static_cast<long long>(r.framesWritten),
                   r.framesExpected > 0 ? std::to_string(r.framesExpected).c_str() : "?", out.c_str());
    return 130;
  }
  return 0;
}

int Conversion::runStill(const std::string& in, const std::string& out) {
  // "-": the still comes on stdin, kept in a temporary file for the header checks.
  io::TempFile stdinCopy;
  std::string path = in;
  if (in == "-") {
    std::error_code tmpEc;
    const fs::path tmpDir = fs::temp_directory_path(tmpEc);
    if (tmpEc) {
      const char* env = std::getenv("TMPDIR");
      return fail("TMPDIR", std::string(env ? env : "") + ": not a folder hedcut can buffer stdin in (" +
                                tmpEc.message() + ")");
    }
    stdinCopy = io::TempFile((tmpDir / "hedcut-stdin.img").string());
    path = stdinCopy.path();
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return fail("stdin", std::string("cannot buffer: ") + std::strerror(errno));
    char buf[65536];
    size_t n = 0, total = 0;
    while ((n = std::fread(buf, 1, sizeof buf, stdin)) > 0 && total <= o_.maxPixels * 16) {
      total += n;
      if (std::fwrite(buf, 1, n, f) != n) break;
    }
    if (std::fclose(f) != 0) return fail("stdin", "cannot buffer the input");
  }
  // The decode runs beside the GPU context's creation, which the first still waits for
  // anyway (the driver's loading); a GPU failure is reported after the input's own
  // errors, as without the overlap.
  auto decoding = std::async(std::launch::async, [&] {
    return io::loadImage(path, o_.maxPixels,
                         [&](const std::string& m) { warnLine(in == "-" ? "stdin" + m.substr(path.size()) : m); });
  });
  gpu();
  cv::Mat bgr;
  try {
    bgr = decoding.get();
  } catch (const PathError& e) {
    // The buffer is hedcut's own file: the input the user gave is "-".
    if (in == "-" && e.path() == path) throw PathError("-", e.what());
    throw;
  }
  if (out != "-") io::checkWritable(out);  // before the work, so a typo costs nothing
  if (!gpu()) return fail("GPU", gpuWhy_);
  darkHint(in, core::darkShare(bgr), o_.params);
  still::StillJobOptions job = stillJobOf(o_, in, out);
  job.timings = o_.timings;
  // A progress line once a still takes more than a second (a large scan), on a terminal.
  bool progressShown = false;
  still::StillJobCallbacks cb;
  if (logLevel() >= LogLevel::Info && ::isatty(2))
    cb.progress = [&](const still::StillJobProgress& p) {
      if (p.elapsedSeconds < 1.0) return;
      progressShown = true;
      if (p.tiles > 1)
        std::fprintf(stderr, "\rhedcut: %s: tile %d of %d (%s) %-12s %5.1f s", in.c_str(), p.tile, p.tiles,
                     p.drawing ? "drawing" : "features", p.pass.c_str(), p.elapsedSeconds);
      else if (p.tiles == 0)
        std::fprintf(stderr, "\rhedcut: %s: %-12s %5.1f s", in.c_str(), p.pass.c_str(), p.elapsedSeconds);
    };
  auto clearProgress = [&] {
    if (progressShown) std::fprintf(stderr, "\r%*s\r", static_cast<int>(in.size()) + 64, "");
  };
  still::StillJobResult r;
  try {
    r = still::convertStill(job, paramsFor(bgr.cols, bgr.rows), bgr, *ctx_, batch_ ? &batchRoom_ : nullptr, cb);
  } catch (const still::StillJobError& e) {
    clearProgress();
    // The output size as a whole is told by the first of its options given, the input
    // and output by their files.
    const std::string name = e.field == "size"     ? sizeOptionOf(o_.size)
                             : e.field == "output" ? out
                             : e.field == "input"  ? in
                                                   : optionNamed(bound_, e.field);
    return fail(name, e.what(), e.usage ? 2 : 1);
  }
  clearProgress();
  reportPlot(r.plot, r.size, bgr.cols, o_.penSpeed);
  if (o_.timings) {
    double total = 0.0;
    for (const auto& t : r.passTimes) {
      std::fprintf(stderr, "  %-10s %8.2f ms\n", t.name.c_str(), t.wallMs);
      total += t.wallMs;
    }
    std::fprintf(stderr, "  %-10s %8.2f ms  (%d x %d, %s)\n", "total", total, bgr.cols, bgr.rows,
                 ctx_->info().renderer.c_str());
  }
  return 0;
}

void applyLogLevel(RunOptions& o) {
  LogLevel level = logLevelNamed(o.logLevel);
  if (o.video.quiet && level > LogLevel::Warning) level = LogLevel::Warning;
  setLogLevel(level);
  o.video.quiet = level < LogLevel::Info;
}

int runJobs(const RunOptions& o, const std::vector<BoundOption>& bound) {
  std::vector<Job> jobs;
  bool batch = false;
  if (const int rc = checkParams(bound, o.params); rc != 0) return rc;
  if (const int rc = listJobs(o, jobs, batch); rc != 0) return rc;
  if (const int rc = checkOptions(bound, o, jobs, batch); rc != 0) return rc;
  Conversion conversion(o, bound, batch);
  int failed = 0, last = 0;
  for (const auto& job : jobs) {
    if (batch && logLevel() >= LogLevel::Info)
      std::fprintf(stderr, "hedcut: %s -> %s\n", job.input.c_str(), job.output.c_str());
    last = conversion.run(job);
    // Interrupted: the batch stops too, even when the clip in hand ended some other way.
    if (last == 130 || stopRequested().load()) return 130;
    if (last != 0) ++failed;
  }
  if (!batch) return last;
  const char* inputs = jobs.size() == 1 ? "input" : "inputs";
  if (failed > 0) {
    if (logLevel() >= LogLevel::Error) std::fprintf(stderr, "hedcut: error: %d of %zu %s failed\n", failed, jobs.size(), inputs);
    return 1;
  }
  if (logLevel() >= LogLevel::Info) std::fprintf(stderr, "hedcut: %zu %s converted\n", jobs.size(), inputs);
  return 0;
}

}  // namespace hedcut::app
