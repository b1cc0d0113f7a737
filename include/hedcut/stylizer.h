#pragma once
// hedcut's public API for stills (the CMake target hedcut::hedcut): a Stylizer owns a
// headless GPU context (EGL, OpenGL 4.5) and the pipeline of "Structure grid for
// directional stippling", and turns a picture into a hedcut. The caller sees OpenCV's
// cv::Mat and the parameters, nothing of GL.
//
//   hedcut::Stylizer s(hedcut::PipelineParams{.spacing = 8});
//   cv::Mat out = s.stylize(cv::imread("in.png"));   // 8-bit gray
#include <opencv2/core.hpp>

#include <memory>
#include <stdexcept>
#include <string>

#include "hedcut/errors.h"
#include "hedcut/params.h"

namespace hedcut {

class Stylizer {
 public:
  // Makes the context current on this thread; the Stylizer is used from this thread.
  // Throws GpuUnavailable.
  explicit Stylizer(const PipelineParams& params = {});
  ~Stylizer();
  Stylizer(Stylizer&&) noexcept;
  Stylizer& operator=(Stylizer&&) noexcept;

  // An 8-bit BGR or gray picture in, the hedcut out as 8-bit gray of the same size. A picture
  // over the GPU's texture limit, or over about 4 GiB of GPU memory (100 bytes a pixel), is
  // drawn in overlapping tiles with no seam (not the mosaic style).
  // Throws std::invalid_argument for an empty or unsupported picture.
  cv::Mat stylize(const cv::Mat& picture);
  // The GPU that runs it (the GL renderer string) and the EGL platform used.
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hedcut
