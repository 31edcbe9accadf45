#include "app/bench/BenchViewSet.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/Args.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/InputFile.h"
#include "geo/Number.h"

namespace tc::bench {

namespace {

const char* kGeoHeader = "name,lat,lon,alt,heading,pitch,roll,height_scale";
const char* kGridHeader = "name,col_fraction,row_fraction,alt,heading,pitch,roll,height_scale";

/// The comma-separated cells of a line, each without surrounding blanks.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) {
    const size_t a = c.find_first_not_of(" \t\r"), b = c.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
  }
  return out;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

/// One row of numbers after the name; `where` is "FILE: line N".
View viewFromRow(const std::vector<std::string>& row, bool gridFractions, const geo::Georef& g,
                 const std::string& where) {
  if (row.size() != 8)
    throw Error(where + ": expected 8 cells (" + kGeoHeader + "), got " + std::to_string(row.size()));
  if (row[0].empty()) throw Error(where + ": the view has no name");
  double v[7];
  for (size_t i = 1; i < 8; ++i) {
    const std::optional<double> x = geo::parseFinite(row[i]);
    if (!x) throw Error(where + ": '" + row[i] + "' is not a number");
    v[i - 1] = *x;
  }
  View view{row[0], {v[0], v[1], v[2], v[3], v[4], v[5]}, v[6]};
  if (gridFractions) {
    if (v[0] < 0 || v[0] > 1 || v[1] < 0 || v[1] > 1) throw Error(where + ": grid fractions outside [0, 1]");
    const geo::LatLon ll = g.gridToGeo({v[0] * double(g.width()), v[1] * double(g.height())});
    view.pose.latDeg = ll.latDeg;
    view.pose.lonDeg = ll.lonDeg;
  }
  if (std::abs(view.pose.latDeg) > 90 || std::abs(view.pose.pitchDeg) > 90)
    throw Error(where + ": latitude or pitch outside [-90, 90]");
  if (!(view.heightScale > 0)) throw Error(where + ": height_scale must be positive");
  return view;
}

}  // namespace

std::vector<View> loadViews(const std::string& path, const geo::Georef& georef) {
  std::istringstream in(readInputFile(path, "camera set", uint64_t(16) << 20));
  std::vector<View> views;
  int lineNo = 0;
  bool header = false, gridFractions = false;
  for (std::string line; std::getline(in, line);) {
    ++lineNo;
    if (const auto h = line.find('#'); h != std::string::npos) line.resize(h);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> row = cells(line);
    const std::string where = path + ": line " + std::to_string(lineNo);
    if (!header) {
      gridFractions = joined(row) == kGridHeader;
      if (!gridFractions && joined(row) != kGeoHeader)
        throw Error(where + ": expected the header " + kGeoHeader + " (or " + kGridHeader + ")");
      header = true;
      continue;
    }
    views.push_back(viewFromRow(row, gridFractions, georef, where));
    for (size_t i = 0; i + 1 < views.size(); ++i)
      if (views[i].name == views.back().name) throw Error(where + ": a second view named '" + views[i].name + "'");
  }
  if (views.empty()) throw fileError(path, "no views");
  return views;
}

std::string viewsFileFor(const std::string& storeName, const cli::Args& a) {
  if (auto f = a.get("--views")) return *f;
  // Marble is ETOPO5's heights draped with imagery: the same camera set.
  const std::string file = "views_" + (storeName == "marble" ? std::string("etopo5") : storeName) + ".csv";
  const std::string inSource = std::string(TC_SOURCE_DIR) + "/assets/bench/" + file, inCwd = "assets/bench/" + file;
  std::error_code ec;
  if (std::filesystem::exists(inSource, ec)) return inSource;
  if (std::filesystem::exists(inCwd, ec)) return inCwd;
  throw fileError(inSource, "no camera set for store name '" + storeName +
                                "' (nor in ./assets/bench/); name the store after one or give --views FILE");
}

BenchStore openBenchStore(const std::string& spec, const cli::Args& a) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw Error("'" + spec + "' is not NAME=STORE");
  BenchStore b{spec.substr(0, eq), clipmap::Store::open(spec.substr(eq + 1)), {}};
  b.views = loadViews(viewsFileFor(b.name, a), b.store.georef());
  return b;
}

