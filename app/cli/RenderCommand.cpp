// terracast render STORE: headless (EGL) ray cast of one camera -> PNG and/or EXR.
#include <cmath>
#include <cstdio>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/CommandLine.h"
#include "app/render/EglContext.h"
#include "app/render/ImageFiles.h"
#include "app/render/RayCaster.h"
#include "app/viewer/Sidecar.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "geo/Goto.h"

namespace tc::cli {

namespace {
/// The level-0 height under grid point g (metres; the data's minimum where there is none).
double groundHeight(const clipmap::Store& store, glm::dvec2 g) {
  const float h = store.cellHeight(0, int64_t(std::floor(g.x)), int64_t(std::floor(g.y)));
  return std::isnan(h) ? store.manifest().hMinM : double(h);
}
/// `terracast render [STORE] --from-json SHOT.json -o out.png`: a viewer screenshot again,
/// headless, from its sidecar (camera, size, options; the store from the sidecar unless given).
int renderFromSidecar(const Args& a, const std::string& json) {
  const viewer::Sidecar sc = viewer::readSidecar(json);
  const auto o = a.get("-o");
  if (!o && !a.get("--exr")) throw Error("nothing to write: give -o out.png and/or --exr out.exr");
  const clipmap::Store store = clipmap::Store::open(a.positional.empty() ? sc.store : a.positional[0]);
  render::RenderOptions ro = sc.options;
  ro.streaming = true;  // as in the viewer: settle the clipmap, then render
  geo::Camera cam;
  try {
    cam = geo::makeCamera(store.manifest().georef(), sc.pose, ro.fovDeg, ro.width, ro.height);
  } catch (const std::invalid_argument& e) {
    throw fileError(json, e.what());
  }
  render::EglContext ctx;
  render::RayCaster caster(store, ro);
  caster.settle(cam);
  const render::Frame f = caster.render(cam);
  if (o) render::writePng(*o, f);
  if (auto e = a.get("--exr")) render::writeExr(*e, f, store.manifest().georef());
  return 0;
}

}  // namespace

int runRender(const Args& a) {
  const render::RenderOptions ro = renderOptionsFrom(a);  // bad options first, before anything is opened
  if (a.get("--flight")) return runRenderFlight(a);
  if (auto j = a.get("--from-json")) return renderFromSidecar(a, *j);
  if (a.positional.size() != 1 || (!a.get("--camera") == !a.get("--goto")))
    throw Error(
        "usage: terracast render STORE (--camera LAT,LON,ALT,HEADING,PITCH[,ROLL] | --goto POSITION [--range M] "
        "[--heading DEG] [--pitch DEG]) [-o out.png] [--exr out.exr]");
  if (!a.get("-o") && !a.get("--exr")) throw Error("nothing to write: give -o out.png and/or --exr out.exr");
  auto endsWith = [](const std::string& s, const std::string& e) {
    return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  if (auto o = a.get("-o"); o && !endsWith(*o, ".png")) throw Error(*o + ": -o writes PNG; give a .png name");
  if (auto e = a.get("--exr"); e && !endsWith(*e, ".exr")) throw Error(*e + ": --exr writes OpenEXR; give a .exr name");
  geo::CameraPose pose;
  const bool gotoTarget = a.get("--goto").has_value();
  if (!gotoTarget) {
    try {
      pose = geo::parseCameraPose(*a.get("--camera"));
    } catch (const std::invalid_argument& e) {
      throw Error(std::string("--camera: ") + e.what());
    }
  }
  const int w = ro.width, h = ro.height;
  const double fov = ro.fovDeg;

  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const geo::Georef georef = store.manifest().georef();
  if (gotoTarget) {
    // The target (decimal, DMS, UTM or MGRS) on the screen centre, seen from --range metres.
    const geo::LatLon ll = geo::parseGoto(*a.get("--goto"));
    glm::dvec2 g{-1, -1};
    try {
      g = georef.geoToGrid(ll);
    } catch (const std::exception&) {  // far outside a UTM zone: no grid position at all
    }
    if (!(g.x >= 0 && g.y >= 0 && g.x < double(georef.width()) && g.y < double(georef.height())))
      throw Error("--goto: " + std::to_string(ll.latDeg) + ", " + std::to_string(ll.lonDeg) + " is outside " +
                  store.path());
    const double range = a.number("--range", 2000);
    if (!(range > 0)) throw Error("--range must be positive (metres)");
    pose = geo::lookAtPose(georef, {g.x, g.y, groundHeight(store, g) * ro.heightScale}, range, a.number("--heading", 0),
                           a.number("--pitch", -45));
  }
  geo::Camera cam;
  try {
    cam = geo::makeCamera(georef, pose, fov, w, h);
  } catch (const std::invalid_argument& e) {
    throw Error(e.what());
  }
  render::EglContext ctx;
  render::RayCaster caster(store, ro);
  if (ro.streaming) {
    // A still over a store too large to keep resident: stream until the clipmap has settled
    // around this view (the frames in between are not written).
    caster.settle(cam);
  }
  const render::Frame f = caster.render(cam);
  if (auto o = a.get("-o")) render::writePng(*o, f);
  if (auto e = a.get("--exr")) render::writeExr(*e, f, georef);
  if (!a.has("--quiet")) {
    size_t hits = 0;
    double steps = 0;
    const size_t n = size_t(w) * size_t(h);
    for (size_t i = 0; i < n; ++i) {
      hits += f.info[4 * i + 2] > 0.5f ? 1 : 0;
      steps += double(f.info[4 * i + 1]);
    }
    std::printf("%s: %dx%d, lod %s, %.1f%% hit, %.1f steps/ray, %.2f ms gpu, %.2f ms wall [%s]\n",
                a.get("-o").value_or(a.get("--exr").value_or("")).c_str(), w, h, render::toString(ro.lod),
                100.0 * double(hits) / double(n), steps / double(n), f.gpuMs, f.wallMs, ctx.renderer().c_str());
  }
  return 0;
}

}  // namespace tc::cli
