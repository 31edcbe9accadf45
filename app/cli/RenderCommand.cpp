// terracast render STORE: headless (EGL) ray cast of one camera -> PNG and/or EXR.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/CommandLine.h"
#include "app/render/CameraGround.h"
#include "app/render/CpuCaster.h"
#include "app/render/EglContext.h"
#include "app/render/FrameFurniture.h"
#include "app/render/ImageFiles.h"
#include "app/render/VideoFile.h"
#include "app/render/RayCaster.h"
#include "app/render/Sidecar.h"
#include "app/render/StoreStack.h"
#include "clipmap/Store.h"
#include "geo/AtomicFile.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "geo/Goto.h"

namespace tc::cli {

namespace {

/// --goto POSITION [--range M] [--heading DEG] [--pitch DEG]: the place (decimal, DMS, UTM or
/// MGRS) on the screen centre, seen from --range metres.
geo::CameraPose gotoPose(const Args& a, const clipmap::Store& store, const std::string& text,
                         const render::RenderOptions& ro) {
  const geo::LatLon place = geo::parseGoto(text);
  const double range = a.number("--range", 2000, geo::kGotoRange),
               heading = a.number("--heading", 0, geo::kHeadingRange),
               pitch = a.number("--pitch", -45, geo::kPitchRange);
  const std::string what = "--goto";
  store.placeOnGround(place, ro.heightScale, what);  // outside the store: its own error, not the one below
  try {
    return render::gotoPose(store, place, range, heading, pitch, ro, what);
  } catch (const Error& e) {  // flat: seen from so far that the camera is beyond the store's frame
    throw Error("--goto: with --range " + a.get("--range").value_or("2000") + ": the camera at " + e.what());
  }
}

/// The summary's GPU time: what the timer query measured, or that it measured nothing. llvmpipe
/// answers GL_TIME_ELAPSED with microseconds (~0.002 ms) around a dispatch whose glFinish takes
/// tens of ms: a timer reading under a thousandth of the wall time around the dispatch has not
/// timed it (on a GPU the two are within a small factor even for a tiny image).
std::string gpuTime(double gpuMs, double wallMs) {
  char b[64];
  if (gpuMs > 0 && gpuMs >= 1e-3 * wallMs)
    std::snprintf(b, sizeof b, "%.2f ms gpu", gpuMs);
  else if (gpuMs > 0)
    std::snprintf(b, sizeof b, "gpu timer n/a (it read %.2g ms)", gpuMs);
  else
    std::snprintf(b, sizeof b, "gpu timer n/a");
  return b;
}

enum class Backend { Gl, Cpu };

/// One still: settled (when streaming), cast, written; the summary line unless --quiet. `source`
/// names where the pose came from (--camera, --goto, the sidecar) in messages. A camera below the
/// ground is lifted above it (CameraGround.h) with a warning; the sidecar holds the pose used.
int renderStill(const Args& a, const clipmap::Store& store, geo::CameraPose pose, const render::RenderOptions& ro,
                const std::string& source, Backend backend) {
  const geo::Georef georef = store.georef();
  geo::Camera cam;
  try {
    cam = geo::makeCamera(georef, pose, ro.fovDeg, ro.width, ro.height);
    if (const std::string lifted = render::liftAboveGround(store, pose, ro.heightScale); !lifted.empty()) {
      std::fprintf(stderr, "terracast render: warning: %s: %s\n", source.c_str(), lifted.c_str());
      cam = geo::makeCamera(georef, pose, ro.fovDeg, ro.width, ro.height);
    }
  } catch (const std::exception& e) {  // a pose beyond a UTM store's frame (geo::Georef), a bad size
    throw Error(source + ": " + e.what());
  }
  render::validateFor(ro, store.path());
  render::placemarksOf(ro);  // a bad placemark file: its one line before anything is cast
  render::Frame f;
  render::FrameModel model{};
  std::string renderer, timing;
  if (backend == Backend::Cpu) {
    render::CpuCaster caster(store, ro, a.integer("--threads", 0, 1, 4096, "threads"));
    f = caster.render(cam);
    model = caster.frameModel(cam);
    renderer = caster.describe();
    timing = "cpu";
  } else {
    render::EglContext ctx;
    render::RayCaster caster(store, ro);
    if (ro.streaming) {
      // A still over a store too large to keep resident: stream until the clipmap has settled
      // around this view (the frames in between are not written).
      caster.settle(cam);
    }
    f = caster.render(cam);
    model = caster.frameModel(cam);
    renderer = ctx.renderer();
    timing = gpuTime(f.gpuMs, f.wallMs);
  }
  render::drawFurniture(f, {&store}, pose, ro);
  if (auto o = a.get("-o")) render::writeDisplayImage(*o, f);
  if (auto e = a.get("--exr")) render::writeExr(*e, f, georef);
  if (a.has("--sidecar")) render::writeSidecar(*a.get("-o") + ".json", store.path(), pose, ro);
  if (!a.has("--quiet")) {
    size_t hits = 0;
    double steps = 0;
    const size_t n = size_t(f.width) * size_t(f.height);
    for (size_t i = 0; i < n; ++i) {
      hits += f.info[4 * i + 2] > 0.5f ? 1 : 0;
      steps += double(f.info[4 * i + 1]);
    }
    std::printf("%s: %dx%d, earth %s, %s, %.1f%% hit, %.1f steps/ray, %s, %.2f ms wall [%s]\n",
                a.get("-o").value_or(a.get("--exr").value_or("")).c_str(), f.width, f.height, render::toString(model),
                render::accuracyText(ro).c_str(), 100.0 * double(hits) / double(n), steps / double(n), timing.c_str(),
                f.wallMs, renderer.c_str());
  }
  return 0;
}

/// Several stores on one globe (render::StoreStack): the ground under the camera and a goto's
/// place from the finest store there, the overview from the largest; one summary line and a line
/// a store.
int renderStack(const Args& a, const std::vector<const clipmap::Store*>& stores, geo::CameraPose pose,
                const render::RenderOptions& ro, const std::string& source) {
  render::placemarksOf(ro);
  render::EglContext ctx;
  render::StoreStack stack(stores, ro);
  try {
    const clipmap::Store& ground = stack.store(stack.finestAt({pose.latDeg, pose.lonDeg}));
    if (const std::string lifted = render::liftAboveGround(ground, pose, ro.heightScale); !lifted.empty())
      std::fprintf(stderr, "terracast render: warning: %s: %s\n", source.c_str(), lifted.c_str());
  } catch (const std::exception& e) {
    throw Error(source + ": " + e.what());
  }
  std::vector<render::StoreStack::View> used;
  render::Frame f = stack.render(pose, &used);
  render::drawFurniture(f, stores, pose, ro, stack.sceneHeights());
  std::vector<geo::Georef> georefs;
  std::vector<std::string> paths;
  for (size_t i = 0; i < stack.size(); ++i) {
    georefs.push_back(stack.store(i).georef());
    paths.push_back(stack.store(i).path());
  }
  if (auto o = a.get("-o")) render::writeDisplayImage(*o, f);
  if (auto e = a.get("--exr")) render::writeExr(*e, f, georefs);
  if (a.has("--sidecar")) render::writeSidecar(*a.get("-o") + ".json", paths, pose, ro);
  if (!a.has("--quiet")) {
    const size_t n = size_t(f.width) * size_t(f.height);
    std::vector<size_t> won(stack.size(), 0);
    size_t hits = 0;
    double steps = 0;
    for (size_t i = 0; i < n; ++i) {
      if (f.store[i] < stack.size()) {
        ++won[f.store[i]];
        ++hits;
      }
      steps += double(f.info[4 * i + 1]);
    }
    std::printf("%s: %dx%d, %zu stores, %s, %.1f%% hit, %.1f steps/ray, %s, %.2f ms wall [%s]\n",
                a.get("-o").value_or(a.get("--exr").value_or("")).c_str(), f.width, f.height, stack.size(),
                render::accuracyText(ro).c_str(), 100.0 * double(hits) / double(n), steps / double(n),
                gpuTime(f.gpuMs, f.wallMs).c_str(), f.wallMs, ctx.renderer().c_str());
    for (size_t i = 0; i < stack.size(); ++i) {
      if (used[i].cam)
        std::printf("  %s: earth %s, %.1f%% of the pixels, %zu holes\n", paths[i].c_str(),
                    render::toString(stack.caster(i).frameModel(*used[i].cam)), 100.0 * double(won[i]) / double(n),
                    stack.caster(i).holes(stack.caster(i).frameModel(*used[i].cam) == render::FrameModel::Globe));
      else
        std::printf("  %s: not cast: %s\n", paths[i].c_str(), used[i].skipped.c_str());
      if (const std::string shift = stack.describeShift(i); !shift.empty()) std::printf("  %s\n", shift.c_str());
    }
  }
  return 0;
}

/// `terracast render [STORE] --from-json SHOT.json -o out.png`: a screenshot again, headless,
/// from its sidecar (camera and every option; the store from the sidecar unless given).
int renderFromSidecar(const Args& a, const std::string& json, Backend backend) {
  for (const render::OptionSpec& s : render::optionTable())
    if (a.has(std::string("--") + s.name))
      throw Error(std::string("--") + s.name + ": the sidecar " + json + " sets every option; edit it instead");
  const render::Sidecar sc = render::readSidecar(json);
  std::vector<std::string> paths = a.positional;
  if (paths.empty()) {
    paths.push_back(sc.store);
    paths.insert(paths.end(), sc.more.begin(), sc.more.end());
  }
  std::vector<clipmap::Store> stores;
  for (const std::string& p : paths) stores.push_back(clipmap::Store::open(p));
  if (backend == Backend::Cpu) {
    if (stores.size() > 1) throw Error("--backend cpu: one store (several stores are cast by the GL backend)");
    return renderStill(a, stores[0], sc.pose, render::cpuBackendOptions(sc.options), json, backend);
  }
  if (stores.size() == 1) return renderStill(a, stores[0], sc.pose, sc.options, json, backend);
  std::vector<const clipmap::Store*> ptrs;
  for (const clipmap::Store& st : stores) ptrs.push_back(&st);
  return renderStack(a, ptrs, sc.pose, sc.options, json);
}

}  // namespace

int runRender(const Args& a) {
  render::RenderOptions ro = renderOptionsFrom(a);  // bad options first, before anything is opened
  const std::string backendName = a.get("--backend").value_or("auto");
  if (backendName != "auto" && backendName != "gl" && backendName != "cpu")
    throw Error("--backend: '" + backendName + "' is not a backend (valid: auto, gl, cpu)");
  if (a.get("--threads") && backendName == "gl") throw Error("--threads: the CPU backend's; give --backend cpu");
  a.integer("--threads", 0, 1, 4096, "threads");  // checked before anything is opened
  // auto: gl where a GL 4.5 context can be made (a GPU, or llvmpipe), else the CPU backend.
  const Backend backend = backendName == "cpu"                           ? Backend::Cpu
                          : backendName == "gl" || render::glAvailable() ? Backend::Gl
                                                                         : Backend::Cpu;
  if (backendName == "auto" && backend == Backend::Cpu)
    std::fprintf(stderr, "terracast render: no GL 4.5 device here (EGL): casting with the CPU backend\n");
  if (a.get("--flight")) return runRenderFlight(a, backend == Backend::Cpu);

  auto endsWith = [](const std::string& s, const std::string& e) {
    return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
  };
  if (!a.get("-o") && !a.get("--exr")) throw Error("nothing to write: give -o out.png and/or --exr out.exr");
  if (auto o = a.get("-o"); o && !render::isDisplayImageName(*o))
    throw Error(*o + ": -o writes PNG, JPEG, TIFF or OpenEXR; give a name ending in " + render::kDisplayImageNames +
                (render::isVideoName(*o) ? " (a video is made of a flight: --flight F.csv)" : ""));
  if (auto e = a.get("--exr"); e && !endsWith(*e, ".exr")) throw Error(*e + ": --exr writes OpenEXR; give a .exr name");
  if (a.has("--sidecar") && !a.get("-o")) throw Error("--sidecar writes PNG.json beside -o PNG: give -o");
  // Where the outputs go is checked before anything is rendered (issue 11).
  if (auto o = a.get("-o")) geo::checkCanWrite(*o, "-o");
  if (auto e = a.get("--exr")) geo::checkCanWrite(*e, "--exr");
  if (a.has("--sidecar")) geo::checkCanWrite(*a.get("-o") + ".json", "--sidecar");
  if (auto j = a.get("--from-json")) return renderFromSidecar(a, *j, backend);
  if (a.positional.empty()) throw Error("give a STORE (see terracast render --help)");
  if (a.get("--camera") && a.get("--goto")) throw Error("give --camera or --goto, not both");
  geo::CameraPose pose;
  std::vector<clipmap::Store> stores;
  for (const std::string& p : a.positional) {
    for (const clipmap::Store& s : stores)
      if (std::filesystem::equivalent(s.path(), p)) throw Error(p + ": given twice");
    stores.push_back(clipmap::Store::open(p));
  }
  if (backend == Backend::Cpu && stores.size() > 1)
    throw Error("--backend cpu: one store (several stores are cast by the GL backend)");
  const clipmap::Store& store = stores[0];
  if (backend == Backend::Cpu) ro = render::cpuBackendOptions(ro);
  std::vector<const clipmap::Store*> ptrs;
  for (const clipmap::Store& st : stores) ptrs.push_back(&st);
  // Several stores: a goto's ground from the finest there, the overview from the largest.
  std::vector<render::Footprint> fps;
  for (const clipmap::Store& st : stores) fps.push_back(render::footprintOf(st));
  auto finestAt = [&](geo::LatLon p) -> const clipmap::Store& {
    const int i = render::finestFootprintAt(fps, p);
    return stores[i < 0 ? render::largestFootprint(fps) : size_t(i)];
  };
  std::string source = "the overview";
  if (auto g = a.get("--goto")) {
    pose = gotoPose(a, stores.size() == 1 ? store : finestAt(geo::parseGoto(*g)), *g, ro);
    source = "--goto";
  } else if (auto c = a.get("--camera")) {
    try {
      pose = geo::parseCameraPose(*c);
    } catch (const std::invalid_argument& e) {
      throw Error(std::string("--camera: ") + e.what());
    }
    source = "--camera";
  } else if (stores.size() == 1) {
    pose = render::overviewPose(store, ro);  // the whole globe, or all of a regional store, from above
  } else {
    pose = render::overviewPose(stores[render::largestFootprint(fps)], ro);  // the globe when one is global
  }
  if (stores.size() == 1) return renderStill(a, store, pose, ro, source, backend);
  return renderStack(a, ptrs, pose, ro, source);
}

}  // namespace tc::cli