std::vector<cli::OptionDecl> benchViewOptions(std::vector<cli::OptionDecl> own, const char* warmupDefault) {
  own.insert(own.end(),
             {{"--repeats", "N", "rounds", "5", "timed rounds; each option set takes 3 dispatches per round"},
              {"--warmup", "N", "dispatches", warmupDefault, "unmeasured dispatches per view before the rounds"},
              {"--csv", "FILE", "", "", "one row per table row"},
              {"--views", "FILE", "", "assets/bench/views_NAME.csv",
               "the camera set for every store (name,lat,lon,alt,heading,pitch,roll,height_scale)"}});
  return own;
}

BenchSetup setUpBench(const cli::Args& a, int warmupDefault, const char* csvHeader) {
  BenchSetup b;
  b.repeats = a.integer("--repeats", 5, 1, 100000, "rounds");
  b.warmup = a.integer("--warmup", warmupDefault, 0, 1000000, "dispatches");
  b.csvPath = a.get("--csv");
  if (b.csvPath) geo::checkCanWrite(*b.csvPath, "--csv");
  for (const std::string& spec : a.positional) b.stores.push_back(openBenchStore(spec, a));
  b.csv << csvHeader << "\n";
  return b;
}

void BenchSetup::finish() const {
  if (csvPath) geo::writeFileAtomically(*csvPath, csv.str());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double Timings::medianMs() const {
  std::vector<double> ms;
  for (size_t i = 0; i < gpuMs.size(); ++i) ms.push_back(gpuMs[i] > 0.05 * wallMs[i] ? gpuMs[i] : wallMs[i]);
  return median(ms);
}

std::vector<Timings> timeInterleaved(render::RayCaster& caster, const geo::Camera& cam,
                                     const std::vector<render::RenderOptions>& sets, size_t warmWith, int warmup,
                                     int repeats) {
  caster.setOptions(sets[warmWith]);
  caster.timeDispatches(cam, warmup);
  std::vector<Timings> t(sets.size());
  for (int r = 0; r < repeats; ++r)
    for (size_t k = 0; k < sets.size(); ++k) {
      caster.setOptions(sets[k]);
      for (const auto& [gm, wm] : caster.timeDispatches(cam, 3)) {
        t[k].gpuMs.push_back(gm);
        t[k].wallMs.push_back(wm);
      }
    }
  return t;
}

reference::LodRule referenceRule(render::LodMode rule) {
  return rule == render::LodMode::Paper   ? reference::LodRule::Paper
         : rule == render::LodMode::Pixel ? reference::LodRule::Pixel
                                          : reference::LodRule::Exact;
}

reference::CastOptions castOptionsFor(const render::RenderOptions& ro) {
  reference::CastOptions co;
  co.lod = referenceRule(render::effectiveLod(ro));
  co.lodBias = render::effectiveLodBias(ro);
  co.heightScale = ro.heightScale;
  co.stepCap = ro.stepCap;
  co.refine = reference::Refine(int(ro.refine));  // the same numbering (RefineMode, Refine)
  co.refineSteps = ro.refineSteps;
  co.maxErrorPx = ro.maxErrorPx;
  return co;
}

RayCounts countRays(const render::Frame& f) {
  const size_t n = size_t(f.width) * size_t(f.height);
  std::vector<float> steps(n);
  double sumSteps = 0, fetches = 0, hits = 0, levels = 0;
  for (size_t i = 0; i < n; ++i) {
    steps[i] = f.info[4 * i + 1];
    sumSteps += steps[i];
    const bool hit = f.info[4 * i + 2] > 0.5f;
    // Per step one height texel; the tile-map and refinement reads the shader counts (info.w);
    // 5 height texels to shade a hit (centre and four neighbours).
    fetches += double(steps[i]) + double(f.info[4 * i + 3]) + (hit ? 5 : 0);
    hits += hit ? 1 : 0;
    levels += hit ? double(f.info[4 * i]) : 0;
  }
  std::nth_element(steps.begin(), steps.begin() + long(n * 99 / 100), steps.end());
  return {sumSteps / double(n), double(steps[n * 99 / 100]), fetches / double(n), hits / double(n),
          hits > 0 ? levels / hits : 0.0};
}

}  // namespace tc::bench
