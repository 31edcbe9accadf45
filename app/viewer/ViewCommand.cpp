// terracast view STORE: the interactive viewer (issue 6). A GLFW window (OpenGL 4.5 core) showing
// the same streamed ray caster as `render`; fly, orbit and zoom in geographic coordinates (never
// below the surface), goto by typed coordinates, screenshots with a JSON sidecar that `terracast
// render --from-json` reproduces, and a command script for automation and tests.
//
// Keys: W/S/A/D fly, Q/E down/up, Shift x5, right mouse drag look, left mouse drag orbit the point
// under the cursor, wheel zoom towards the cursor, G goto (typed on stdin), 1..7 view modes,
// R refinement, V vsync, P screenshot, F record a flight (CSV), H help, Esc quit.
#include <epoxy/gl.h>  // before GLFW, which must not pull in GL/gl.h itself
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/RenderArgs.h"
#include "app/render/ImageFiles.h"
#include "app/render/RayCaster.h"
#include "app/viewer/Sidecar.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "geo/Flight.h"
#include "geo/Goto.h"

namespace tc::cli {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Viewer {
  Viewer(const clipmap::Store& s, render::RenderOptions o)
      : store(s), georef(s.manifest().georef()), ro(std::move(o)) {}
  const clipmap::Store& store;
  geo::Georef georef;
  render::RenderOptions ro;
  std::unique_ptr<render::RayCaster> caster;
  geo::CameraPose pose;
  double fov = 50;
  int width = 1280, height = 720;
  GLFWwindow* window = nullptr;
  GLuint fbo = 0;
  bool vsync = true, quit = false;
  double lastX = 0, lastY = 0;
  bool looking = false, orbiting = false;
  glm::dvec3 pivot{0};
  std::optional<geo::GotoPath> anim;  // an animated goto in progress
  double animT = 0;
  std::ofstream record;  // flight recording (the flight CSV format), one row per frame
  std::string recordPath;
  double recordT = 0;
  std::optional<geo::Flight> playback;
  double playT = 0;

  geo::Camera camera() const { return geo::makeCamera(georef, pose, fov, width, height); }

  /// Ground height (metres) under a lat/lon; the data's minimum outside or for nodata.
  double groundAt(const geo::LatLon& ll) const {
    try {
      const glm::dvec2 g = georef.geoToGrid(ll);
      const float h = store.cellHeight(0, int64_t(std::floor(g.x)), int64_t(std::floor(g.y)));
      return std::isnan(h) ? store.manifest().hMinM : double(h);
    } catch (const std::exception&) {
      return store.manifest().hMinM;
    }
  }
  /// Never below the surface: at least 2 m (or 2 cells' worth on coarse grids) above it, scaled.
  void keepAboveGround() {
    const double clearance = std::max(2.0, 0.05 * georef.metresPerColumn());
    pose.altM = std::max(pose.altM, groundAt({pose.latDeg, pose.lonDeg}) * ro.heightScale + clearance);
  }

  void gotoText(const std::string& text, double range, bool animate = false) {
    const geo::LatLon ll = geo::parseGoto(text);
    glm::dvec2 g{-1, -1};
    try {
      g = georef.geoToGrid(ll);
    } catch (const std::exception&) {
    }
    if (!(g.x >= 0 && g.y >= 0 && g.x < double(georef.width()) && g.y < double(georef.height())))
      throw Error("goto: " + text + " is outside " + store.path());
    const geo::CameraPose target =
        geo::lookAtPose(georef, {g.x, g.y, groundAt(ll) * ro.heightScale}, range, pose.headingDeg, -45);
    if (animate) {
      anim.emplace(pose, target);  // along the geodesic with an altitude arc
      animT = 0;
    } else {
      pose = target;
      keepAboveGround();
    }
  }

  /// Per frame: the goto animation, a flight being played, the recording.
  void advance(double dt) {
    if (anim) {
      animT += dt;
      pose = anim->at(animT);
      if (animT >= anim->duration()) anim.reset();
    }
    if (playback) {
      playT += dt;
      pose = playback->at(playback->startTime() + playT);
      if (playT >= playback->duration()) playback.reset();
    }
    if (record.is_open()) {
      char row[256];
      std::snprintf(row, sizeof row, "%.4f,%.9f,%.9f,%.3f,%.4f,%.4f,%.4f\n", recordT, pose.latDeg, pose.lonDeg,
                    pose.altM, pose.headingDeg, pose.pitchDeg, pose.rollDeg);
      record << row;
      recordT += dt;
    }
  }

