// hedcut-preview: a GLFW window on the same library and the same kind of context as the
// CLI (EGL, OpenGL 4.5 core), showing the pipeline's GPU textures directly: a compute pass
// turns the chosen stage into an RGBA8 picture and a framebuffer blit puts it on the
// window, with no read-back through the CPU. Settings change with keys and the still is
// re-rendered at once. --screenshot FILE renders, saves the window's contents and exits.
#include <CLI/CLI.hpp>
#include <epoxy/gl.h>  // before GLFW, which then leaves GL's headers alone
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "app/options.h"
#include "app/preset.h"
#include "gpu/gl.h"
#include "gpu/shaders.h"
#include "io/image_io.h"
#include "io/temp_name.h"
#include "pipeline/pipeline.h"

using namespace hedcut;

namespace {

struct View {
  const char* name;
  Stage stage;
  int mode, channel;
};
// Keys 1 to 8 (preview_view.comp's modes).
const View kViews[] = {
    {"input (luminance)", Stage::Luminance, 0, 0}, {"tone", Stage::Tone, 0, 0},
    {"line map", Stage::Lines, 0, 0},              {"field (orientation as hue)", Stage::Field, 3, 0},
    {"stripes t0", Stage::Grid, 2, 0},             {"stripes t1", Stage::Grid, 2, 1},
    {"grid (t0 red, t1 green)", Stage::Grid, 4, 0}, {"output", Stage::Output, 0, 0},
};

struct State {
  PipelineParams params;
  int view = 7;
  bool dirty = true;
  bool savePreset = false;
};

// The settings as a JSON preset (app/preset.h), written whole or not at all.
bool writePreset(const std::string& path, const PipelineParams& p) {
  io::TempFile tmp(path);
  {
    std::ofstream f(tmp.path());
    f << app::presetJson(p).dump(2) << "\n";
    if (!f) return false;
  }
  return tmp.commit();
}

void onKey(GLFWwindow* w, int key, int, int action, int mods) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
  PipelineParams& p = s->params;
  const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
  bool changed = true;
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_8) {
    s->view = key - GLFW_KEY_1;
    changed = false;
  } else if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_KP_ADD) p.spacing = std::min(p.spacing + 1, 64);
  else if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) p.spacing = std::max(p.spacing - 1, 2);
  else if (key == GLFW_KEY_RIGHT_BRACKET) p.sMax = std::min(p.sMax + 0.25f, 100.0f);
  else if (key == GLFW_KEY_LEFT_BRACKET) p.sMax = std::max(p.sMax - 0.25f, 0.0f);
  else if (key == GLFW_KEY_I) p.isophoteLevels = (p.isophoteLevels + (shift ? 4 : 1)) % 5;
  else if (key == GLFW_KEY_T) p.iterations = std::clamp(p.iterations + (shift ? -1 : 1), 1, 30);
  else if (key == GLFW_KEY_F) p.etf.iterations = std::clamp(p.etf.iterations + (shift ? -1 : 1), 0, 10);
  else if (key == GLFW_KEY_L) p.drawLines = !p.drawLines;
  else if (key == GLFW_KEY_P) {
    s->savePreset = true;
    changed = false;
  }
  else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
    glfwSetWindowShouldClose(w, GLFW_TRUE);
    changed = false;
  } else changed = false;
  s->dirty = s->dirty || changed;
}

std::string title(const State& s, double ms) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "hedcut-preview: %s | d %d  s_max %.2f  isophotes %d  iterations %d  ETF %d  lines %s | %.0f ms",
                kViews[s.view].name, s.params.spacing, static_cast<double>(s.params.sMax), s.params.isophoteLevels,
                s.params.iterations, s.params.etf.iterations, s.params.drawLines ? "on" : "off", ms);
  return buf;
}

