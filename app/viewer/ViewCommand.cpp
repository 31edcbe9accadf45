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
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/CommandLine.h"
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
  // HUD (Dear ImGui).
  bool hud = true, help = false;
  std::vector<float> frameMs = std::vector<float>(120, 0.f);
  size_t frameIdx = 0;
  render::FrameTiming lastFrame;
  std::string cursorText = "-", message;
  char gotoBuf[128] = "";
  char cmapBuf[128] = "default";
  std::string pendingWindowshot;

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
    render::RenderOptions o = ro;
    o.fovDeg = fov;
    o.width = width;
    o.height = height;
    viewer::writeSidecar(png + ".json", store.path(), pose, o);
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
    } else if (cmd == "fly") {  // fly FWD RIGHT UP SECONDS: the keys' motion, for tests
      std::istringstream a(rest);
      double f = 0, r = 0, u = 0, sec = 0;
      if (!(a >> f >> r >> u >> sec) || sec < 0) throw Error("fly: expected FORWARD RIGHT UP SECONDS");
      for (double t = 0; t < sec; t += 1.0 / 60.0) fly(1.0 / 60.0, f, r, u, 1.0);
    } else if (cmd == "zoom") {  // zoom FACTOR [PX PY]: the wheel at a pixel (default the centre)
      std::istringstream a(rest);
      double f = 0, px = width / 2.0, py = height / 2.0;
      if (!(a >> f) || !(f > 0)) throw Error("zoom: expected FACTOR [PX PY]");
      a >> px >> py;
      zoomTowards(px, py, f);
    } else if (cmd == "orbit") {  // orbit DYAW DPITCH about the point under the centre (left drag)
      std::istringstream a(rest);
      double dy = 0, dp = 0;
      if (!(a >> dy >> dp)) throw Error("orbit: expected DYAW DPITCH (degrees)");
      glm::dvec3 hit;
      if (!caster->probe(camera(), width / 2, height / 2, hit)) throw Error("orbit: nothing under the centre");
      pivot = {hit.x, hit.y, hit.z * ro.heightScale};
      orbit(dy, dp);
    } else if (cmd == "hud") {
      hud = rest != "off";
    } else if (cmd == "help") {
      help = rest != "off";
    } else if (cmd == "windowshot") {
      pendingWindowshot = rest;  // after the next frame is drawn, before it is shown
      framesToRun = 1;
    } else if (cmd == "quit") {
      quit = true;
    } else {
      throw Error(
          "unknown command '" + cmd +
          "' (goto, flyto, camera, fly, zoom, orbit, mode, refine, lod, frames, screenshot, windowshot, hud, help, "
          "record, play, quit)");
    }
  }

  void rebuild() {  // a new view mode may need the colour layer: a new caster
    caster = std::make_unique<render::RayCaster>(store, ro);
  }

  void drawHud() {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("terracast", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    const float ms = frameMs[(frameIdx + frameMs.size() - 1) % frameMs.size()];
    ImGui::Text("%.0f fps  %.2f ms  (GPU %.2f ms)", ms > 0 ? 1000.0 / ms : 0.0, ms, lastFrame.gpuMs);
    ImGui::PlotLines("##ms", frameMs.data(), int(frameMs.size()), int(frameIdx), "frame ms", 0.f, 40.f,
                     ImVec2(260, 40));
    if (const clipmap::ClipmapCache* c = caster->cache())
      ImGui::Text("tiles %zu resident, %zu in RAM, %zu loading | RAM %.1f MiB VRAM %.1f MiB", c->tilesResident(),
                  c->tilesInRam(), lastFrame.residency.pending,
                  double(c->tilesInRam() * store.manifest().tileBytes()) / 1048576.0,
                  double(c->vramBytesNeeded()) / 1048576.0);
    ImGui::Text("cursor %s", cursorText.c_str());
    ImGui::Separator();
    render::RenderOptions o = ro;
    bool changed = false, needsRebuild = false;
    int mode = int(o.mode), refine = int(o.refine), lod = int(o.lod);
    const char* modes[] = {"colour map", "textured", "split", "l_low", "l_opt", "l_tex", "steps"};
    if (ImGui::Combo("view", &mode, modes, 7)) {
      o.mode = render::ViewMode(mode);
      needsRebuild = true;
    }
    const char* refines[] = {"none", "linear", "bicubic"};
    changed |= ImGui::Combo("refine", &refine, refines, 3);
    const char* lods[] = {"paper", "pixel", "exact"};
    changed |= ImGui::Combo("LOD rule", &lod, lods, 3);
    float bias = float(o.lodBias), scale = float(o.heightScale), az = float(o.sunAzimuthDeg),
          el = float(o.sunElevationDeg);
    changed |= ImGui::SliderFloat("LOD bias", &bias, -3.f, 3.f);
    changed |= ImGui::SliderFloat("height scale", &scale, 0.5f, 50.f, "%.1f", ImGuiSliderFlags_Logarithmic);
    changed |= ImGui::SliderFloat("sun azimuth", &az, 0.f, 360.f);
    changed |= ImGui::SliderFloat("sun elevation", &el, 0.f, 90.f);
    changed |= ImGui::Checkbox("hillshade", &o.shade);
    if (ImGui::InputText("colour map", cmapBuf, sizeof cmapBuf, ImGuiInputTextFlags_EnterReturnsTrue)) {
      o.colormap = cmapBuf;
      changed = true;
    }
    if (ImGui::InputText("goto", gotoBuf, sizeof gotoBuf, ImGuiInputTextFlags_EnterReturnsTrue)) {
      try {
        gotoText(gotoBuf, 2000, true);
        message.clear();
      } catch (const std::exception& e) {
        message = e.what();  // bad input: shown here, never a crash
      }
    }
    if (ImGui::Checkbox("vsync", &vsync)) glfwSwapInterval(vsync ? 1 : 0);
    ImGui::SameLine();
    ImGui::Checkbox("help", &help);
    if (record.is_open()) ImGui::TextColored(ImVec4(1, 0.3f, 0.3f, 1), "recording %s", recordPath.c_str());
    if (!message.empty()) ImGui::TextColored(ImVec4(1, 0.6f, 0.2f, 1), "%s", message.c_str());
    ImGui::End();
    if (help) {
      ImGui::SetNextWindowPos(ImVec2(float(width) / 2, float(height) / 2), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
      ImGui::Begin("keys", &help, ImGuiWindowFlags_AlwaysAutoResize);
      ImGui::TextUnformatted(
          "W/S/A/D fly (speed by height above ground), Shift x5, Q/E down/up\n"
          "right drag: look around    left drag: orbit the point under the cursor\n"
          "wheel: zoom towards the cursor    G: goto from the terminal (or the goto field)\n"
          "1-7: view modes    R: refinement    V: vsync    P: screenshot + JSON\n"
          "F: record a flight    H: this help    F1: HUD on/off    Esc: quit");
      ImGui::End();
    }
    ImGui::Render();
    if (changed || needsRebuild) {
      o.refine = render::RefineMode(refine);
      o.lod = render::LodMode(lod);
      o.lodBias = bias;
      o.heightScale = scale;
      o.sunAzimuthDeg = az;
      o.sunElevationDeg = el;
      try {
        render::RenderOptions before = ro;
        ro = o;
        if (needsRebuild)
          rebuild();
        else
          caster->setOptions(ro);
        (void)before;
        message.clear();
      } catch (const std::exception& e) {
        message = e.what();  // e.g. textured on a store without colour, a bad colour map
        ro.colormap = "default";
        rebuild();
      }
    }
  }

  void drawFrame() {
    glfwGetFramebufferSize(window, &width, &height);
    width = std::max(width, 1);
    height = std::max(height, 1);
    const auto t0 = std::chrono::steady_clock::now();
    const geo::Camera c = camera();
    lastFrame = caster->step(c);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, caster->colorTexture(), 0);
    // Row 0 of the image is the top: flip while blitting to the bottom-up window.
    glDisable(GL_SCISSOR_TEST);  // blits obey the scissor test, which the HUD leaves set up
    glBlitNamedFramebuffer(fbo, 0, 0, 0, width, height, 0, height, width, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    if (hud) {
      drawHud();
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    }
    frameMs[frameIdx] = float(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    frameIdx = (frameIdx + 1) % frameMs.size();
  }

  /// The window as shown (image and HUD), for the tests.
  void windowshot(const std::string& png) {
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
    render::writePng(png, f);
  }
};

}  // namespace

int runView(const Args& a) {
  if (a.positional.size() != 1)
    throw Error(
        "usage: terracast view STORE [--goto POSITION [--range M] | --camera LAT,LON,ALT,HEADING,PITCH] [--size WxH] "
        "[--script FILE] [--no-vsync] [render options]");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  Viewer v(store, renderOptionsFrom(a));
  v.ro.streaming = true;
  v.fov = v.ro.fovDeg;
  const int w = v.ro.width, h = v.ro.height;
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
      if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse) return;
      auto* vw = static_cast<Viewer*>(glfwGetWindowUserPointer(win));
      double x, y;
      glfwGetCursorPos(win, &x, &y);
      vw->zoomTowards(x, y, dy > 0 ? 0.8 : 1.25);
    });
    glfwSetKeyCallback(v.window, [](GLFWwindow* win, int key, int, int action, int) {
      if (action != GLFW_PRESS) return;
      if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;  // typing in the HUD
      auto* vw = static_cast<Viewer*>(glfwGetWindowUserPointer(win));
      if (key == GLFW_KEY_F1) vw->hud = !vw->hud;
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
        if (key == GLFW_KEY_H) vw->help = !vw->help;
        if (key == GLFW_KEY_H)
          std::printf(
              "W/S/A/D fly, Q/E down/up, Shift x5, right drag look, left drag orbit, wheel zoom, G goto, 1-7 "
              "modes, R refine, V vsync, P screenshot, F record a flight, Esc quit\n");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "terracast view: %s\n", e.what());  // bad input: a message, never a crash
      }
    });
    // Dear ImGui after our callbacks: its GLFW backend chains to them.
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini left in the working directory
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(v.window, true) || !ImGui_ImplOpenGL3_Init("#version 450"))
      throw Error("view: the HUD (Dear ImGui) cannot start on this OpenGL context");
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
      const bool hudMouse = v.hud && ImGui::GetIO().WantCaptureMouse;
      const bool rmb = !hudMouse && glfwGetMouseButton(v.window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
      const bool lmb = !hudMouse && glfwGetMouseButton(v.window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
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
        char ct[96];
        std::snprintf(ct, sizeof ct, "%.6f, %.6f, %.1f m", ll.latDeg, ll.lonDeg, hit.z);
        v.cursorText = ct;
        std::snprintf(title, sizeof title, "terracast %s | %.6f, %.6f, %.1f m | %s, refine %s | H: help",
                      store.path().c_str(), ll.latDeg, ll.lonDeg, hit.z, render::toString(v.ro.mode),
                      render::toString(v.ro.refine));
      } else {
        std::snprintf(title, sizeof title, "terracast %s | %s | H: help", store.path().c_str(),
                      render::toString(v.ro.mode));
      }
      glfwSetWindowTitle(v.window, title);
      if (!v.pendingWindowshot.empty()) {
        v.windowshot(v.pendingWindowshot);
        v.pendingWindowshot.clear();
      }
      glfwSwapBuffers(v.window);
    }
  } catch (...) {
    v.caster.reset();
    glDeleteFramebuffers(1, &v.fbo);
    glfwDestroyWindow(v.window);
    glfwTerminate();
    throw;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  v.caster.reset();
  glDeleteFramebuffers(1, &v.fbo);
  glfwDestroyWindow(v.window);
  glfwTerminate();
  return exitCode;
}

}  // namespace tc::cli
