#include "gpu/shaders.h"

#include <stdexcept>

namespace hedcut::gpu {

std::string shaderSource(const std::string& name, const std::string& defines) {
  for (const detail::EmbeddedShader* s = detail::kEmbeddedShaders; s->name; ++s) {
    if (name != s->name) continue;
    std::string src = s->source;
    if (defines.empty()) return src;
    const size_t v = src.find("#version");
    const size_t eol = v == std::string::npos ? 0 : src.find('\n', v) + 1;
    src.insert(eol, defines);
    return src;
  }
  throw std::out_of_range("no embedded shader named " + name);
}

}  // namespace hedcut::gpu
