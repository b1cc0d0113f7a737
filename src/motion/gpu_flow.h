#pragma once
// Dense optical flow on the GPU: DIS (Kroeger et al. 2016, "Fast optical flow using dense
// inverse search"), our own implementation in compute shaders (shaders/flow_*.comp): an
// image pyramid, a patch search by inverse-compositional Gauss-Newton on each level, the
// patches densified into a flow per pixel, and a variational refinement of it, from the
// coarsest level down to full resolution.
//
// Why on the GPU: the warm start's flow, searched down to full resolution, is what keeps a
// video's dots on the picture (docs/coherence.md), and on the CPU it costs more than all
// the GPU passes of a frame together once the GPU is a real one (docs/benchmarks.md). Here
// the frames are already on the GPU, and the flow stays there for the warm start.
//
// The parameters default to OpenCV's medium preset searched down to full resolution (the
// CPU flow the frame loop uses by default, motion::FlowMethod::DisMediumFull), so that
// the two can be compared like for like. Needs a current GL 4.5 context (gpu::GpuContext).
#include <opencv2/core.hpp>

#include <vector>

#include "gpu/gl.h"

namespace hedcut::motion {

struct GpuFlowParams {
  int patchSize = 8;         // side of a patch, pixels (4, 8 or 12: a define of the shaders)
  int patchStride = 3;       // pixels between patches
  int iterations = 25;       // Gauss-Newton steps per patch
  int propagation = 3;       // propagation passes per level, jumps 2^(n-1) .. 1 patches (0: none)
  int propagationIterations = 8;  // Gauss-Newton steps per patch in each of them
  float damping = 1.0f;      // Levenberg-Marquardt damping of a patch's step, (intensity / px)^2 a pixel
  int refineIterations = 5;  // fixed-point steps of the variational refinement per level (0: none)
  int sorIterations = 5;     // red-black sweeps per fixed-point step
  float alpha = 20.0f;       // smoothness weight
  float gamma = 10.0f;       // gradient-constancy weight
  float delta = 5.0f;        // brightness-constancy weight
  float omega = 1.6f;        // over-relaxation
  float zeta = 0.5f;         // the constancy terms' normalisation, intensity (0..255) per pixel
};

// A frame's pyramid: each level's intensity (R32F, 0..255) and (I, Ix, Iy) (RGBA32F).
// Built once a frame, it serves both directions of a pair and, as the previous frame, the
// next pair.
struct FlowPyramid {
  std::vector<gpu::Texture> raw, grad;
  int width() const { return raw.empty() ? 0 : raw[0].width(); }
  int height() const { return raw.empty() ? 0 : raw[0].height(); }
};

// A flow or mask texture read back as a float Mat of `channels` channels, straight into
// it (as Pipeline::download does).
cv::Mat readTexture(const gpu::Texture& t, int channels);

class GpuFlow {
 public:
  explicit GpuFlow(const GpuFlowParams& params = {});
  const GpuFlowParams& params() const { return params_; }
  // Times the passes (flow-pyramid, flow-patches, flow-densify, flow-refine) on `timer`
  // from now on; nullptr (the default) times nothing.
  void setTimer(gpu::PassTimer* timer) { timer_ = timer; }

  // The number of pyramid levels for a width x height frame: the coarsest about four
  // patches across its longer side (as DIS chooses it).
  int levelsFor(int width, int height) const;

  // The pyramid of an 8-bit gray frame (CV_8UC1), uploaded through a texture kept for
  // the next frame.
  void build(const cv::Mat& gray, FlowPyramid& out);
  // The pyramid of an R32F texture holding intensities in 0..255.
  void build(const gpu::Texture& intensity, FlowPyramid& out) const;

  // The flow u from `ref` to `other`, ref(x) ~ other(x + u), in pixels, as an RG32F texture
  // of the frame's size (valid until the next call).
  const gpu::Texture& compute(const FlowPyramid& ref, const FlowPyramid& other);
  // The same, read back as CV_32FC2.
  cv::Mat computeMat(const FlowPyramid& ref, const FlowPyramid& other);

 private:
  void ensureLevels(int width, int height);
  // The passes of one level: the patch search with its propagation rounds (returns the
  // texture holding the patches' flows), the densification, the refinement.
  const gpu::Texture& searchPatches(int level, const FlowPyramid& ref, const FlowPyramid& other);
  void densify(int level, const FlowPyramid& ref, const FlowPyramid& other, const gpu::Texture& patches);
  void refine(int level, const FlowPyramid& ref, const FlowPyramid& other);

  GpuFlowParams params_;
  gpu::PassTimer* timer_ = nullptr;
  gpu::ComputeProgram down_, grad_, patch_, densify_, coeff_, sor_, add_;
  gpu::Texture upload_;  // the last gray frame, as intensities
  // Per level: the patches' flows, the dense flow, its refinement increment and
  // coefficients, and the refined flow the next level starts from.
  std::vector<gpu::Texture> patches_, patchesB_, dense_, delta_, coefA_, coefB_, refined_;
};

}  // namespace hedcut::motion