  void toggleRecording(const std::string& path) {
    if (record.is_open()) {
      record.close();
      std::printf("flight recorded to %s (terracast render STORE --flight %s ... or view --play)\n", recordPath.c_str(),
                  recordPath.c_str());
      return;
    }
    record.open(path);
    if (!record) throw fileError(path, "cannot write the flight");
    record << "# recorded by terracast view on " << store.path() << "\nt,lat,lon,alt,heading,pitch,roll\n";
    recordPath = path;
    recordT = 0;
  }

  /// Fly in the local frame: forward/right along the ground, up; speed by height above ground.
  void fly(double dt, double fwd, double right, double up, double boost) {
    const double agl = std::max(5.0, pose.altM - groundAt({pose.latDeg, pose.lonDeg}) * ro.heightScale);
    const double v = 0.8 * agl * boost * dt;  // metres this frame
    const double h = pose.headingDeg * kDeg;
    const double de = v * (fwd * std::sin(h) + right * std::cos(h)), dn = v * (fwd * std::cos(h) - right * std::sin(h));
    const geo::Camera c = camera();
    const glm::dvec2 g{c.posGrid.x + de / georef.metresPerColumn(), c.posGrid.y - dn / georef.metresPerRow()};
    const geo::LatLon ll = georef.gridToGeo(g);
    pose.latDeg = ll.latDeg;
    pose.lonDeg = ll.lonDeg;
    pose.altM += v * up;
    keepAboveGround();
  }

  void zoomTowards(double px, double py, double factor) {
    const geo::Camera c = camera();
    glm::dvec3 hit;
    if (!caster->probe(c, int(px), int(py), hit)) return;
    const glm::dvec3 target{hit.x, hit.y, hit.z * ro.heightScale};
    const glm::dvec3 cam = c.posGrid;
    const glm::dvec3 p = target + (cam - target) * factor;  // along the line to the point (grid space)
    const geo::LatLon ll = georef.gridToGeo({p.x, p.y});
    pose.latDeg = ll.latDeg;
    pose.lonDeg = ll.lonDeg;
    pose.altM = p.z;
    keepAboveGround();
  }

  void orbit(double dYawDeg, double dPitchDeg) {
    // Rotate the camera about the pivot (grid space, metres in the local frame).
    const geo::Camera c = camera();
    const glm::dvec3 rel{(c.posGrid.x - pivot.x) * georef.metresPerColumn(),
                         -(c.posGrid.y - pivot.y) * georef.metresPerRow(), c.posGrid.z - pivot.z};
    const double r = glm::length(rel);
    if (!(r > 0)) return;
    const double pitch = std::clamp(pose.pitchDeg + dPitchDeg, -89.0, -2.0), heading = pose.headingDeg + dYawDeg;
    const geo::CameraPose p = geo::lookAtPose(georef, pivot, r, heading, pitch);
    pose = p;
    keepAboveGround();
  }

  void screenshot(const std::string& png) {
    const geo::Camera c = camera();
    const render::Frame f = caster->render(c);
    render::writePng(png, f);
    viewer::writeSidecar(png + ".json", store.path(), pose, fov, width, height, ro);
    std::printf("screenshot %s (+ .json: terracast render %s --from-json %s.json -o ...)\n", png.c_str(),
                store.path().c_str(), png.c_str());
  }

  /// One script or typed command; throws tc::Error for bad input (shown, never fatal).
  void command(const std::string& line, int& framesToRun) {
    std::istringstream in(line);
    std::string cmd;
    in >> cmd;
    std::string rest;
    std::getline(in >> std::ws, rest);
    if (cmd.empty() || cmd[0] == '#') return;
    if (cmd == "goto") {
      // "goto POSITION [@ RANGE]"
      double range = 2000;
      if (const auto at = rest.find('@'); at != std::string::npos) {
        range = std::stod(rest.substr(at + 1));
        rest = rest.substr(0, at);
      }
      gotoText(rest, range);
    } else if (cmd == "flyto") {  // animated
      double range = 2000;
      if (const auto at = rest.find('@'); at != std::string::npos) {
        range = std::stod(rest.substr(at + 1));
        rest = rest.substr(0, at);
      }
      gotoText(rest, range, true);
    } else if (cmd == "record") {
      toggleRecording(rest.empty() ? "terracast-flight.csv" : rest);
    } else if (cmd == "play") {
      playback = geo::Flight::load(rest);
      playT = 0;
    } else if (cmd == "camera") {
      try {
        pose = geo::parseCameraPose(rest);
      } catch (const std::invalid_argument& e) {
        throw Error(std::string("camera: ") + e.what());
      }
    } else if (cmd == "mode") {
      ro.mode = render::parseViewMode(rest);
      rebuild();
    } else if (cmd == "refine") {
      ro.refine = render::parseRefineMode(rest);
      caster->setOptions(ro);
    } else if (cmd == "lod") {
      ro.lod = render::parseLodMode(rest);
      caster->setOptions(ro);
    } else if (cmd == "frames") {
      framesToRun = std::max(1, std::stoi(rest));
    } else if (cmd == "screenshot") {
      screenshot(rest);
    } else if (cmd == "quit") {
      quit = true;
    } else {
      throw Error("unknown command '" + cmd +
                  "' (goto, flyto, camera, mode, refine, lod, frames, screenshot, record, play, quit)");
    }
  }

