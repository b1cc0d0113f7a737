#include "still/still_job.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

#include "gpu/context.h"
#include "io/image_io.h"
#include "pipeline/debug_views.h"
#include "pipeline/pipeline.h"
#include "pipeline/tiled.h"
#include "vector/centreline.h"
#include "vector/draw.h"
#include "vector/svg.h"

namespace hedcut::still {

VectorDrawing drawVector(const Pipeline& pipeline, const PipelineParams& params, int inW, int inH,
                         const OutputSizeOptions& size, const VectorOptions& options) {
  const ResolvedSize r = resolveOutputSize(inW, inH, size, true);
  // The shapes come from the frame as the pipeline drew it, with its own spacing: a working
  // copy's (fewer pixels than the input, docs/method.md "The working size") are then
  // scaled to the input's pixels, the page's frame of reference.
  const PipelineParams& drawn = pipeline.params();
  const vector::SceneInputs inputs = vector::sceneInputs(pipeline, drawn);
  VectorDrawing d;
  vector::Scene& scene = d.scene;
  scene = vector::extractScene(inputs, drawn);
  const float penPx = penWidthInputPx(size, r, inW);
  if (options.centrelines.value_or(penPx > 0)) vector::useCentrelines(scene, inputs.lines);
  cv::Mat tone = inputs.tone;
  if (scene.width != inW || scene.height != inH) {
    vector::scaleScene(scene, inW, inH);
    cv::resize(inputs.tone, tone, cv::Size(inW, inH), 0, 0, cv::INTER_LINEAR);
  }
  PlotReport& plot = d.plot;
  // The single-line style draws its dots as one stroke of the pen (1 px without one).
  const auto drawWithPen = [&](vector::Scene& s) {
    if (params.style == Style::Tsp) vector::singleLineDots(s, penPx > 0 ? penPx : 1.0f);
    vector::applyPen(s, options.dotStyle, penPx);  // the hatching and lines (the dots are drawn)
  };
  if (options.maxInk < 1.0) plot.inkTrim = vector::capInk(scene, tone, options.maxInk, drawWithPen);
  else drawWithPen(scene);
  if (penPx > 0) plot.ink = vector::inkShare(scene, tone);
  if (options.plotOrder) {
    plot.before = vector::penStats(scene);
    const float tolerance = penPx > 0 ? penPx : 0.5f;
    vector::mergeStrokes(scene.hatching, tolerance);
    vector::mergeStrokes(scene.dotStrokes, tolerance);
    vector::mergeStrokes(scene.lineStrokes, tolerance);
    plot.travel = vector::orderForPlotter(scene);
    vector::reloop(scene);
    plot.after = vector::penStats(scene);
  }
  d.page = {r.width, r.height, r.widthMm, r.heightMm, r.sheetWidthMm, r.sheetHeightMm, r.offsetXMm, r.offsetYMm};
  d.layers = options.layers.value_or(vector::Layers{});
  if (!options.layers && penPx > 0) d.layers.paper = false;
  return d;
}

PlotReport writeVector(const Pipeline& pipeline, const PipelineParams& params, const std::string& path, int inW, int inH,
                       const OutputSizeOptions& size, const VectorOptions& options) {
  const VectorDrawing d = drawVector(pipeline, params, inW, inH, size, options);
  const std::string doc = io::lowerExtension(path) == ".pdf" ? vector::toPdf(d.scene, params, d.page, d.layers)
                                                            : vector::toSvg(d.scene, params, d.page, d.layers);
  io::writeBytesAtomic(path, doc.data(), doc.size());
  return d.plot;
}

namespace {

StillJobResult convertAtSize(const StillJobOptions& o, const PipelineParams& params, const cv::Mat& bgr,
                             const gpu::GpuContext& context, std::optional<HeapRoom>* batchRoom,
                             const StillJobCallbacks& cb, const ResolvedSize* outputSize = nullptr,
                             cv::Size original = {});

}  // namespace

StillJobResult convertStill(const StillJobOptions& o, const PipelineParams& params, const cv::Mat& bgr,
                            const gpu::GpuContext& context, std::optional<HeapRoom>* batchRoom,
                            const StillJobCallbacks& cb) {
  if (const std::string why = workSpacingProblem(o.workSpacing); !why.empty()) throw StillJobError("workSpacing", why, true);
  if (bgr.empty() || bgr.type() != CV_8UC3) throw StillJobError("input", "expected an 8-bit, 3-channel picture", true);
  // Tiles asked for draw every pixel. SVG and PDF take the working copy's shapes, scaled to
  // the still's own pixels (drawVector), which their page is sized from.
  const bool vector = o.output.empty() ? o.shapesInMemory : io::isVectorPath(o.output);
  const WorkingSize work = workingSize(params, bgr.cols, bgr.rows, o.tile > 0 ? 0 : o.workSpacing);
  // A working copy that would still need tiles (a huge still at a spacing just above the
  // working one) is drawn at its own pixels, in tiles: a scaled drawing is drawn whole.
  // (A budget that cannot be met is refused below, by the own pixels' path.)
  const PipelineParams workParams = workingParams(params, work, o.workSpacing);
  bool workTiles = true;
  if (work.reduced() && o.gpuMemoryMiB > 0.0 && std::isfinite(o.gpuMemoryMiB)) {
    try {
      workTiles = autoTileCore(workParams, work.width, work.height, context.info().maxTextureSize,
                               o.gpuMemoryMiB * 1024.0 * 1024.0) > 0;
    } catch (const std::invalid_argument&) {
    }
  }
  if (!work.reduced() || workTiles) return convertAtSize(o, params, bgr, context, batchRoom, cb);
  // Drawn from the working copy at the size the output would have had from the still
  // itself (its own unless another is asked for), to the pixel: the working copy's
  // rounded sides would give it another aspect.
  ResolvedSize size = resolveOutputSize(bgr.cols, bgr.rows, o.size, vector);
  size.scale = static_cast<double>(size.width) / static_cast<double>(work.width);
  cv::Mat small;
  cv::resize(bgr, small, cv::Size(work.width, work.height), 0, 0, cv::INTER_AREA);
  return convertAtSize(o, workParams, small, context, batchRoom, cb, &size, bgr.size());
}

namespace {

StillJobResult convertAtSize(const StillJobOptions& o, const PipelineParams& params, const cv::Mat& bgr,
                             const gpu::GpuContext& context, std::optional<HeapRoom>* batchRoom,
                             const StillJobCallbacks& cb, const ResolvedSize* outputSize, cv::Size original) {
  // The picture's own size, which a working copy (bgr) stands for.
  if (original.empty()) original = bgr.size();
  // The job's own numbers (a program's options check the same; a library caller may not).
  if (!(o.gpuMemoryMiB > 0.0) || !std::isfinite(o.gpuMemoryMiB))
    throw StillJobError("gpuMemoryMiB", "must be a finite budget above 0 MiB", true);
  if (o.tile < 0) throw StillJobError("tile", "must be 0 (tiles only where needed) or a core width in px", true);
  if (o.maxPixels == 0) throw StillJobError("maxPixels", "must be at least 1", true);
  const bool inMemory = o.output.empty();
  const bool vector = inMemory ? o.shapesInMemory : io::isVectorPath(o.output);
  if (!vector && params.style == Style::Tsp)
    throw StillJobError("output", "the single-line style (--style tsp) is a pen's path: give an SVG or PDF output", true);
  if (vector && params.style == Style::Mosaic)
    throw StillJobError("output", "SVG and PDF output draw the hedcut style only, not the mosaic style", true);
  StillJobResult result;
  // A raster at another size: checked against the pixel limit and the GPU before the work.
  const ResolvedSize size = outputSize ? *outputSize : resolveOutputSize(bgr.cols, bgr.rows, o.size, vector);
  result.size = size;
  if (!vector && size.changed() &&
      static_cast<std::uint64_t>(size.width) * static_cast<std::uint64_t>(size.height) > o.maxPixels)
    throw StillJobError("size", std::to_string(size.width) + " x " + std::to_string(size.height) +
                                    " is over the limit of " + std::to_string(o.maxPixels) + " pixels", true);
  if (!o.debugDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.debugDir, ec);
    if (ec) throw PathError(o.debugDir, "cannot create folder: " + ec.message());
  }
  // Tiles (pipeline/tiled.h), asked for or for a still over the GPU's texture limit or
  // memory budget, draw the still's parts apart: what needs it whole is refused.
  auto tileConflict = [&]() -> const char* {
    if (vector) return "SVG and PDF output draw the whole still at once";
    if (!o.debugDir.empty()) return "the debug views show the whole still's stages";
    if (size.scale > 1.0) return "a larger output size draws the whole still again";
    if (params.style == Style::Mosaic) return "the mosaic style is drawn whole";
    return nullptr;
  };
  const int maxTexture = context.info().maxTextureSize;
  if (o.tile > 0)
    if (const char* why = tileConflict()) throw StillJobError("tile", std::string("cannot be used here: ") + why, true);
  int tileCore = o.tile;
  if (tileCore == 0 && params.style != Style::Mosaic) {
    try {
      tileCore = autoTileCore(params, bgr.cols, bgr.rows, maxTexture, o.gpuMemoryMiB * 1024.0 * 1024.0);
    } catch (const std::invalid_argument& e) {
      throw StillJobError("gpuMemoryMiB", e.what(), true);
    }
    if (tileCore > 0)
      if (const char* why = tileConflict())
        throw PathError(o.input, std::string("is over the GPU's texture limit or its memory budget, so it is drawn in "
                                             "tiles, and ") + why);
  }
  if (tileCore == 0)
    if (const std::string why = gpu::textureLimitReason(bgr.cols, bgr.rows, maxTexture); !why.empty())
      throw PathError(o.input, why);
  if (o.tile > 0) {
    // The largest tile the asked-for cores make, margins included, must fit the GPU.
    const int margin = tileMargin(params), align = tileAlign(floodCellFor(params));
    int side = 0;
    for (const TileLayout& t : planTiles(bgr.cols, bgr.rows, o.tile, margin, align))
      side = std::max({side, t.tile.width, t.tile.height});
    if (side > maxTexture)
      throw StillJobError("tile", std::to_string(o.tile) + "-px tiles with their margins are " + std::to_string(side) +
                                      " px a side, over this GPU's largest texture (" + std::to_string(maxTexture) +
                                      " px)", true);
  }
  if (!vector && size.changed())
    if (const std::string why = gpu::textureLimitReason(size.width, size.height, maxTexture); !why.empty())
      throw StillJobError("size", "the output size: " + why, false);
  result.tiled = tileCore > 0;
  // Room on the heap for the textures, whole stills only (a tile's textures are a
  // tile's size). Its peak use is about 100 bytes a pixel; the room takes a little more,
  // for what else the run allocates. A single still gives it back before the encode
  // (below), a batch at its end.
  std::optional<HeapRoom> room;
  if (tileCore == 0) {
    const std::size_t bytes = static_cast<std::size_t>(bgr.cols) * static_cast<std::size_t>(bgr.rows) * 120;
    if (!batchRoom) room.emplace(bytes);
    else if (!*batchRoom) batchRoom->emplace(bytes);
  }
  // Held in an optional so that a plain raster output can give the GPU textures back
  // before it is encoded (below).
  std::optional<Pipeline> held(std::in_place, params);
  Pipeline& pipeline = *held;
  pipeline.setSynchronousTiming(o.timings);
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  cv::Mat drawn;
  if (tileCore > 0) {
    // runTiled sweeps the tiles twice (the features of every tile, then the drawing).
    int tileNow = 0, tiles = 0;
    if (cb.progress)
      pipeline.setProgress([&](const std::string& pass) {
        const int half = std::max(tiles / 2, 1);
        cb.progress({pass, elapsed(), tileNow % half + 1, half, tileNow >= half});
      });
    drawn = runTiled(pipeline, bgr, tileCore, [&](int k, int n) {
      tileNow = k;
      tiles = n;
    });
  } else {
    if (cb.progress) pipeline.setProgress([&](const std::string& pass) { cb.progress({pass, elapsed()}); });
    drawn = pipeline.run(bgr);
  }
  // Larger: drawn at that size. Smaller: the frame area-averaged down, since an output
  // pixel then spans several dots, more than the render's one lattice cell reaches.
  if (!vector && size.scale > 1.0) {
    pipeline.refitAt(size.width, size.height);  // the tone of that drawing, not the frame's
    drawn = pipeline.renderAt(size.width, size.height);
  }
  else if (!vector && size.changed()) cv::resize(drawn.clone(), drawn, cv::Size(size.width, size.height), 0, 0, cv::INTER_AREA);
  const cv::Mat picture = io::toOutput(drawn, params);
  // A raster printed at --print-size carries its resolution, so it prints at that size.
  const double printDpi = !vector && size.widthMm > 0 ? size.width * 25.4 / size.widthMm : 0.0;
  // Nothing below reads the pipeline for a raster without debug views: its textures go
  // before the encoder's buffers and the 8-bit copy are made, which would otherwise
  // add to the peak memory on top of them (docs/benchmarks.md, memory).
  if (!vector && o.debugDir.empty() && !inMemory) {
    if (o.timings) result.passTimes = pipeline.takeTimings();
    drawn.release();
    held.reset();
    room.reset();
  }
  if (vector && inMemory) {
    VectorDrawing d = drawVector(pipeline, params, original.width, original.height, o.size, o.vector);
    result.document = vector::toSvg(d.scene, params, d.page, d.layers);
    result.plot = std::move(d.plot);
    result.scene = std::move(d.scene);
  } else if (vector) {
    // The primitives as shapes, from the grid and tone the raster was drawn from.
    result.plot = writeVector(pipeline, params, o.output, original.width, original.height, o.size, o.vector);
  } else if (inMemory) {
    result.picture = picture;
  } else if (o.output == "-") {
    const std::vector<uchar> png = io::encodeImage("-", picture, printDpi);
    if (std::fwrite(png.data(), 1, png.size(), stdout) != png.size() || std::fflush(stdout) != 0)
      throw PathError("stdout", std::string("write failed: ") + std::strerror(errno));
  } else {
    io::writeImageAtomic(o.output, picture, printDpi);
  }
  if (!o.debugDir.empty())
    for (const auto& v : debugViews(pipeline))
      io::writeImageAtomic((std::filesystem::path(o.debugDir) / v.name).string(), v.image);
  if (o.timings && held) result.passTimes = held->takeTimings();
  return result;
}

}  // namespace

}  // namespace hedcut::still
