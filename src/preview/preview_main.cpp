// hedcut-preview: a GLFW window on the same library and the same kind of context as the
// CLI (EGL, OpenGL 4.5 core), showing the pipeline's GPU textures directly: a compute pass
// turns the chosen stage into an RGBA8 picture and a framebuffer blit puts it on the
// window, with no read-back through the CPU. Settings change with keys and the still is
// re-rendered at once. --screenshot FILE renders, saves the window's contents and exits.
#include <CLI/CLI.hpp>
#include <epoxy/gl.h>  // before GLFW, which then leaves GL's headers alone
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <glm/glm.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <atomic>
#include <fstream>
#include <memory>
#include <string>

#include "app/manual.h"
#include "app/options.h"
#include "app/run_options.h"
#include "app/preset.h"
#include "gpu/gl.h"
#include "gpu/shaders.h"
#include "io/image_io.h"
#include "io/temp_name.h"
#include "job/video_job.h"
#include "video/av.h"
#include "video/reader.h"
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
  int afterView = 7;  // the view `v` goes back to from the input
  // The window's view of the picture: zoom 0 fits it to the window (never past 1:1),
  // otherwise window pixels per picture pixel about the centre (cx, cy), picture pixels.
  double zoom = 0.0, cx = 0.0, cy = 0.0;
  bool dragging = false;
  double dragX = 0.0, dragY = 0.0;
  int width = 0, height = 0;  // the picture's
  int autoSpacing = 0;        // the default rule's spacing for it; 0: one was given
  bool dirty = true;
  bool savePreset = false;
  // Clips: the settings are fixed while one runs; paused, and a single step asked for.
  bool clip = false;
  bool paused = false, step = false;
};

// The settings as a JSON preset (app/preset.h), written whole or not at all, and said.
// `autoSpacing`: the spacing is the default rule's for this picture, unchanged by the
// keys, and the preset leaves it out so that it keeps following each picture's size.
void writePreset(const std::string& path, const PipelineParams& p, int autoSpacing) {
  io::TempFile tmp(path);
  bool ok;
  {
    nlohmann::json j = app::presetJson(p);
    if (p.spacing == autoSpacing) j.erase("spacing");
    std::ofstream f(tmp.path());
    f << j.dump(2) << "\n";
    ok = static_cast<bool>(f);
  }
  if (ok && tmp.commit()) std::fprintf(stderr, "hedcut-preview: saved the settings to %s\n", path.c_str());
  else std::fprintf(stderr, "hedcut-preview: error: %s: cannot write the preset\n", path.c_str());
}

void onKey(GLFWwindow* w, int key, int, int action, int mods) {
  if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
  auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
  PipelineParams& p = s->params;
  const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
  bool changed = true;
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_8) {
    s->view = key - GLFW_KEY_1;
    if (s->view != 0) s->afterView = s->view;
    changed = false;
  } else if (key == GLFW_KEY_V) {  // before (the input) and after (the view shown)
    s->view = s->view == 0 ? s->afterView : 0;
    changed = false;
  } else if (key == GLFW_KEY_0) {  // fit the window again
    s->zoom = 0.0;
    changed = false;
  } else if (s->clip && key != GLFW_KEY_SPACE && key != GLFW_KEY_N && key != GLFW_KEY_P && key != GLFW_KEY_ESCAPE &&
             key != GLFW_KEY_Q) {
    changed = false;  // a running clip keeps the settings it started with
  } else if (key == GLFW_KEY_EQUAL || key == GLFW_KEY_KP_ADD) p.spacing = std::min(p.spacing + 1, 64);
  else if (key == GLFW_KEY_MINUS || key == GLFW_KEY_KP_SUBTRACT) p.spacing = std::max(p.spacing - 1, 2);
  // s_max keys change the relative form, so the look holds when the spacing keys follow;
  // an absolute s_max (--smax) is changed as such.
  else if (key == GLFW_KEY_RIGHT_BRACKET && p.sMax >= 0.0f) p.sMax = std::min(p.sMax + 0.25f, 100.0f);
  else if (key == GLFW_KEY_LEFT_BRACKET && p.sMax >= 0.0f) p.sMax = std::max(p.sMax - 0.25f, 0.0f);
  else if (key == GLFW_KEY_RIGHT_BRACKET) p.sMaxRelative = std::min(p.sMaxRelative + 1.0f / 24.0f, 16.0f);
  else if (key == GLFW_KEY_LEFT_BRACKET) p.sMaxRelative = std::max(p.sMaxRelative - 1.0f / 24.0f, 0.0f);
  else if (key == GLFW_KEY_I) p.isophoteLevels = (p.isophoteLevels + (shift ? 4 : 1)) % 5;
  // The keys change a still (a clip's settings are fixed), and a still with the coarse
  // start (the default) runs its coarse passes in place of --iterations.
  else if (key == GLFW_KEY_T && p.coarseStart())
    p.coarseIterations = std::clamp(p.coarseIterations + (shift ? -1 : 1), 1, 30);
  else if (key == GLFW_KEY_T) p.iterations = std::clamp(p.iterations + (shift ? -1 : 1), 1, 30);
  else if (key == GLFW_KEY_F) p.etf.iterations = std::clamp(p.etf.iterations + (shift ? -1 : 1), 0, 10);
  else if (key == GLFW_KEY_L) p.drawLines = !p.drawLines;
  else if (key == GLFW_KEY_SPACE) {
    s->paused = !s->paused;
    changed = false;
  } else if (key == GLFW_KEY_N) {
    s->step = true;
    changed = false;
  } else if (key == GLFW_KEY_P) {
    s->savePreset = true;
    changed = false;
  }
  else if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
    glfwSetWindowShouldClose(w, GLFW_TRUE);
    changed = false;
  } else changed = false;
  s->dirty = s->dirty || changed;
}

