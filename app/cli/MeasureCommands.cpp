// Measurements on the terrain (issue 16): terracast los (line of sight), terracast profile
// (an elevation profile as CSV) and terracast viewshed (a GeoTIFF).
#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/ParetoPlot.h"
#include "app/measure/LineOfSight.h"
#include "app/measure/Profile.h"
#include "app/measure/Viewshed.h"
#include "app/measure/ViewshedGl.h"
#include "clipmap/Store.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/Goto.h"

namespace tc::cli {

namespace {

/// The place of option `opt` (any notation --goto takes), on the store's grid.
geo::LatLon placeOption(const Args& a, const std::string& opt, const measure::GroundModel& ground,
                        const std::string& store) {
  const auto text = a.get(opt);
  if (!text) throw Error(opt + " PLACE is required (e.g. " + opt + " \"57.70, 11.97\")");
  geo::LatLon ll;
  try {
    ll = geo::parseGoto(*text);
  } catch (const std::exception& e) {
    std::string m = e.what();
    if (m.rfind("--goto: ", 0) == 0) m = opt + ": " + m.substr(8);
    throw Error(m);
  }
  if (!ground.holds(ll)) {
    char b[96];
    std::snprintf(b, sizeof b, "%.6f, %.6f", ll.latDeg, ll.lonDeg);
    throw Error(opt + ": " + b + " is outside " + store + " (terracast info shows its extent)");
  }
  return ll;
}

std::string place(const geo::LatLon& ll) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6f, %.6f", ll.latDeg, ll.lonDeg);
  return b;
}

}  // namespace

int runLos(const Args& a) {
  if (a.positional.size() != 1) throw Error("usage: terracast los STORE --from PLACE --to PLACE");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const measure::GroundModel ground(store, a.has("--sea-surface"), measure::GroundModel::Load::Tiles);
  const geo::NumberRange heights{-1e4, 1e8, "m"};
  const double fromH = a.number("--from-height", 2.0, heights), toH = a.number("--to-height", 0.0, heights);
  const bool absolute = a.has("--absolute");
  const double refraction = a.number("--refraction", measure::kStandardRefraction, geo::NumberRange{-1, 1, ""});
  const auto jsonPath = a.get("--json");
  if (jsonPath) geo::checkCanWrite(*jsonPath, "--json");
  measure::SightEnd from{placeOption(a, "--from", ground, store.path()), 0};
  measure::SightEnd to{placeOption(a, "--to", ground, store.path()), 0};
  auto endHeight = [&](const measure::SightEnd& e, double h, const char* opt) {
    if (absolute) return h;
    const double g = ground.heightAt(e.ll);
    if (std::isnan(g))
      throw Error(std::string(opt) + ": " + place(e.ll) + " is on nodata in " + store.path() +
                  ": no ground to stand on (pass --absolute and heights above the ellipsoid)");
    return g + h;
  };
  from.heightM = endHeight(from, fromH, "--from");
  to.heightM = endHeight(to, toH, "--to");
  const measure::SightResult r = measure::lineOfSight(ground, from, to, refraction);
  std::printf(
      "from %s at %.2f m, to %s at %.2f m (above the ellipsoid): %.1f m apart (geodesic %.1f m), %lld samples\n",
      place(from.ll).c_str(), from.heightM, place(to.ll).c_str(), to.heightM, r.distanceM, r.geodesicM,
      (long long)r.samples);
  if (r.visible) {
    if (std::isinf(r.minClearanceM))
      std::printf("visible: no ground under the line\n");
    else
      std::printf("visible: the line clears the ground by %.2f m at least, at %s, %.1f m from the observer\n",
                  r.minClearanceM, place(r.minClearanceLL).c_str(), r.minClearanceAlongM);
  } else {
    std::printf(
        "blocked: the line meets the ground at %s (%.2f m), %.1f m from the observer, %.1f m before the "
        "target\n",
        place(r.blockLL).c_str(), r.blockHeightM, r.blockAlongM, r.distanceM - r.blockAlongM);
  }
  if (jsonPath) {
    auto ll = [](const geo::LatLon& p) { return nlohmann::json::array({p.latDeg, p.lonDeg}); };
    nlohmann::json j = {{"store", store.path()},
                        {"from", {{"latlon", ll(from.ll)}, {"height_m", from.heightM}}},
                        {"to", {{"latlon", ll(to.ll)}, {"height_m", to.heightM}}},
                        {"heights", "above the WGS 84 ellipsoid"},
                        {"refraction", refraction},
                        {"distance_m", r.distanceM},
                        {"geodesic_m", r.geodesicM},
                        {"visible", r.visible}};
    if (!r.visible)
      j["blocked"] = {{"latlon", ll(r.blockLL)}, {"ground_m", r.blockHeightM}, {"from_observer_m", r.blockAlongM}};
    else if (!std::isinf(r.minClearanceM))
      j["lowest_clearance"] = {{"latlon", ll(r.minClearanceLL)},
                               {"clearance_m", r.minClearanceM},
                               {"from_observer_m", r.minClearanceAlongM}};
    geo::writeFileAtomically(*jsonPath, j.dump(2) + "\n");
  }
  return 0;
}