  void rebuild() {  // a new view mode may need the colour layer: a new caster
    caster = std::make_unique<render::RayCaster>(store, ro);
  }

  void drawFrame() {
    glfwGetFramebufferSize(window, &width, &height);
    width = std::max(width, 1);
    height = std::max(height, 1);
    const geo::Camera c = camera();
    caster->step(c);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, caster->colorTexture(), 0);
    // Row 0 of the image is the top: flip while blitting to the bottom-up window.
    glBlitNamedFramebuffer(fbo, 0, 0, 0, width, height, 0, height, width, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    glfwSwapBuffers(window);
  }
};

}  // namespace

int runView(const std::vector<std::string>& argv) {
  std::set<std::string> valued = renderOptionNames();
  valued.insert({"--camera", "--goto", "--range", "--script", "--play"});
  const Args a = parseArgs(argv, valued, {"--no-vsync"});
  if (a.positional.size() != 1)
    throw Error(
        "usage: terracast view STORE [--goto POSITION [--range M] | --camera LAT,LON,ALT,HEADING,PITCH] [--size WxH] "
        "[--script FILE] [--no-vsync] [render options]");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  Viewer v(store, renderOptionsFrom(a));
  v.ro.streaming = true;
  v.fov = a.number("--fov", 50);
  const auto [w, h] = parseSize(a.get("--size").value_or("1280x720"));
  v.width = w;
  v.height = h;
  std::vector<std::string> script;
  if (auto s = a.get("--script")) {
    std::ifstream f(*s);
    if (!f) throw fileError(*s, "cannot open the script");
    for (std::string line; std::getline(f, line);) script.push_back(line);
  }
  if (!glfwInit()) throw Error("view: GLFW cannot start (no display? run it under X, or xvfb-run)");
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
  v.window = glfwCreateWindow(w, h, ("terracast " + store.path()).c_str(), nullptr, nullptr);
  if (!v.window) {
    glfwTerminate();
    throw Error("view: cannot open an OpenGL 4.5 core window");
  }
  glfwMakeContextCurrent(v.window);
  v.vsync = !a.has("--no-vsync");
  glfwSwapInterval(v.vsync ? 1 : 0);
  glCreateFramebuffers(1, &v.fbo);
  int exitCode = 0;
  try {
    // The first view: --camera, --goto, or the whole store from above.
    const geo::Georef& g = v.georef;
    if (auto c = a.get("--camera")) {
      v.pose = geo::parseCameraPose(*c);
    } else {
      // Straight down over the centre, high enough to see the whole store.
      const glm::dvec3 centre{double(g.width()) / 2, double(g.height()) / 2, store.manifest().hMaxM * v.ro.heightScale};
      const double extent = std::max(double(g.width()) * g.metresPerColumn(), double(g.height()) * g.metresPerRow());
      v.pose = geo::lookAtPose(g, centre, 0.9 * extent / std::tan(v.fov * kDeg / 2) / 2, 0, -90);
    }
    v.rebuild();
    if (auto go = a.get("--goto")) v.gotoText(*go, a.number("--range", 2000));
    if (auto pl = a.get("--play")) v.playback = geo::Flight::load(*pl);
    glfwSetWindowUserPointer(v.window, &v);
    glfwSetScrollCallback(v.window, [](GLFWwindow* win, double, double dy) {
      auto* vw = static_cast<Viewer*>(glfwGetWindowUserPointer(win));
      double x, y;
      glfwGetCursorPos(win, &x, &y);
      vw->zoomTowards(x, y, dy > 0 ? 0.8 : 1.25);
    });
    glfwSetKeyCallback(v.window, [](GLFWwindow* win, int key, int, int action, int) {
      if (action != GLFW_PRESS) return;
      auto* vw = static_cast<Viewer*>(glfwGetWindowUserPointer(win));
      try {
        if (key == GLFW_KEY_ESCAPE) vw->quit = true;
        if (key == GLFW_KEY_P) vw->screenshot("terracast-screenshot.png");
        if (key == GLFW_KEY_V) glfwSwapInterval((vw->vsync = !vw->vsync) ? 1 : 0);
        if (key >= GLFW_KEY_1 && key <= GLFW_KEY_7) {
          vw->ro.mode = render::ViewMode(key - GLFW_KEY_1);
          vw->rebuild();
        }
        if (key == GLFW_KEY_R) {
          vw->ro.refine = render::RefineMode((int(vw->ro.refine) + 1) % 3);
          vw->caster->setOptions(vw->ro);
        }
        if (key == GLFW_KEY_G) {
          std::printf("goto (decimal, DMS, UTM or MGRS): ");
          std::fflush(stdout);
          std::string line;
          if (std::getline(std::cin, line)) vw->gotoText(line, 2000, true);
        }
        if (key == GLFW_KEY_F) vw->toggleRecording("terracast-flight.csv");
        if (key == GLFW_KEY_H)
          std::printf(
              "W/S/A/D fly, Q/E down/up, Shift x5, right drag look, left drag orbit, wheel zoom, G goto, 1-7 "
              "modes, R refine, V vsync, P screenshot, F record a flight, Esc quit\n");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "terracast view: %s\n", e.what());  // bad input: a message, never a crash
      }
    });
    size_t next = 0;
    int framesToRun = 0;
    auto t0 = std::chrono::steady_clock::now();
    while (!v.quit && !glfwWindowShouldClose(v.window)) {
      glfwPollEvents();
      const auto t1 = std::chrono::steady_clock::now();
      const double dt = std::min(0.1, std::chrono::duration<double>(t1 - t0).count());
      t0 = t1;
      // Keyboard flight and mouse look / orbit.
      const double boost = glfwGetKey(v.window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ? 5.0 : 1.0;
      auto key = [&](int k) { return glfwGetKey(v.window, k) == GLFW_PRESS ? 1.0 : 0.0; };
      const double fwd = key(GLFW_KEY_W) - key(GLFW_KEY_S), right = key(GLFW_KEY_D) - key(GLFW_KEY_A),
                   up = key(GLFW_KEY_E) - key(GLFW_KEY_Q);
      if (fwd != 0 || right != 0 || up != 0) v.fly(dt, fwd, right, up, boost);
      double x, y;
      glfwGetCursorPos(v.window, &x, &y);
      const bool rmb = glfwGetMouseButton(v.window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
      const bool lmb = glfwGetMouseButton(v.window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
      if (rmb && v.looking) {
        v.pose.headingDeg += 0.2 * (x - v.lastX);
        v.pose.pitchDeg = std::clamp(v.pose.pitchDeg - 0.2 * (y - v.lastY), -89.0, 89.0);
      }
      if (lmb && !v.orbiting) {
        glm::dvec3 hit;
        if (v.caster->probe(v.camera(), int(x), int(y), hit)) v.pivot = {hit.x, hit.y, hit.z * v.ro.heightScale};
      }
      if (lmb && v.orbiting) v.orbit(0.3 * (x - v.lastX), -0.3 * (y - v.lastY));
      v.looking = rmb;
      v.orbiting = lmb;
      v.lastX = x;
      v.lastY = y;
      // Script: run commands until one asks for frames.
      while (framesToRun == 0 && next < script.size() && !v.quit) {
        try {
          v.command(script[next], framesToRun);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "terracast view: %s: line %zu: %s\n", a.get("--script")->c_str(), next + 1, e.what());
          exitCode = 1;
        }
        ++next;
      }
      if (!script.empty() && next >= script.size() && framesToRun == 0) v.quit = true;
      v.advance(script.empty() ? dt : 1.0 / 60.0);  // scripts step time exactly: reproducible
      v.drawFrame();
      if (framesToRun > 0) --framesToRun;
      // The point under the cursor, live, in the title.
      glm::dvec3 hit;
      char title[256];
      if (v.caster->probe(v.camera(), int(x), int(y), hit)) {
        const geo::LatLon ll = v.georef.gridToGeo({hit.x, hit.y});
        std::snprintf(title, sizeof title, "terracast %s | %.6f, %.6f, %.1f m | %s, refine %s | H: help",
                      store.path().c_str(), ll.latDeg, ll.lonDeg, hit.z, render::toString(v.ro.mode),
                      render::toString(v.ro.refine));
      } else {
        std::snprintf(title, sizeof title, "terracast %s | %s | H: help", store.path().c_str(),
                      render::toString(v.ro.mode));
      }
      glfwSetWindowTitle(v.window, title);
    }
  } catch (...) {
    v.caster.reset();
    glDeleteFramebuffers(1, &v.fbo);
    glfwDestroyWindow(v.window);
    glfwTerminate();
    throw;
  }
  v.caster.reset();
  glDeleteFramebuffers(1, &v.fbo);
  glfwDestroyWindow(v.window);
  glfwTerminate();
  return exitCode;
}

}  // namespace tc::cli
