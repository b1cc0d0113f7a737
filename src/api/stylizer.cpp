#include "hedcut/stylizer.h"

#include <opencv2/imgproc.hpp>

#include <optional>

#include "gpu/context.h"
#include "gpu/gl.h"
#include "io/image_io.h"
#include "pipeline/pipeline.h"
#include "pipeline/tiled.h"

namespace hedcut {

struct Stylizer::Impl {
  gpu::GpuContext context;
  Pipeline pipeline;
  Impl(gpu::GpuContext c, const PipelineParams& p) : context(std::move(c)), pipeline(p) {}
};

Stylizer::Stylizer(const PipelineParams& params) {
  std::string why;
  std::optional<gpu::GpuContext> ctx = gpu::GpuContext::create(why);
  if (!ctx) throw GpuUnavailable("no GPU context: " + why);
  try {
    impl_ = std::make_unique<Impl>(std::move(*ctx), params);
  } catch (const gpu::GlError& e) {
    throw GpuUnavailable(e.what());
  }
}
Stylizer::~Stylizer() = default;
Stylizer::Stylizer(Stylizer&&) noexcept = default;
Stylizer& Stylizer::operator=(Stylizer&&) noexcept = default;

cv::Mat Stylizer::stylize(const cv::Mat& picture) {
  if (picture.empty()) throw std::invalid_argument("hedcut::Stylizer: an empty picture");
  if (picture.depth() != CV_8U || (picture.channels() != 1 && picture.channels() != 3))
    throw std::invalid_argument("hedcut::Stylizer: the picture must be 8-bit gray or BGR");
  cv::Mat bgr = picture;
  if (picture.channels() == 1) cv::cvtColor(picture, bgr, cv::COLOR_GRAY2BGR);
  try {
    // Another context made or ended on this thread since leaves this one not current.
    impl_->context.makeCurrent();
    // A picture over the GPU's texture limit or the default memory budget is drawn in
    // tiles (pipeline/tiled.h), with no seam.
    Pipeline& p = impl_->pipeline;
    const PipelineParams& params = p.params();
    if (params.style != Style::Mosaic) {
      const int core =
          autoTileCore(params, bgr.cols, bgr.rows, impl_->context.info().maxTextureSize, kDefaultStillBudgetBytes);
      if (core > 0) return io::toOutput(runTiled(p, bgr, core), params);
    }
    return io::toOutput(p.run(bgr), params);
  } catch (const gpu::FrameSizeError& e) {
    throw std::invalid_argument(std::string("hedcut::Stylizer: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("hedcut::Stylizer: ") + e.what());
  } catch (const gpu::GlError& e) {
    throw GpuUnavailable(e.what());
  }
}

std::string Stylizer::renderer() const {
  const gpu::GpuInfo& i = impl_->context.info();
  return i.renderer + " (" + i.platform + ")";
}

}  // namespace hedcut