int runProfile(const Args& a) {
  if (a.positional.size() != 1) throw Error("usage: terracast profile STORE --from PLACE --to PLACE -o PROFILE.csv");
  const auto out = a.get("-o");
  if (!out) throw Error("-o PROFILE.csv is required (the profile's distance, place and height per sample)");
  geo::checkCanWrite(*out, "-o");
  const auto plot = a.get("--plot");
  if (plot) geo::checkCanWrite(*plot, "--plot");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const measure::GroundModel ground(store, a.has("--sea-surface"), measure::GroundModel::Load::Tiles);
  const geo::LatLon from = placeOption(a, "--from", ground, store.path());
  const geo::LatLon to = placeOption(a, "--to", ground, store.path());
  // By default a sample per level-0 cell along the way (the smaller cell side at either end).
  const int samples = a.integer("--samples", measure::samplesPerCell(ground, from, to), 2, 1000000, "samples");
  const std::vector<measure::ProfilePoint> pts = measure::profile(ground, from, to, samples);
  std::string csv = "distance_m,lat,lon,height_m\n";
  for (const measure::ProfilePoint& p : pts) {
    char b[128];
    std::snprintf(b, sizeof b, "%.3f,%.8f,%.8f,%.3f\n", p.distanceM, p.ll.latDeg, p.ll.lonDeg, p.heightM);
    csv += b;
  }
  geo::writeFileAtomically(*out, csv);
  const measure::ProfileStats s = measure::profileStats(pts);
  const char* datum = store.manifest().datum == geo::HeightDatum::Ellipsoid ? "above the ellipsoid" : "above the geoid";
  if (plot) {
    PlotSpec spec;
    char title[160];
    std::snprintf(title, sizeof title, "Elevation profile, %.4f, %.4f to %.4f, %.4f", from.latDeg, from.lonDeg,
                  to.latDeg, to.lonDeg);
    spec.title = title;
    spec.xLabel = "distance along the geodesic (km)";
    spec.yLabel = std::string("height (m, ") + datum + ")";
    spec.series = {"level 0"};
    spec.connect = true;
    spec.drawFront = false;
    for (const measure::ProfilePoint& p : pts) spec.points.push_back({p.distanceM / 1000.0, p.heightM, 0, "", false});
    writePlotPng(*plot, spec);
  }
  std::printf(
      "%s: %d samples over %.1f m (geodesic), %.1f m along the ground, heights %.2f .. %.2f m (%s), ascent %.1f m, "
      "descent %.1f m%s\n",
      out->c_str(), samples, s.lengthM, s.surfaceM, s.minM, s.maxM, datum, s.ascentM, s.descentM,
      s.nodata ? (", " + std::to_string(s.nodata) + " on nodata").c_str() : "");
  return 0;
}

int runViewshed(const Args& a) {
  if (a.positional.size() != 1)
    throw Error("usage: terracast viewshed STORE --observer PLACE [--radius M] -o VIEWSHED.tif");
  const auto out = a.get("-o");
  if (!out) throw Error("-o VIEWSHED.tif is required (a GeoTIFF on the store's grid: visible, invisible, out of range)");
  geo::checkCanWrite(*out, "-o");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const measure::GroundModel ground(store, a.has("--sea-surface"));
  measure::ViewshedSpec spec;
  spec.observer = placeOption(a, "--observer", ground, store.path());
  const geo::NumberRange heights{-1e4, 1e8, "m"};
  spec.observerHeightM = a.number("--observer-height", 2.0, heights);
  spec.targetHeightM = a.number("--target-height", 0.0, heights);
  spec.absolute = a.has("--absolute");
  spec.radiusM = a.number("--radius", 10000.0, geo::NumberRange{1, 2e6, "m"});
  spec.refraction = a.number("--refraction", measure::kStandardRefraction, geo::NumberRange{-1, 1, ""});
  spec.threads = a.integer("--threads", 0, 0, 1024, "threads");
  int values[3] = {a.integer("--visible-value", 255, 0, 255, "value"), a.integer("--invisible-value", 0, 0, 255, "value"),
                   a.integer("--out-of-range-value", 0, 0, 255, "value")};
  const int nodata = a.has("--nodata") ? a.integer("--nodata", 0, 0, 255, "value") : -1;
  const std::string backend = a.get("--backend").value_or("auto");
  if (backend != "auto" && backend != "gl" && backend != "cpu")
    throw Error("--backend: '" + backend + "' is not auto, gl or cpu");
  measure::Viewshed v;
  std::string where = "cpu";
  // auto: the GPU where cells are at most 1 km (its per-cell local frames are exact to well under a
  // centimetre there; on ETOPO5's 9 km cells a grazing line 300 km long can tip), else every core.
  const bool fine = ground.cellMetresAt(spec.observer) <= 1000;
  if (backend == "cpu" || (backend == "auto" && !fine)) {
    v = measure::viewshed(ground, spec);
  } else {
    try {
      std::string renderer;
      v = measure::viewshedGl(ground, spec, &renderer);
      where = "gl, " + renderer;
    } catch (const Error& e) {
      if (backend == "gl") throw;
      std::fprintf(stderr, "terracast viewshed: no GL 4.5 device here (%s): casting on the CPU\n", e.what());
      v = measure::viewshed(ground, spec);
    }
  }
  measure::writeViewshedTiff(*out, ground, v, values, nodata);
  const int64_t seen = v.visible + v.invisible;
  std::printf(
      "%s: %lldx%lld cells, %lld within %.0f m: %lld visible (%.1f %%), %lld not; observer %s at %.2f m (above the "
      "ellipsoid); %.2f s (%s), %.1f nodes and %.1f patches per target\n",
      out->c_str(), (long long)v.width, (long long)v.height, (long long)seen, spec.radiusM, (long long)v.visible,
      seen ? 100.0 * double(v.visible) / double(seen) : 0.0, (long long)v.invisible, place(spec.observer).c_str(),
      v.observerHeightM, v.seconds, where.c_str(), seen ? double(v.nodes) / double(seen) : 0.0,
      seen ? double(v.patches) / double(seen) : 0.0);
  return 0;
}

}  // namespace tc::cli
