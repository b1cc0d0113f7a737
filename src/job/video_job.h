#pragma once
// The video frame loop, a part of the library that any program can drive (the CLI's
// progress line is one client of it): decode -> optical flow -> GPU pipeline -> encode,
// overlapped on three threads through bounded queues. The GPU pipeline runs on the
// calling thread, which must hold the GL context. Progress and warnings reach the caller
// through VideoJobCallbacks, never stderr; the stop request is the caller's flag.
//
// Whatever stage fails (the reader, the flow, the GPU, the encoder), every queue is
// closed, every thread joins, the temporary output is removed (the writer's destructor),
// and that one error is thrown to the caller.
//
// A segment (start, count) with warm-up frames before it can run on its own: the
// warm-up frames are decoded and stylised to prime the grid but not written.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "hedcut/video.h"

namespace hedcut {
class Pipeline;
}
namespace hedcut::video {
struct VideoInfo;
struct WriterConfig;
class VideoReader;
class VideoWriter;
}

namespace hedcut::job {

// The limits a job checks before it allocates anything for the frames: --max-pixels, the
// GPU's texture size (when options.maxTextureSize is set), --start within the clip.
// Throws video::VideoError naming the input.
void checkVideoJob(const VideoJobOptions& options, const video::VideoInfo& info);

// The encoder settings a job writes `reader`'s frames with (the join's fades are encoded
// with the same, so that they join the parts by stream copy).
video::WriterConfig writerConfig(const VideoJobOptions& options, const video::VideoReader& reader, bool colour);

// The warm start's flow a --warm-flow choice gives on a GPU whose GL_RENDERER is
// `renderer`: auto becomes gpu on a real GPU and medium on a software renderer
// (gpu::isSoftwareRenderer); any other choice stays as it is.
std::string resolvedWarmFlow(const std::string& choice, const std::string& renderer);

// Runs the job. `reader` is the input, opened once by the caller (so that bad input is
// told before any GPU work, and a pipe is read once) and not yet read; the job seeks it.
// `stop` is polled between frames (SIGINT/SIGTERM set it in the CLI): the frame in hand
// is finished, the encoder flushed and the trailer written, so the output plays.
// Throws video::VideoError or gpu::GlError, or whatever a stage threw, once.
// `onFrame`, for programs inside the project (hedcut-preview), is called on the GPU
// thread after each written frame with the pipeline, whose textures then hold that frame.
// `makeWriter` makes the encoder for the output (default: a video::VideoWriter at
// options.output): a program can wrap it or stand in another sink, a test one that fails.
// (Inside the project only: the public callbacks show nothing of the libav layer.)
using MakeWriter = std::function<std::unique_ptr<video::VideoWriter>(
    const std::string& path, const video::WriterConfig&, const video::VideoReader*,
    std::function<void(const std::string&)> warn)>;
VideoJobResult runVideoJob(const VideoJobOptions& options, const PipelineParams& params, video::VideoReader& reader,
                           const std::atomic<bool>& stop, const VideoJobCallbacks& callbacks = {},
                           const std::function<void(const Pipeline&, const VideoJobProgress&)>& onFrame = {},
                           const MakeWriter& makeWriter = {});

}  // namespace hedcut::job
