// hedcut-shader-variants OUT_DIR: writes every compute program the pipeline compiles, with
// its generated defines in place (pipeline.h: programVariants), for the default
// parameters and for other spacings and radii, as OUT_DIR/<program>[-<variant>]-d<d>-r<r>.comp,
// so that the build validates the sources the driver really gets with glslangValidator,
// not only each file's default form. Needs no GPU.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "pipeline/pipeline.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  int written = 0;
  // The paper's d = r = 6, small and large spacings, and a radius apart from d.
  const std::pair<int, int> cases[] = {{6, 0}, {2, 0}, {4, 0}, {12, 0}, {16, 0}, {6, 3}, {8, 12}};
  for (const auto& [d, r] : cases) {
    for (const bool adaptive : {false, true}) {
      hedcut::PipelineParams p;
      p.spacing = d;
      p.radius = r;
      // With every optional program in (a pipeline compiles those only for these settings),
      // and the programs both with and without tone-adaptive spacing, a define.
      p.style = hedcut::Style::Mosaic;
      p.tone.background = hedcut::Background::Paper;
      p.enhanceDots = true;
      p.adaptive.enabled = adaptive;
      p.coarseIterations = 5;  // the coarse start's programs, where coarseStart() takes them
      for (const hedcut::ProgramVariant& v : hedcut::programVariants(p)) {
        std::string name = v.key;
        for (char& c : name)
          if (c == '#') c = '-';
        const std::string base = name.substr(0, name.find(".comp")) + name.substr(name.find(".comp") + 5);
        const std::filesystem::path out =
            dir / (base + "-d" + std::to_string(d) + "-r" + std::to_string(r) + (adaptive ? "-adaptive" : "") + ".comp");
        std::ofstream f(out);
        f << v.source;
        if (!f) {
          std::fprintf(stderr, "hedcut-shader-variants: error: %s: cannot write\n", out.c_str());
          return 1;
        }
        ++written;
      }
    }
  }
  std::printf("%d program sources in %s\n", written, dir.c_str());
  return 0;
}
