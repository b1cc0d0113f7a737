#pragma once
// Compiled programs kept for the next pipeline on the same context.
//
// A batch of stills makes a pipeline per input, and the preview one per change of
// settings; compiling every program again cost each later input of a batch a good share
// of its time on llvmpipe (docs/benchmarks.md, "Programs and pages kept across a batch"). A
// pipeline takes its programs from the pool and gives them back when it goes. A program
// has one holder at a time, and comes out of the pool as a fresh link leaves it: every
// uniform of its default block zero (samplers, images and storage blocks keep the
// bindings their layout qualifiers give), so no holder sees what the one before set.
#include <memory>
#include <string>

#include "gpu/gl.h"

namespace hedcut::gpu {

class ProgramPool {
 public:
  // Gives the program back to the pool of the context it was made on (the deleter
  // carries that context and the program's key).
  struct GiveBack {
    void* context = nullptr;  // the EGLContext
    std::string key;          // the label, a NUL, the source
    void operator()(ComputeProgram* p) const noexcept;
  };
  using Handle = std::unique_ptr<ComputeProgram, GiveBack>;

  // The program `label` of `source` for the current context: from the pool when one is
  // there (uniforms reset), compiled otherwise (throws GlError as ComputeProgram does).
  static Handle take(const std::string& label, const std::string& source, glm::ivec2 run = glm::ivec2(1));
  // Deletes every pooled program of the current context; GpuContext calls it while its
  // context is still current, before destroying it. Programs still held are deleted by
  // their holders as before.
  static void clearCurrent() noexcept;
  // Programs waiting in the pool for the current context (for tests).
  static int pooledForCurrent();
};

// Sets every default-block uniform of `program` to zero, as a fresh link leaves them.
void resetUniforms(GLuint program);

}  // namespace hedcut::gpu