// The scale the view is drawn at: the zoom, or the largest that fits the window, at most 1:1.
double viewScale(const State& s, int fw, int fh) {
  if (s.zoom > 0.0) return s.zoom;
  return std::min({1.0, static_cast<double>(fw) / s.width, static_cast<double>(fh) / s.height});
}

// The wheel zooms about the cursor; a drag with the left button pans.
void onScroll(GLFWwindow* w, double, double dy) {
  auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
  int fw = 0, fh = 0, ww = 0, wh = 0;
  glfwGetFramebufferSize(w, &fw, &fh);
  glfwGetWindowSize(w, &ww, &wh);
  double mx = 0.0, my = 0.0;
  glfwGetCursorPos(w, &mx, &my);
  mx *= static_cast<double>(fw) / std::max(ww, 1);
  my *= static_cast<double>(fh) / std::max(wh, 1);
  const double old = viewScale(*s, fw, fh);
  if (s->zoom == 0.0) {
    s->cx = s->width / 2.0;
    s->cy = s->height / 2.0;
  }
  const double next = std::clamp(old * std::pow(1.25, dy), 0.05, 32.0);
  // The picture point under the cursor stays under it.
  const double px = s->cx + (mx - fw / 2.0) / old, py = s->cy + (my - fh / 2.0) / old;
  s->cx = px - (mx - fw / 2.0) / next;
  s->cy = py - (my - fh / 2.0) / next;
  s->zoom = next;
}

void onButton(GLFWwindow* w, int button, int action, int) {
  auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  s->dragging = action == GLFW_PRESS;
  glfwGetCursorPos(w, &s->dragX, &s->dragY);
}

void onCursor(GLFWwindow* w, double x, double y) {
  auto* s = static_cast<State*>(glfwGetWindowUserPointer(w));
  if (!s->dragging) return;
  int fw = 0, fh = 0, ww = 0, wh = 0;
  glfwGetFramebufferSize(w, &fw, &fh);
  glfwGetWindowSize(w, &ww, &wh);
  if (s->zoom == 0.0) {
    s->zoom = viewScale(*s, fw, fh);
    s->cx = s->width / 2.0;
    s->cy = s->height / 2.0;
  }
  const double perPx = static_cast<double>(fw) / std::max(ww, 1) / s->zoom;
  s->cx -= (x - s->dragX) * perPx;
  s->cy -= (y - s->dragY) * perPx;
  s->dragX = x;
  s->dragY = y;
}

std::string title(const State& s, double ms) {
  char iterations[32];
  if (s.params.coarseStart())
    std::snprintf(iterations, sizeof iterations, "%d coarse + %d", s.params.coarseIterations, s.params.fineIterations);
  else
    std::snprintf(iterations, sizeof iterations, "%d", s.params.iterations);
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "hedcut-preview: %s | d %d  s_max %.2f  isophotes %d  iterations %s  ETF %d  lines %s | %.0f ms",
                kViews[s.view].name, s.params.spacing, static_cast<double>(s.params.effectiveSMax()), s.params.isophoteLevels,
                iterations, s.params.etf.iterations, s.params.drawLines ? "on" : "off", ms);
  return buf;
}

