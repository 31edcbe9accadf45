// `terracast render STORE --flight F -o frames/frame_%05d.png`: a flight's frames as PNGs.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/CommandLine.h"
#include "app/render/EglContext.h"
#include "app/render/ImageFiles.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "geo/Flight.h"

namespace tc::cli {

namespace {

std::string framePath(const std::string& pattern, int i) {
  char buf[4096];
  if (pattern.find('%') != std::string::npos) {
    std::snprintf(buf, sizeof buf, pattern.c_str(), i);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%s/frame_%05d.png", pattern.c_str(), i);
  return buf;
}

}  // namespace

int runRenderFlight(const Args& a) {
  if (a.positional.size() != 1 || !a.get("-o"))
    throw Error("usage: terracast render STORE --flight F.csv -o DIR|PATTERN.png [--step S]");
  const geo::Flight flight = geo::Flight::load(*a.get("--flight"));
  const double step = flightStep(a, 1.0 / 30.0);
  const int n = flightFrameCount(flight, step);  // before anything is written
  render::RenderOptions ro = renderOptionsFrom(a);
  ro.streaming = true;
  const int w = ro.width, h = ro.height;
  const double fov = ro.fovDeg;
  const std::string pattern = *a.get("-o");
  if (pattern.find('%') == std::string::npos) std::filesystem::create_directories(pattern);
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const geo::Georef g = store.manifest().georef();
  render::EglContext ctx;
  render::RayCaster caster(store, ro);
  for (int i = 0; i < n; ++i) {
    const geo::Camera cam = geo::makeCamera(g, flight.at(flight.startTime() + i * step), fov, w, h);
    caster.step(cam);  // residency for this frame, as in a live flight
    const render::Frame f = caster.render(cam);
    render::writePng(framePath(pattern, i), f);
  }
  if (!a.has("--quiet")) std::printf("%d frames written (%s)\n", n, pattern.c_str());
  return 0;
}

}  // namespace tc::cli
