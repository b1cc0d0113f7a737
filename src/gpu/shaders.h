#pragma once
// Shaders embedded at build time (cmake/EmbedShaders.cmake), looked up by file name.
#include <string>

namespace hedcut::gpu {

namespace detail {
struct EmbeddedShader {
  const char* name;
  const char* source;
};
extern const EmbeddedShader kEmbeddedShaders[];
}  // namespace detail

// The source of shaders/<name> with `defines` (lines such as "#define FOO 1\n") inserted
// after its #version line; variants come from defines, not copies. Throws
// std::out_of_range for an unknown name.
std::string shaderSource(const std::string& name, const std::string& defines = {});

}  // namespace hedcut::gpu
