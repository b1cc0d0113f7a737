#include "pipeline/stages.h"

namespace hedcut::detail {

MosaicStage::MosaicStage(const Programs& programs, const PipelineParams& params, gpu::PassTimer& timer)
    : params_(params),
      timer_(timer),
      stats_(programs["cell_stats.comp"]),
      mosaic_(programs["mosaic.comp"]) {}

void MosaicStage::resize(int w, int h) {
  gpu::ensureTexture(colour, w, h, GL_RGBA32F);
  if (w != w_ || h != h_) {
    cells_ = gpu::Buffer(4 * sizeof(GLuint) * static_cast<size_t>(w) * static_cast<size_t>(h));
    inscribed_ = gpu::Buffer(sizeof(GLuint) * static_cast<size_t>(w) * static_cast<size_t>(h));
  }
  w_ = w;
  h_ = h;
}

void MosaicStage::render(const gpu::Texture& seeds, const gpu::Texture& rgb, const gpu::Texture& field) {
  ScopedPass pass(timer_, "mosaic");
  const GLuint zero = 0;
  glClearNamedBufferData(cells_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &zero);
  const GLuint far = 0x7f7fffffu;  // FLT_MAX's bits: no edge seen yet
  glClearNamedBufferData(inscribed_.id(), GL_R32UI, GL_RED_INTEGER, GL_UNSIGNED_INT, &far);
  stats_.sample("uSeeds", seeds);
  stats_.sample("uRgb", rgb);
  stats_.sample("uField", field);
  stats_.storage("Cells", cells_);
  stats_.storage("Inscribed", inscribed_);
  stats_.dispatch2D(w_, h_);
  mosaic_.set("uGap", params_.tileGap);
  mosaic_.set("uDelta", params_.delta);
  const auto& pp = params_.paper;
  mosaic_.set("uPaper", glm::vec3(pp[0], pp[1], pp[2]) / 255.0f);
  mosaic_.sample("uSeeds", seeds);
  mosaic_.sample("uField", field);
  mosaic_.storage("Cells", cells_);
  mosaic_.storage("Inscribed", inscribed_);
  mosaic_.image("uOut", colour, GL_WRITE_ONLY);
  mosaic_.dispatch2D(w_, h_);
}

}  // namespace hedcut::detail
