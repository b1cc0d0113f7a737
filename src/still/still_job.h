#pragma once
// The still conversion as a job, beside the video one (job/video_job.h): one decoded
// picture in, a raster (PNG, JPEG, or PNG on stdout) or its shapes (SVG, PDF) out, drawn
// whole or in tiles (pipeline/tiled.h) at the output's size, with the debug views and the
// passes' timings when asked. Progress and warnings reach the caller through callbacks,
// never stderr. Refusals and failures are thrown in the job's terms: StillJobError
// names the StillJobOptions member at fault, OutputSizeError the size's, PathError a file.
#include <opencv2/core.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/params.h"
#include "gpu/gl.h"
#include "still/heap_room.h"
#include "still/output_size.h"
#include "vector/plot.h"

namespace hedcut {
class Pipeline;
}
namespace hedcut::gpu {
class GpuContext;
}

namespace hedcut::still {

// How a vector output draws its dots and orders its shapes.
struct VectorOptions {
  vector::DotStyle dotStyle = vector::DotStyle::Circle;
  bool plotOrder = false;  // shapes ordered to shorten a plotter's pen-up travel
  // The layers written; unset: all of them, but for the paper when a pen draws (a pen
  // width given), since a plotter draws on the paper itself.
  std::optional<vector::Layers> layers;
  // The feature lines as strokes along their centres (what a pen draws) or as filled
  // outlines (for screen and print); unset: centrelines when a pen draws, else outlines.
  std::optional<bool> centrelines;
  // At most this share of the dark areas inked (vector::capInk: dark dots and hatching
  // trimmed); 1: as drawn.
  double maxInk = 1.0;
};

struct StillJobOptions {
  std::string input;   // the input's name in messages ("-" for stdin)
  // A raster (.png, .jpg, .jpeg), a vector (.svg, .pdf), or "-": PNG on stdout; empty: kept in
  // memory (StillJobResult::picture, or with shapesInMemory the shapes and their SVG).
  std::string output;
  bool shapesInMemory = false;
  OutputSizeOptions size;
  VectorOptions vector;
  int tile = 0;                         // > 0: drawn in tiles with cores this wide; 0: only when it must be
  double gpuMemoryMiB = 4096;           // a still whose textures need more is drawn in tiles
  std::uint64_t maxPixels = 40'000'000;  // the largest output raster
  // A still whose spacing is above this many px is drawn from a copy at the working size
  // (hedcut::workingSize); 0: at its own pixels. Not with tiles asked for (o.tile > 0),
  // which are for drawing every pixel of a large still.
  int workSpacing = kDefaultWorkSpacing;
  std::string debugDir;                 // every intermediate stage as a PNG into this folder
  bool timings = false;                 // each pass's time, synchronous (StillJobResult::passTimes)
};

// A refusal before the work, or a failure of it, in the job's terms: `field` is the
// StillJobOptions member at fault ("tile", "gpuMemoryMiB", "size" for the output size as
// a whole, "output"), and `usage` whether the options were at fault (rather than the input).
struct StillJobError : std::runtime_error {
  StillJobError(std::string fieldName, const std::string& why, bool misuse)
      : std::runtime_error(why), field(std::move(fieldName)), usage(misuse) {}
  std::string field;
  bool usage;
};

// Called as each pass begins: its name, the time since the job began, and in tiles which
// tile of how many and whether the tiles' second sweep (the drawing) is under way.
struct StillJobProgress {
  std::string pass;
  double elapsedSeconds = 0.0;
  int tile = 0, tiles = 0;  // 1-based; 0 of 0: drawn whole
  bool drawing = false;
};

struct StillJobCallbacks {
  std::function<void(const StillJobProgress&)> progress;
};

// What vector.plotOrder did: each group's pen-up travel before and after its order, and
// the plot's cost (pen-downs, pen-down length, pen-up travel; scene pixels) as the pen
// would draw it before the strokes were joined and ordered, and after.
struct PlotReport {
  std::vector<vector::TravelReport> travel;  // empty: not ordered
  vector::PenStats before, after;
  // With a pen: the dark areas' inked share as drawn, and the factor vector.maxInk
  // trimmed the dark shapes by (1: none).
  std::optional<vector::InkShare> ink;
  double inkTrim = 1.0;
};

struct StillJobResult {
  ResolvedSize size;                         // the output's
  bool tiled = false;
  std::vector<gpu::PassTime> passTimes;      // options.timings
  PlotReport plot;                           // a vector output with vector.plotOrder
  // An output kept in memory: the raster as it would be written (8-bit gray, BGR with
  // colours, BGRA on no paper), or the shapes and their SVG.
  cv::Mat picture;
  vector::Scene scene;
  std::string document;
};

// Draws `bgr` (8-bit BGR, as io::loadImage gives it) with `params` on `context` and
// writes it to options.output, whole or not at all. `batchRoom`, if given, is the heap
// room a batch keeps for all its stills (still/heap_room.h), made at its first still drawn
// whole: the pages the first still's textures faulted in stay, and the next still's
// reuse them. Without it the job holds a room of its own while its textures live.
StillJobResult convertStill(const StillJobOptions& options, const PipelineParams& params, const cv::Mat& bgr,
                            const gpu::GpuContext& context, std::optional<HeapRoom>* batchRoom = nullptr,
                            const StillJobCallbacks& callbacks = {});

// The hedcut `pipeline` has just drawn (of an inW x inH input), as shapes on their page, the
// pen's order and the report (below).
struct VectorDrawing {
  vector::Scene scene;
  vector::Page page;
  vector::Layers layers;
  PlotReport plot;
};
VectorDrawing drawVector(const Pipeline& pipeline, const PipelineParams& params, int inW, int inH,
                         const OutputSizeOptions& size, const VectorOptions& vector);

// The same drawing written into `path`
// (.svg or .pdf), dots drawn by the pen if `size` gives one, written whole or not at all.
// With vector.plotOrder the strokes are joined where their ends meet within the pen's
// width (0.5 px without a pen), each group ordered, and closed strokes started where the
// pen arrives (vector/plot.h); the report says what that saved.
PlotReport writeVector(const Pipeline& pipeline, const PipelineParams& params, const std::string& path, int inW, int inH,
                       const OutputSizeOptions& size, const VectorOptions& vector);

}  // namespace hedcut::still
