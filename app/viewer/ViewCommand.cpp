// terracast view STORE: the interactive viewer (issue 6), its window loop (issue 10). A GLFW window
// (OpenGL 4.5 core) showing the same streamed ray caster as `render`: the keys and the mouse drive
// the model (ViewerModel.h: navigation, options, screenshots), the HUD (Hud.h) draws over the
// image, a command script (Script.h) runs a line at a time between frames.
//
// Keys: W/S/A/D fly, Q/E down/up, Shift x5, right mouse drag look, left mouse drag orbit the point
// under the cursor, wheel zoom towards the cursor, G goto (typed on stdin), 1..7 view modes,
// R refinement, V vsync, P screenshot, F record a flight (CSV), H help, F1 HUD, Esc quit.
#include <epoxy/gl.h>  // before GLFW, which must not pull in GL/gl.h itself
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <memory>
#include <utility>

#include "app/cli/Args.h"
#include "app/cli/CommandLine.h"
#include "app/cli/Commands.h"
#include "app/render/ImageFiles.h"
#include "app/viewer/Hud.h"
#include "app/viewer/Script.h"
#include "app/viewer/ViewerModel.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "geo/Goto.h"

namespace tc::cli {

namespace {

using viewer::ViewerModel;

/// The GLFW window and what the frame loop keeps between frames. Teardown in GL order: the HUD
/// and the caster while the context lives, then the window, then GLFW.
struct Window {
  explicit Window(ViewerModel& m) : model(m) {}
  ~Window() {
    hud.reset();
    model.stopRendering();
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (glfw) glfwDestroyWindow(glfw);
    glfwTerminate();
  }
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  ViewerModel& model;
  GLFWwindow* glfw = nullptr;
  GLuint fbo = 0;
  std::unique_ptr<viewer::Hud> hud;
  bool vsync = true, quit = false;
  double lastX = 0, lastY = 0;  // the cursor at the last frame
  bool looking = false, orbiting = false;
  double pressX = 0, pressY = 0;  // where the left button went down
  bool dragged = false;           // it has moved more than a click's few pixels since
  render::FrameTiming lastFrame;
  int waited = 0;  // frames drawn in a script's wait so far
};

Window& of(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

/// The choice after `value` in an option's list (R cycles the refinement).
std::string nextChoice(const char* option, const std::string& value) {
  const std::vector<const char*>& c = render::findOption(option)->choices;
  for (size_t i = 0; i < c.size(); ++i)
    if (value == c[i]) return c[(i + 1) % c.size()];
  return c.front();
}

void onKey(Window& w, int key) {
  ViewerModel& m = w.model;
  if (key == GLFW_KEY_F1) w.hud->visible = !w.hud->visible;
  if (key == GLFW_KEY_ESCAPE) w.quit = true;
  if (key == GLFW_KEY_P) {
    m.screenshot("terracast-screenshot.png");
    std::printf("screenshot terracast-screenshot.png (+ .json: terracast render --from-json ...)\n");
  }
  if (key == GLFW_KEY_V) glfwSwapInterval((w.vsync = !w.vsync) ? 1 : 0);
  if (key >= GLFW_KEY_1 && key <= GLFW_KEY_7) {
    const std::vector<const char*>& modes = render::findOption("mode")->choices;
    if (size_t(key - GLFW_KEY_1) < modes.size()) m.setOption("mode", modes[size_t(key - GLFW_KEY_1)]);
  }
  if (key == GLFW_KEY_R) m.setOption("refine", nextChoice("refine", m.option("refine")));
  if (key == GLFW_KEY_O || key == GLFW_KEY_HOME) m.home(true);
  if (key == GLFW_KEY_M) w.hud->measuring = !w.hud->measuring;
  if (key == GLFW_KEY_BACKSPACE) m.measureUndo();
  if (key == GLFW_KEY_DELETE) m.measureClear();  // the whole globe (or store) again
  if (key == GLFW_KEY_G) {
    std::printf("goto (decimal, DMS, UTM or MGRS): ");
    std::fflush(stdout);
    std::string line;
    if (std::getline(std::cin, line)) m.gotoText(line, ViewerModel::kGotoRangeM, true);
  }
  if (key == GLFW_KEY_F && !m.toggleRecording("terracast-flight.csv"))
    std::printf("flight recorded to %s (terracast render STORE --flight %s ... or view --play)\n",
                m.recordPath().c_str(), m.recordPath().c_str());
  if (key == GLFW_KEY_H) {
    w.hud->help = !w.hud->help;
    std::printf(
        "W/S/A/D fly, Q/E down/up, Shift x5, right drag look, left drag orbit, wheel zoom, G goto, O home (the "
        "overview), 1-7 modes, R refine, V vsync, P screenshot, F record a flight, M measure, F1 HUD, Esc quit\n");
  }
}

void setCallbacks(Window& w) {
  glfwSetWindowUserPointer(w.glfw, &w);
  glfwSetScrollCallback(w.glfw, [](GLFWwindow* win, double, double dy) {
    Window& vw = of(win);
    if (vw.hud && vw.hud->wantsMouse()) return;
    double x, y;
    glfwGetCursorPos(win, &x, &y);
    vw.model.zoomTowards(x, y, dy > 0 ? 0.8 : 1.25);
  });
  glfwSetKeyCallback(w.glfw, [](GLFWwindow* win, int key, int, int action, int) {
    Window& vw = of(win);
    if (action != GLFW_PRESS || (vw.hud && vw.hud->wantsKeyboard())) return;  // typing in the HUD
    try {
      onKey(vw, key);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "terracast view: %s\n", e.what());  // bad input: a message, never a crash
      if (vw.hud) vw.hud->message = e.what();
    }
  });
}

/// Per frame: keyboard flight, mouse look (right drag) and orbit (left drag).
void steer(Window& w, double dt) {
  ViewerModel& m = w.model;
  auto key = [&](int k) { return glfwGetKey(w.glfw, k) == GLFW_PRESS ? 1.0 : 0.0; };
  const double boost = key(GLFW_KEY_LEFT_SHIFT) > 0 ? 5.0 : 1.0;
  const double fwd = key(GLFW_KEY_W) - key(GLFW_KEY_S), right = key(GLFW_KEY_D) - key(GLFW_KEY_A),
               up = key(GLFW_KEY_E) - key(GLFW_KEY_Q);
  if (fwd != 0 || right != 0 || up != 0) m.fly(dt, fwd, right, up, boost);
  double x, y;
  glfwGetCursorPos(w.glfw, &x, &y);
  const bool hudMouse = w.hud->wantsMouse();
  const bool rmb = !hudMouse && glfwGetMouseButton(w.glfw, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  const bool lmb = !hudMouse && glfwGetMouseButton(w.glfw, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  if (rmb && w.looking) m.look(0.2 * (x - w.lastX), -0.2 * (y - w.lastY));
  if (lmb && !w.orbiting) {
    m.pickPivot(x, y);
    w.pressX = x, w.pressY = y, w.dragged = false;
  }
  w.dragged = w.dragged || std::hypot(x - w.pressX, y - w.pressY) > 4;
  // Measuring, a click (no drag) adds the place under it; a drag still orbits.
  if (lmb && w.orbiting && (w.dragged || !w.hud->measuring)) m.orbit(0.3 * (x - w.lastX), -0.3 * (y - w.lastY));
  if (!lmb && w.orbiting && !w.dragged && w.hud->measuring) {
    try {
      if (m.measurePick(x, y)) std::printf("%s\n", m.measureSummary().c_str());
    } catch (const std::exception& e) {
      w.hud->message = e.what();
    }
  }
  w.looking = rmb;
  w.orbiting = lmb;
  w.lastX = x;
  w.lastY = y;
}

void drawFrame(Window& w) {
  ViewerModel& m = w.model;
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(w.glfw, &fw, &fh);
  m.resize(fw, fh);
  const int width = m.options().width, height = m.options().height;
  const auto t0 = std::chrono::steady_clock::now();
  if (render::StoreStack* st = m.stack()) {
    w.lastFrame = st->step(m.pose());
    glNamedFramebufferTexture(w.fbo, GL_COLOR_ATTACHMENT0, st->colorTexture(), 0);
  } else {
    w.lastFrame = m.caster()->step(m.camera());
    glNamedFramebufferTexture(w.fbo, GL_COLOR_ATTACHMENT0, m.caster()->colorTexture(), 0);
  }
  // Row 0 of the image is the top: flip while blitting to the bottom-up window.
  glDisable(GL_SCISSOR_TEST);  // blits obey the scissor test, which the HUD leaves set up
  glBlitNamedFramebuffer(w.fbo, 0, 0, 0, width, height, 0, height, width, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  if (w.hud->draw(m, w.lastFrame, w.vsync)) glfwSwapInterval(w.vsync ? 1 : 0);  // the furniture with the HUD hidden too
  w.hud->frameTime(float(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()));
}

/// The point under the cursor, live, in the title and the HUD.
void showCursor(Window& w) {
  ViewerModel& m = w.model;
  glm::dvec3 hit;
  const std::string& store = m.store().path();
  const char* mode = render::toString(m.options().mode);
  char title[512];
  if (m.probe(w.lastX, w.lastY, hit)) {
    const geo::LatLon ll = m.georef().gridToGeo({hit.x, hit.y});
    char ct[96];
    std::snprintf(ct, sizeof ct, "%.6f, %.6f, %.1f m", ll.latDeg, ll.lonDeg, hit.z);
    w.hud->cursor = ct;
    std::snprintf(title, sizeof title, "terracast %s | %s | %s, refine %s | H: help", store.c_str(), ct, mode,
                  render::toString(m.options().refine));
  } else {
    std::snprintf(title, sizeof title, "terracast %s | %s | H: help", store.c_str(), mode);
  }
  glfwSetWindowTitle(w.glfw, title);
}

/// The window as shown (image and HUD), for the tests.
void windowshot(const std::string& png, int width, int height) {
  render::Frame f;
  f.width = width;
  f.height = height;
  f.rgba.resize(size_t(width) * size_t(height) * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, f.rgba.data());
  for (int y = 0; y < height / 2; ++y)  // bottom-up -> top row first
    std::swap_ranges(f.rgba.begin() + ptrdiff_t(y) * width * 4, f.rgba.begin() + ptrdiff_t(y + 1) * width * 4,
                     f.rgba.begin() + ptrdiff_t(height - 1 - y) * width * 4);
  render::writeDisplayImage(png, f);
}

/// A script's `wait`, after each frame: settled when no animation runs and the frame had nothing
/// pending, loaded or uploaded (as RayCaster::settle asks), from its third frame on; the line fails
/// when its cap of frames is reached first.
void waitStep(Window& w, viewer::ScriptRequests& req, viewer::Script& script) {
  const clipmap::FrameStats& fs = w.lastFrame.residency;
  ++w.waited;
  const bool settled = w.waited >= 3 && !w.model.animating() && fs.pending == 0 && fs.tilesLoaded == 0 &&
                       fs.tilesUploaded == 0;
  if (settled) {
    std::printf("wait: settled after %d frames\n", w.waited);
  } else if (w.waited >= req.waitFrames) {
    script.lastLineFailed("wait: not settled after " + std::to_string(w.waited) + " frames (" +
                              std::to_string(fs.pending) + " tiles pending" +
                              (w.model.animating() ? ", still moving)" : ")"),
                          std::cerr);
  } else {
    return;
  }
  req.waitFrames = 0;
  w.waited = 0;
}

/// The frame loop: input, the script's next lines, time, a frame; returns the exit status.
int frameLoop(Window& w, viewer::Script& script) {
  viewer::ScriptRequests req;
  bool shotFailed = false;  // a windowshot that could not be written (the exit status is then 1)
  auto t0 = std::chrono::steady_clock::now();
  while (!w.quit && !glfwWindowShouldClose(w.glfw)) {
    glfwPollEvents();
    const auto t1 = std::chrono::steady_clock::now();
    const double dt = std::min(0.1, std::chrono::duration<double>(t1 - t0).count());
    t0 = t1;
    steer(w, dt);
    script.run(w.model, req, std::cout, std::cerr);  // until a line asks for frames
    if (req.hud) w.hud->visible = *std::exchange(req.hud, std::nullopt);
    if (req.help) w.hud->help = *std::exchange(req.help, std::nullopt);
    if (req.quit || (!script.empty() && script.finished() && req.frames == 0 && req.waitFrames == 0)) w.quit = true;
    w.model.advance(script.empty() ? dt : 1.0 / 60.0);  // scripts step time exactly: reproducible
    drawFrame(w);
    if (req.frames > 0) --req.frames;
    if (req.waitFrames > 0) waitStep(w, req, script);
    showCursor(w);
    if (!req.windowshot.empty()) {
      try {
        windowshot(req.windowshot, w.model.options().width, w.model.options().height);
      } catch (const std::exception& e) {  // a bad line of the script: reported, the viewer goes on
        std::fprintf(stderr, "terracast view: windowshot: %s\n", e.what());
        shotFailed = true;
      }
      req.windowshot.clear();
    }
    glfwSwapBuffers(w.glfw);
  }
  return script.failed() || shotFailed ? 1 : 0;
}

void openWindow(Window& w, const Args& a) {
  if (!glfwInit()) throw Error("view: GLFW cannot start (no display? run it under X, or xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  const render::RenderOptions& o = w.model.options();
  w.glfw = glfwCreateWindow(o.width, o.height, ("terracast " + w.model.store().path()).c_str(), nullptr, nullptr);
  if (!w.glfw) throw Error("view: cannot open an OpenGL 4.5 core window");
  glfwMakeContextCurrent(w.glfw);
  w.vsync = !a.has("--no-vsync");
  glfwSwapInterval(w.vsync ? 1 : 0);
  glCreateFramebuffers(1, &w.fbo);
  setCallbacks(w);
  w.hud = std::make_unique<viewer::Hud>(w.glfw);  // after our callbacks: its GLFW backend chains to them
}

}  // namespace

int runView(const Args& a) {
  if (a.positional.empty())
    throw Error(
        "usage: terracast view STORE... [--goto POSITION [--range M] | --camera LAT,LON,ALT,HEADING,PITCH] [--size WxH] "
        "[--script FILE] [--no-vsync] [render options]");
  std::vector<clipmap::Store> stores;
  for (const std::string& p : a.positional) {
    for (const clipmap::Store& s : stores)
      if (std::filesystem::equivalent(s.path(), p)) throw Error(p + ": given twice");
    stores.push_back(clipmap::Store::open(p));
  }
  // Several stores: the largest leads (the overview, the navigation frame, the cursor's grid).
  std::vector<render::Footprint> fps;
  for (const clipmap::Store& s : stores) fps.push_back(render::footprintOf(s));
  const size_t lead = render::largestFootprint(fps);
  std::vector<const clipmap::Store*> more;
  for (size_t i = 0; i < stores.size(); ++i)
    if (i != lead) more.push_back(&stores[i]);
  const clipmap::Store& store = stores[lead];
  render::RenderOptions ro = renderOptionsFrom(a);
  // The viewer shows every piece of map furniture unless told otherwise (renders: on request).
  if (!a.has("--furniture")) ro.furniture = draw::kAllFurniture;
  ViewerModel model(store, ro, more);
  viewer::Script script;
  if (auto s = a.get("--script")) script = viewer::Script::load(*s);
  // The first view: --camera, --goto, or the whole store from above.
  if (auto c = a.get("--camera")) {
    std::string lifted;
    try {
      lifted = model.placeCamera(geo::parseCameraPose(*c));
    } catch (const std::exception& e) {  // a bad pose, or one beyond a UTM store's frame
      throw Error(std::string("--camera: ") + e.what());
    }
    if (!lifted.empty()) std::fprintf(stderr, "terracast view: warning: --camera: %s\n", lifted.c_str());
  } else {
    model.overview();
  }
  if (auto go = a.get("--goto"))
    model.gotoText(*go, a.number("--range", ViewerModel::kGotoRangeM, geo::kGotoRange), false,
                   a.number("--heading", 0, geo::kHeadingRange), a.number("--pitch", -45, geo::kPitchRange));
  if (auto pl = a.get("--play")) model.play(*pl);
  Window w(model);
  openWindow(w, a);
  model.startRendering();
  return frameLoop(w, script);
}

}  // namespace tc::cli
