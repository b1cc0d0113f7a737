#pragma once
// The main command's work once its options are parsed: the list of jobs (one input to one
// output, or a batch into a folder), the checks of the options against them, and each
// conversion (a still through still::convertStill, a clip through job::runVideoJob), told
// on stderr as the program tells it. `hedcut run-segment` runs a segment through the same
// Conversion, with the options it fills in itself.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/option_table.h"
#include "app/run_options.h"
#include "gpu/context.h"
#include "still/heap_room.h"
#include "still/still_job.h"

namespace hedcut::app {

struct Job {
  std::string input, output;
};

// The jobs `o` asks for, and whether they are a batch (several inputs, or a folder of
// them, into an output folder, each output named after its input). Returns the exit code
// after the one line when they cannot be listed; else 0.
int listJobs(const RunOptions& o, std::vector<Job>& jobs, bool& batch);

// The library's own check of the parameters, in its terms, told by the option the table
// binds to the field (the options' checks take the same ranges, so this is a backstop). 0,
// or the exit code after the one line.
int checkParams(const std::vector<BoundOption>& bound, const PipelineParams& params);

// The options against the jobs, before any work: each option's applies-to (its row's), the output size and the plotter's options. 0, or the exit code
// after the one line.
int checkOptions(const std::vector<BoundOption>& bound, const RunOptions& o, const std::vector<Job>& jobs, bool batch);

// Runs the jobs one at a time with one GPU context, made at the first that needs it.
class Conversion {
 public:
  Conversion(const RunOptions& options, const std::vector<BoundOption>& bound, bool batch);
  // One job: the output's lock and existence checks, then the still or the clip. The exit
  // code (130 when interrupted) after the lines that tell it.
  int run(const Job& job);

 private:
  int runStill(const std::string& in, const std::string& out);
  int runVideo(const std::string& in, const std::string& out);
  bool gpu();
  PipelineParams paramsFor(int width, int height) const;

  const RunOptions& o_;
  const std::vector<BoundOption>& bound_;
  bool batch_;
  std::optional<gpu::GpuContext> ctx_;
  std::string gpuWhy_;
  // Tried once: a still asks for it beside its decode and again before its work, and a
  // batch for every input; a context that could not be made is not tried again.
  bool gpuTried_ = false;
  // A batch keeps one heap room for all its stills (still/heap_room.h): the pages the first
  // still's textures faulted in stay, and the next still's textures reuse them.
  std::optional<still::HeapRoom> batchRoom_;
};

// --loglevel and --quiet, as the console's level and the job's quiet flag.
void applyLogLevel(RunOptions& o);

// Runs every job of `o` (parsed with `bound`) and reports a batch's count: the main
// command's work, and run-segment's. The exit code.
int runJobs(const RunOptions& o, const std::vector<BoundOption>& bound);

}  // namespace hedcut::app