const char* kHelp =
    "keys: 1 input, 2 tone, 3 line map, 4 field, 5 stripes t0, 6 stripes t1, 7 grid, 8 output; "
    "+/- spacing d; ] / [ s_max; i / I isophote levels; t / T stripe iterations (the coarse ones with the coarse "
    "start); f / F ETF iterations "
    "(field smoothness); l lines on/off; v before/after (the input and the view); the wheel zooms, a drag "
    "pans, 0 fits the window again; p saves the settings as a JSON preset; on a clip, space pauses "
    "and n steps one frame (settings are fixed while a clip runs); q or Esc quits";

// The window's view of one stage, on the GPU: the stage into an RGBA8 texture, then a blit.
struct Screen {
  GLFWwindow* window;
  const gpu::ComputeProgram& program;
  const gpu::Texture& view;
  const gpu::Framebuffer& fbo;
  gpu::Texture& scaled;  // the output drawn at the view's size, for a working size

  void render(const Pipeline& pipeline, View v, int spacing) const {
    const PipelineParams& p = pipeline.params();
    // The output of the mosaic style is its colour picture; the hedcut's is in its ink and
    // paper, as the CLI writes it (no paper: on white).
    if (v.stage == Stage::Output && p.style == Style::Mosaic) v = {v.name, Stage::Mosaic, 5, 0};
    else if (v.stage == Stage::Output) v.mode = 6;
    const auto rgb = [](const std::array<std::uint8_t, 3>& c) {
      return glm::vec3(static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2]));
    };
    program.set("uInk", rgb(p.ink));
    program.set("uPaper", p.paperNone ? glm::vec3(255.0f) : rgb(p.paper));
    program.set("uMode", v.mode);
    program.set("uChannel", v.channel);
    program.set("uSpacing", static_cast<float>(spacing));
    // A picture drawn from its working size (hedcut::workingSize): the output drawn at the
    // window's picture size as the CLI draws it, the other stages' working pixels
    // stretched to it (preview_view.comp).
    const bool working = pipeline.texture(Stage::Output).width() != view.width();
    if (working && v.stage == Stage::Output) {
      pipeline.renderInto(scaled, view.width(), view.height());
      program.sample("uSource", scaled);
    } else {
      program.sample("uSource", pipeline.texture(v.stage));
    }
    program.image("uView", view, GL_WRITE_ONLY);
    program.dispatch2D(view.width(), view.height());
    glMemoryBarrier(GL_FRAMEBUFFER_BARRIER_BIT);
  }
  // The view at the state's zoom and centre, the rest of the window grey.
  void blit(const State& s) const {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glClearColor(0.25f, 0.25f, 0.25f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const double k = viewScale(s, fw, fh);
    const double cx = s.zoom > 0.0 ? s.cx : s.width / 2.0, cy = s.zoom > 0.0 ? s.cy : s.height / 2.0;
    // The picture's part in the window, in picture pixels, and where it lands.
    const double x0 = std::max(0.0, cx - fw / (2.0 * k)), x1 = std::min<double>(s.width, cx + fw / (2.0 * k));
    const double y0 = std::max(0.0, cy - fh / (2.0 * k)), y1 = std::min<double>(s.height, cy + fh / (2.0 * k));
    if (x1 > x0 && y1 > y0) {
      const auto wx = [&](double x) { return static_cast<GLint>(std::lround((x - cx) * k + fw / 2.0)); };
      const auto wy = [&](double y) { return static_cast<GLint>(std::lround(fh / 2.0 - (y - cy) * k)); };
      glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
      // Row 0 of a texture is the picture's top, the window's origin is bottom left.
      glBlitFramebuffer(static_cast<GLint>(std::floor(x0)), static_cast<GLint>(std::floor(y0)),
                        static_cast<GLint>(std::ceil(x1)), static_cast<GLint>(std::ceil(y1)), wx(std::floor(x0)),
                        wy(std::floor(y0)), wx(std::ceil(x1)), wy(std::ceil(y1)), GL_COLOR_BUFFER_BIT,
                        k >= 1.0 ? GL_NEAREST : GL_LINEAR);
    }
    gpu::checkGl("preview: show the view");
  }
  // The window's back buffer as a PNG.
  void save(const std::string& path) const {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(window, &fw, &fh);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
    cv::Mat rgba(fh, fw, CV_8UC4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, fw, fh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data);
    gpu::checkGl("preview: read the window");
    cv::Mat flipped, bgrOut;
    cv::flip(rgba, flipped, 0);
    cv::cvtColor(flipped, bgrOut, cv::COLOR_RGBA2BGR);
    io::writeImageAtomic(path, bgrOut);
    std::fprintf(stderr, "hedcut-preview: wrote %s (%d x %d)\n", path.c_str(), fw, fh);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{std::string("live preview of a hedcut still: the pipeline's GPU textures in a window, re-rendered as "
                           "settings change. ") + kHelp};
  app::RunOptions run;  // the pipeline's options and --dots-across, as the CLI takes them
  // The preview's own options, one row each (app/option_table.h), as the CLI's are.
  struct PreviewOptions {
    std::string input, clipOut, screenshot, keys, presetOut = "hedcut-preset.json";
    int view = 8;
  };
  PreviewOptions po;
  using P = PreviewOptions;
  static const std::vector<app::OptionRow<P>> previewRows{
      app::plainRow<P>(app::kAll, [](auto& o) -> auto& { return o.input; }, [](CLI::App& a, auto& v) {
        return a.add_option("input", v, "input image, or a clip (played as it converts)")->required();
      }),
      app::plainRow<P>(app::kAll, [](auto& o) -> auto& { return o.clipOut; }, [](CLI::App& a, auto& v) {
        return a.add_option("-o,--output", v, "clips: where the conversion is written (default: a temporary file, removed)");
      }),
      app::plainRow<P>(app::kAll, [](auto& o) -> auto& { return o.screenshot; }, [](CLI::App& a, auto& v) {
        return a.add_option("--screenshot", v, "render, save the window's contents as this PNG and exit");
      }),
      app::plainRow<P>(app::kAll, [](auto& o) -> auto& { return o.keys; }, [](CLI::App& a, auto& v) {
        return a.add_option("--keys", v,
                            "keys pressed at the start, as typed (\"v\", \"++l\"): scripted screenshots, and the tests");
      }),
      app::plainRow<P>(app::kAll, [](auto& o) -> auto& { return o.view; }, [](CLI::App& a, auto& v) {
        return a.add_option("--view", v, "the view to show first (1 input ... 8 output)")->check(app::range(1, 8));
      }),
      app::plainRow<P>(app::kAll, [](auto& o) -> auto& { return o.presetOut; }, [](CLI::App& a, auto& v) {
        return a.add_option("--save-preset", v,
                            "where the p key saves the settings as a JSON preset (hedcut --preset FILE loads it); with "
                            "--screenshot, given explicitly, the starting settings are saved there too")
            ->capture_default_str();
      }),
  };
  app::bindRows(app, po, previewRows, app::kAll);
  const std::string &input = po.input, &screenshot = po.screenshot, &keys = po.keys, &presetOut = po.presetOut;
  std::string& clipOut = po.clipOut;  // a clip's conversion goes to a temporary when not given
  const int& view = po.view;
  app::addPipelineOptions(app, run.params, app::kStill);  // a still: no video options
  app::addRunOptionsNamed(app, run, {"dots-across", "help-man", "bash-completion"});
  app::addPresetOption(app);
  const app::ManPage page{"hedcut-preview", "live preview of a hedcut still or clip",
                          std::string("hedcut ") + HEDCUT_VERSION,
                          {"INPUT [OPTIONS]"},
                          {app::ManSection{"EXAMPLES",
                                           "  hedcut-preview portrait.jpg --preset newspaper\n"
                                           "  hedcut-preview portrait.jpg --view 4 --screenshot field.png\n"
                                           "  hedcut-preview clip.mp4 -o clip-hedcut.mp4"},
                           app::ManSection{"SEE ALSO", "hedcut(1)"}}};
  try {
    app.parse(argc, argv);
    app::finishRunOptions(app, run);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (const int rc = app::printManual(app, run.helpMan, run.bashCompletion, page, {{"preset", app::namedPresets()}}); rc >= 0)
      return rc;
    const std::string unknown = app::unknownOptionText(app, e);
    std::fprintf(stderr, "hedcut-preview: error: %s\n", unknown.empty() ? app::presetErrorText(e.what()).c_str() : unknown.c_str());
    return 2;
  }
  if (const int rc = app::printManual(app, run.helpMan, run.bashCompletion, page, {{"preset", app::namedPresets()}}); rc >= 0)
    return rc;
  const bool presetAsked = app.count("--save-preset") > 0;

  cv::Mat bgr;
  std::unique_ptr<video::VideoReader> reader;
  const bool clip = job::isVideoPath(input);
  int width = 0, height = 0;
  try {
    if (clip) {
      av_log_set_level(AV_LOG_QUIET);
      reader = std::make_unique<video::VideoReader>(input);
      width = reader->info().width;
      height = reader->info().height;
    } else {
      bgr = io::loadImage(input, 40'000'000);
      width = bgr.cols;
      height = bgr.rows;
    }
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
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  // The window fits the screen's work area (a 2000-px photo does not open 2000 px wide),
  // the picture's aspect kept; the view inside it zooms and pans.
  int winW = width, winH = height;
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) {
    int ax = 0, ay = 0, aw = 0, ah = 0;
    glfwGetMonitorWorkarea(monitor, &ax, &ay, &aw, &ah);
    if (aw > 0 && ah > 0) {
      const double fit = std::min({1.0, 0.9 * aw / width, 0.9 * ah / height});
      winW = std::max(1, static_cast<int>(width * fit));
      winH = std::max(1, static_cast<int>(height * fit));
    }
  }
  // The CLI's context type first (EGL), the window system's own if that fails.
  glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
  GLFWwindow* window = glfwCreateWindow(winW, winH, "hedcut-preview", nullptr, nullptr);
  const char* api = "EGL";
  if (!window) {
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_NATIVE_CONTEXT_API);
    window = glfwCreateWindow(winW, winH, "hedcut-preview", nullptr, nullptr);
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
    state.params = app::paramsForPicture(run, width, height);  // the spacing from its size, as the CLI's
    if (run.autoSpacing) state.autoSpacing = state.params.spacing;
    state.view = view - 1;
    if (state.view != 0) state.afterView = state.view;
    state.clip = clip;
    state.width = width;
    state.height = height;
    glfwSetWindowUserPointer(window, &state);
    glfwSetKeyCallback(window, onKey);
    glfwSetScrollCallback(window, onScroll);
    glfwSetMouseButtonCallback(window, onButton);
    glfwSetCursorPosCallback(window, onCursor);
    for (const char c : keys) {
      int key = GLFW_KEY_UNKNOWN, mods = 0;
      if (c >= 'a' && c <= 'z') key = GLFW_KEY_A + (c - 'a');
      else if (c >= 'A' && c <= 'Z') key = GLFW_KEY_A + (c - 'A'), mods = GLFW_MOD_SHIFT;
      else if (c >= '0' && c <= '9') key = GLFW_KEY_0 + (c - '0');
      else if (c == '+' || c == '=') key = GLFW_KEY_EQUAL;
      else if (c == '-') key = GLFW_KEY_MINUS;
      else if (c == '[') key = GLFW_KEY_LEFT_BRACKET;
      else if (c == ']') key = GLFW_KEY_RIGHT_BRACKET;
      else if (c == ' ') key = GLFW_KEY_SPACE;
      else throw std::invalid_argument(std::string("--keys: no key for '") + c + "'");
      onKey(window, key, 0, GLFW_PRESS, mods);
    }
    std::fprintf(stderr, "hedcut-preview: %s (%s context)\n%s\n", reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                 api, kHelp);
    const gpu::ComputeProgram viewProgram("preview_view.comp", gpu::shaderSource("preview_view.comp"));
    gpu::Texture viewTex(width, height, GL_RGBA8);
    gpu::Framebuffer fbo;
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo.id());
    glFramebufferTexture2D(GL_READ_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, viewTex.id(), 0);
    gpu::Texture scaledOutput;
    const Screen screen{window, viewProgram, viewTex, fbo, scaledOutput};
    if (clip) {
      // The conversion plays as it runs: the frame loop calls back on this thread after
      // every frame, with the pipeline whose textures hold it.
      std::atomic<bool> stop{false};
      std::string tmpDir;
      if (clipOut.empty()) {
        char dir[] = "/tmp/hedcut-preview-XXXXXX";
        if (!mkdtemp(dir)) throw std::runtime_error("cannot make a temporary folder for the conversion");
        tmpDir = dir;
        clipOut = tmpDir + "/preview.mkv";
      }
      job::VideoJobOptions o;
      o.input = input;
      o.output = clipOut;
      job::VideoJobCallbacks cb;
      cb.warn = [](const std::string& w) { std::fprintf(stderr, "hedcut-preview: warning: %s\n", w.c_str()); };
      auto onFrame = [&](const Pipeline& pipeline, const job::VideoJobProgress& p) {
        char buf[200];
        // While paused the frame stays; it is rendered again only for another view.
        for (int shown = -1;;) {
          if (shown != state.view) {
            screen.render(pipeline, kViews[state.view], pipeline.params().spacing);
            shown = state.view;
          }
          if (state.savePreset) {
            state.savePreset = false;
            writePreset(presetOut, state.params, state.autoSpacing);
          }
          const double fps = static_cast<double>(p.done) / std::max(p.elapsedSeconds, 1e-9);
          std::snprintf(buf, sizeof buf, "hedcut-preview: %s | frame %lld/%s %s | %.2f fps%s", kViews[state.view].name,
                        static_cast<long long>(p.done), p.total > 0 ? std::to_string(p.total).c_str() : "?",
                        p.warm ? "warm" : "cold", fps, state.paused ? " | paused (space, n)" : "");
          glfwSetWindowTitle(window, buf);
          screen.blit(state);
          glfwSwapBuffers(window);
          if (!state.paused || glfwWindowShouldClose(window)) glfwPollEvents();
          else glfwWaitEventsTimeout(0.25);
          if (glfwWindowShouldClose(window)) stop.store(true);
          if (state.step) {
            state.step = false;
            break;
          }
          if (!state.paused || stop.load()) break;
        }
      };
      const job::VideoJobResult r = job::runVideoJob(o, state.params, *reader, stop, cb, onFrame);
      std::fprintf(stderr, "hedcut-preview: %lld frames%s\n", static_cast<long long>(r.framesWritten),
                   tmpDir.empty() ? (" written to " + clipOut).c_str() : "");
      if (!screenshot.empty()) {  // the last frame's view is still in viewTex
        screen.blit(state);
        screen.save(screenshot);
      }
      if (!tmpDir.empty()) {
        std::remove(clipOut.c_str());
        rmdir(tmpDir.c_str());
      }
    } else {
      std::unique_ptr<Pipeline> pipeline;
      double ms = 0.0;
      int shownView = -1;
      while (!glfwWindowShouldClose(window)) {
        if (state.dirty) {
          // Spacing and radius are compile-time defines of the stripe programs: a new
          // pipeline for every change keeps one path for all of them. The old one goes
          // first, so that the new one takes the programs it gives back (gpu/program_pool.h)
          // and compiles only those the change needs.
          const auto t0 = std::chrono::steady_clock::now();
          pipeline.reset();
          // At the CLI's working size (hedcut::workingSize), so that the preview shows its
          // lattice; the window shows the working pixels.
          const WorkingSize work = workingSize(state.params, bgr.cols, bgr.rows, kDefaultWorkSpacing);
          cv::Mat working = bgr;
          if (work.reduced()) cv::resize(bgr, working, cv::Size(work.width, work.height), 0, 0, cv::INTER_AREA);
          pipeline = std::make_unique<Pipeline>(workingParams(state.params, work, kDefaultWorkSpacing));
          pipeline->run(working);
          // As the CLI draws a working copy at the picture's size: with the feedback's
          // round on that drawing (Pipeline::refitAt).
          if (work.reduced()) pipeline->refitAt(bgr.cols, bgr.rows);
          ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
          state.dirty = false;
          shownView = -1;
        }
        if (state.savePreset || (!screenshot.empty() && presetAsked)) {
          state.savePreset = false;
          writePreset(presetOut, state.params, state.autoSpacing);
        }
        if (shownView != state.view) {
          screen.render(*pipeline, kViews[state.view], pipeline->params().spacing);
          glfwSetWindowTitle(window, title(state, ms).c_str());
          shownView = state.view;
        }
        screen.blit(state);
        if (!screenshot.empty()) {
          screen.save(screenshot);
          break;
        }
        glfwSwapBuffers(window);
        glfwWaitEventsTimeout(0.5);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hedcut-preview: error: %s\n", e.what());
    code = 1;
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return code;
}