const char* kHelp =
    "keys: 1 input, 2 tone, 3 line map, 4 field, 5 stripes t0, 6 stripes t1, 7 grid, 8 output; "
    "+/- spacing d; ] / [ s_max; i / I isophote levels; t / T stripe iterations; f / F ETF iterations "
    "(field smoothness); l lines on/off; p saves the settings as a JSON preset; q or Esc quits";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{std::string("live preview of a hedcut still: the pipeline's GPU textures in a window, re-rendered as "
                           "settings change. ") + kHelp};
  std::string input, screenshot;
  PipelineParams params;
  app.add_option("input", input, "input image")->required();
  app.add_option("--screenshot", screenshot, "render, save the window's contents as this PNG and exit");
  int view = 8;
  app.add_option("--view", view, "the view to show first (1 input ... 8 output)")->check(CLI::Range(1, 8));
  std::string presetOut = "hedcut-preset.json";
  app.add_option("--save-preset", presetOut,
                 "where the p key saves the settings as a JSON preset (hedcut --preset FILE loads it); with "
                 "--screenshot, given explicitly, the starting settings are saved there too")
      ->capture_default_str();
  app::addPipelineOptions(app, params);
  app::addPresetOption(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hedcut-preview: error: %s\n", app::presetErrorText(e.what()).c_str());
    return 2;
  }
  const bool presetAsked = app.count("--save-preset") > 0;

  cv::Mat bgr;
  try {
    bgr = io::loadImage(input, 40'000'000);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hedcut-preview: error: %s: %s\n", input.c_str(), e.what());
    return 1;
  }
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((!display || !*display) && (!wayland || !*wayland)) {
    std::fprintf(stderr, "hedcut-preview: error: no display (DISPLAY is not set); run it in a desktop session or "
                         "under Xvfb, or use hedcut for files\n");
    return 1;
  }
  if (!glfwInit()) {
    std::fprintf(stderr, "hedcut-preview: error: no display: GLFW could not connect to %s\n", display ? display : "");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  // The CLI's context type first (EGL), the window system's own if that fails.
  glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
  GLFWwindow* window = glfwCreateWindow(bgr.cols, bgr.rows, "hedcut-preview", nullptr, nullptr);
  const char* api = "EGL";
  if (!window) {
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_NATIVE_CONTEXT_API);
    window = glfwCreateWindow(bgr.cols, bgr.rows, "hedcut-preview", nullptr, nullptr);
    api = "native";
  }
  if (!window) {
    std::fprintf(stderr, "hedcut-preview: error: GPU: no OpenGL 4.5 core context for a window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  int code = 0;
  try {
    State state;
    state.params = params;
    state.view = view - 1;
    glfwSetWindowUserPointer(window, &state);
    glfwSetKeyCallback(window, onKey);
    std::fprintf(stderr, "hedcut-preview: %s (%s context)\n%s\n", reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                 api, kHelp);
    const gpu::ComputeProgram viewProgram("preview_view.comp", gpu::shaderSource("preview_view.comp"));
    gpu::Texture viewTex(bgr.cols, bgr.rows, GL_RGBA8);
    gpu::Framebuffer fbo;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, viewTex.id(), 0);
    std::unique_ptr<Pipeline> pipeline;
    double ms = 0.0;
    int shownView = -1;
    while (!glfwWindowShouldClose(window)) {
      if (state.dirty) {
        // Spacing and radius are compile-time defines of the stripe programs: a new
        // pipeline for every change keeps one path for all of them.
        const auto t0 = std::chrono::steady_clock::now();
        pipeline = std::make_unique<Pipeline>(state.params);
        pipeline->run(bgr);
        ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        state.dirty = false;
        shownView = -1;
      }
      if (state.savePreset || (!screenshot.empty() && presetAsked)) {
        state.savePreset = false;
        if (writePreset(presetOut, state.params)) std::fprintf(stderr, "hedcut-preview: saved the settings to %s\n", presetOut.c_str());
        else std::fprintf(stderr, "hedcut-preview: error: %s: cannot write the preset\n", presetOut.c_str());
      }
      if (shownView != state.view) {
        const View& v = kViews[state.view];
        viewProgram.set("uMode", v.mode);
        viewProgram.set("uChannel", v.channel);
        viewProgram.set("uSpacing", static_cast<float>(state.params.spacing));
        gpu::bindSampler(0, pipeline->texture(v.stage), false);
        gpu::bindImage(0, viewTex, GL_WRITE_ONLY);
        viewProgram.dispatch2D(bgr.cols, bgr.rows);
        glMemoryBarrier(GL_FRAMEBUFFER_BARRIER_BIT);
        glfwSetWindowTitle(window, title(state, ms).c_str());
        shownView = state.view;
      }
      int fw = 0, fh = 0;
      glfwGetFramebufferSize(window, &fw, &fh);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
      glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
      // Row 0 of a texture is the picture's top, the window's origin is bottom left.
      glBlitFramebuffer(0, 0, bgr.cols, bgr.rows, 0, fh, fw, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      gpu::checkGl("preview: show the view");
      if (!screenshot.empty()) {
        glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
        glReadBuffer(GL_BACK);
        cv::Mat rgba(fh, fw, CV_8UC4);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
        gpu::checkGl("preview: read the window");
        cv::Mat flipped, bgrOut;
        cv::flip(rgba, flipped, 0);
        cv::cvtColor(flipped, bgrOut, cv::COLOR_RGBA2BGR);
        io::writeImageAtomic(screenshot, bgrOut);
        std::fprintf(stderr, "hedcut-preview: wrote %s (%d x %d)\n", screenshot.c_str(), fw, fh);
        break;
      }
      glfwSwapBuffers(window);
      glfwWaitEventsTimeout(0.5);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hedcut-preview: error: %s\n", e.what());
    code = 1;
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}
