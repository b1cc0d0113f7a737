#include "motion/gpu_flow.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "gpu/shaders.h"

namespace hedcut::motion {

namespace {
gpu::ComputeProgram program(const char* file, int patchSize) {
  return gpu::ComputeProgram(file, gpu::shaderSource(file, "#define PATCH " + std::to_string(patchSize) + "\n"));
}
}  // namespace

GpuFlow::GpuFlow(const GpuFlowParams& params)
    : params_(params),
      down_(program("flow_down.comp", params.patchSize)),
      grad_(program("flow_grad.comp", params.patchSize)),
      patch_(program("flow_patch.comp", params.patchSize)),
      densify_(program("flow_densify.comp", params.patchSize)),
      coeff_(program("flow_vr_coeff.comp", params.patchSize)),
      sor_(program("flow_vr_sor.comp", params.patchSize)),
      add_(program("flow_add.comp", params.patchSize)) {
  if (params.patchSize < 4 || params.patchSize > 16)
    throw std::invalid_argument("GPU flow: patch size " + std::to_string(params.patchSize) + " outside 4..16");
  if (params.patchStride < 1 || params.patchStride > params.patchSize)
    throw std::invalid_argument("GPU flow: patch stride " + std::to_string(params.patchStride) + " outside 1..patch size");
}

int GpuFlow::levelsFor(int width, int height) const {
  const double p = params_.patchSize;
  const int byLong = static_cast<int>(std::lround(std::log2(std::max(width, height) / (4.0 * p))));
  const int byShort = static_cast<int>(std::floor(std::log2(std::min(width, height) / p)));
  return std::max(std::min(byLong, byShort), 0) + 1;
}

void GpuFlow::build(const cv::Mat& gray, FlowPyramid& out) {
  CV_Assert(gray.type() == CV_8UC1 && gray.isContinuous());
  cv::Mat f;
  gray.convertTo(f, CV_32F);
  gpu::ensureTexture(upload_, gray.cols, gray.rows, GL_R32F);
  upload_.upload(f.ptr<float>(), 1);
  build(upload_, out);
}

void GpuFlow::build(const gpu::Texture& intensity, FlowPyramid& out) const {
  const int w = intensity.width(), h = intensity.height();
  if (w < params_.patchSize || h < params_.patchSize)
    throw std::invalid_argument("GPU flow: a " + std::to_string(w) + "x" + std::to_string(h) +
                                " frame is smaller than one patch");
  const int levels = levelsFor(w, h);
  gpu::ScopedPass pass(timer_, "flow-pyramid");
  out.raw.resize(static_cast<size_t>(levels));
  out.grad.resize(static_cast<size_t>(levels));
  for (int s = 0; s < levels; ++s) {
    const int lw = std::max(w >> s, 1), lh = std::max(h >> s, 1);
    gpu::ensureTexture(out.raw[s], lw, lh, GL_R32F);
    gpu::ensureTexture(out.grad[s], lw, lh, GL_RGBA32F);
    if (s == 0) {
      glCopyImageSubData(intensity.id(), GL_TEXTURE_2D, 0, 0, 0, 0, out.raw[0].id(), GL_TEXTURE_2D, 0, 0, 0, 0, w, h, 1);
    } else {
      down_.sample("uSrc", out.raw[s - 1]);
      down_.image("uDst", out.raw[s], GL_WRITE_ONLY);
      down_.dispatch2D(lw, lh);
    }
    grad_.sample("uSrc", out.raw[s]);
    grad_.image("uDst", out.grad[s], GL_WRITE_ONLY);
    grad_.dispatch2D(lw, lh);
  }
}

void GpuFlow::ensureLevels(int width, int height) {
  const int levels = levelsFor(width, height);
  for (auto* v : {&patches_, &patchesB_, &dense_, &delta_, &coefA_, &coefB_, &refined_}) v->resize(static_cast<size_t>(levels));
  const int ps = params_.patchSize, st = params_.patchStride;
  for (int s = 0; s < levels; ++s) {
    const int lw = std::max(width >> s, 1), lh = std::max(height >> s, 1);
    // Patches at k * stride, the last moved in to end at the edge (flow_patch.comp).
    const int nx = lw >= ps ? (lw - ps + st - 1) / st + 1 : 1, ny = lh >= ps ? (lh - ps + st - 1) / st + 1 : 1;
    gpu::ensureTexture(patches_[s], nx, ny, GL_RG32F);
    if (params_.propagation > 0) gpu::ensureTexture(patchesB_[s], nx, ny, GL_RG32F);
    gpu::ensureTexture(dense_[s], lw, lh, GL_RG32F);
    gpu::ensureTexture(refined_[s], lw, lh, GL_RG32F);
    if (params_.refineIterations > 0) {
      gpu::ensureTexture(delta_[s], lw, lh, GL_RG32F);
      gpu::ensureTexture(coefA_[s], lw, lh, GL_RGBA32F);
      gpu::ensureTexture(coefB_[s], lw, lh, GL_RG32F);
    }
  }
}

void GpuFlow::refine(int s, const FlowPyramid& ref, const FlowPyramid& other) {
  const int lw = dense_[s].width(), lh = dense_[s].height();
  gpu::ScopedPass pass(timer_, "flow-refine");
  const float zero[2] = {0.0f, 0.0f};
  glClearTexImage(delta_[s].id(), 0, GL_RG, GL_FLOAT, zero);
  coeff_.set("uDeltaW", params_.delta);
  coeff_.set("uGammaW", params_.gamma);
  coeff_.set("uZeta2", params_.zeta * params_.zeta);
  sor_.set("uAlpha", params_.alpha);
  sor_.set("uOmega", params_.omega);
  for (int fp = 0; fp < params_.refineIterations; ++fp) {
    coeff_.sample("uI0", ref.grad[s]);
    coeff_.sample("uI1", other.grad[s], gpu::Filter::Linear);
    coeff_.sample("uFlow", dense_[s]);
    coeff_.sample("uDelta", delta_[s]);
    coeff_.image("uCoefA", coefA_[s], GL_WRITE_ONLY);
    coeff_.image("uCoefB", coefB_[s], GL_WRITE_ONLY);
    coeff_.dispatch2D(lw, lh);
    for (int it = 0; it < params_.sorIterations; ++it)
      for (int colour = 0; colour < 2; ++colour) {
        sor_.sample("uFlow", dense_[s]);
        sor_.sample("uCoefA", coefA_[s]);
        sor_.sample("uCoefB", coefB_[s]);
        sor_.set("uColour", colour);
        sor_.image("uDelta", delta_[s], GL_READ_WRITE);
        sor_.dispatch2D((lw + 1) / 2, lh);  // one colour's pixels (flow_vr_sor.comp)
      }
  }
  add_.sample("uFlow", dense_[s]);
  add_.sample("uDelta", delta_[s]);
  add_.image("uDst", refined_[s], GL_WRITE_ONLY);
  add_.dispatch2D(lw, lh);
}

const gpu::Texture& GpuFlow::searchPatches(int s, const FlowPyramid& ref, const FlowPyramid& other) {
  gpu::ScopedPass pass(timer_, "flow-patches");
  const int levels = static_cast<int>(ref.raw.size());
  const bool hasCoarse = s + 1 < levels;
  patch_.set("uStride", params_.patchStride);
  patch_.set("uDamping", params_.damping);
  patch_.sample("uI0", ref.grad[s]);
  patch_.sample("uI1", other.raw[s]);
  patch_.sample("uCoarse", hasCoarse ? refined_[s + 1] : refined_[s], gpu::Filter::Linear);
  patch_.set("uHasCoarse", hasCoarse ? 1 : 0);
  patch_.set("uJump", 0);
  patch_.set("uIterations", params_.iterations);
  patch_.sample("uPrevPatches", patchesB_[s].width() ? patchesB_[s] : patches_[s]);  // (not read)
  patch_.image("uPatches", patches_[s], GL_WRITE_ONLY);
  patch_.dispatch2D(patches_[s].width(), patches_[s].height());
  // Propagation, ping-pong between the two patch textures.
  const gpu::Texture* last = &patches_[s];
  for (int round = 0; round < params_.propagation; ++round) {
    const gpu::Texture* next = last == &patches_[s] ? &patchesB_[s] : &patches_[s];
    patch_.set("uJump", 1 << (params_.propagation - 1 - round));
    patch_.set("uIterations", params_.propagationIterations);
    patch_.sample("uPrevPatches", *last);
    patch_.image("uPatches", *next, GL_WRITE_ONLY);
    patch_.dispatch2D(next->width(), next->height());
    last = next;
  }
  return *last;
}

void GpuFlow::densify(int s, const FlowPyramid& ref, const FlowPyramid& other, const gpu::Texture& patches) {
  gpu::ScopedPass pass(timer_, "flow-densify");
  densify_.set("uStride", params_.patchStride);
  densify_.sample("uI0", ref.grad[s]);
  densify_.sample("uI1", other.raw[s], gpu::Filter::Linear);
  densify_.sample("uPatches", patches);
  densify_.image("uFlow", params_.refineIterations > 0 ? dense_[s] : refined_[s], GL_WRITE_ONLY);
  densify_.dispatch2D(dense_[s].width(), dense_[s].height());
}

const gpu::Texture& GpuFlow::compute(const FlowPyramid& ref, const FlowPyramid& other) {
  if (ref.width() != other.width() || ref.height() != other.height() || ref.raw.size() != other.raw.size())
    throw std::invalid_argument("GPU flow: the two frames differ in size");
  ensureLevels(ref.width(), ref.height());
  // Coarse to fine: each level starts from the coarser one's refined flow.
  for (int s = static_cast<int>(ref.raw.size()) - 1; s >= 0; --s) {
    densify(s, ref, other, searchPatches(s, ref, other));
    if (params_.refineIterations > 0) refine(s, ref, other);
  }
  return refined_[0];
}

cv::Mat readTexture(const gpu::Texture& t, int channels) {
  cv::Mat out(t.height(), t.width(), CV_32FC(channels));
  t.downloadRows(0, t.height(), channels, out.ptr<float>());
  return out;
}

cv::Mat GpuFlow::computeMat(const FlowPyramid& ref, const FlowPyramid& other) { return readTexture(compute(ref, other), 2); }

}  // namespace hedcut::motion
