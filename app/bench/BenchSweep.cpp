// `terracast bench sweep NAME=STORE ...` (issue 14): the speed/accuracy trade measured. Per
// view (the store's camera set, or frames along --flight) a grid of settings — the one knob
// --max-error at several values, the expert switches (LOD rule x bias x refinement), and the
// baselines: (a) level 0 marched in uniform steps of half a cell (relief mapping; unrefined and
// linear), (b) the max-pyramid walk without LOD termination (l_min = l_low, Dick et al.),
// (c) exact mode refined (= --max-error 0), exact with 64 bicubic steps, and (d) the CPU
// reference on every core — each timed (interleaved, median), counted (steps and texel fetches
// per ray, device-independent) and compared with the dense reference (the exact crossing of the
// bilinear level-0 surface, CPU in double: silhouette error in px, hit-mask disagreement, depth
// error in cells, image error). A table per store averaged over its views, a CSV of every row,
// and (terracast, not terracast-device) Pareto plots: error against frame time and against
// texel fetches per ray, the default marked.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "app/bench/BenchCommands.h"
#include "app/bench/BenchViewSet.h"
#include "app/bench/RefineQuality.h"
#include "app/cli/Args.h"
#include "app/render/EglContext.h"
#include "clipmap/Residency.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/Flight.h"

namespace tc::bench {

namespace {

PlotWriter gPlotWriter = nullptr;

/// One setting of the grid.
struct Setting {
  std::string name;  ///< "max-error 1", "paper bias 2 linear", "(b) no LOD termination", ...
  std::string kind;  ///< knob | expert | baseline
  render::RenderOptions ro;
  bool cpu = false;  ///< (d): the CPU reference casts it
};

std::string fmtNum(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::vector<Setting> makeSettings(const render::RenderOptions& base, const std::vector<double>& maxErrors, bool full) {
  std::vector<Setting> s;
  for (double e : maxErrors) {
    Setting k{"max-error " + fmtNum(e), "knob", base};
    k.ro.maxErrorPx = e;
    s.push_back(k);
  }
  if (full)
    for (render::LodMode lod : {render::LodMode::Paper, render::LodMode::Pixel})
      for (double bias : {0.0, 2.0})
        for (render::RefineMode rm : {render::RefineMode::None, render::RefineMode::Linear, render::RefineMode::Bicubic}) {
          Setting x{std::string(render::toString(lod)) + " bias " + fmtNum(bias) + " " + render::toString(rm), "expert",
                    base};
          x.ro.lod = lod;
          x.ro.lodBias = bias;
          x.ro.refine = rm;
          x.ro.refineSteps = 16;
          s.push_back(x);
        }
  {  // The A/B of l_opt's cost: the default with the per-level depth test instead of the faces.
    Setting x{"max-error " + fmtNum(base.maxErrorPx) + ", lod-test depth", "ab", base};
    x.ro.lodTest = render::LodTest::Depth;
    s.push_back(x);
  }
  auto exact = [&](const char* name, render::RefineMode rm, int steps) {
    Setting x{name, "baseline", base};
    x.ro.lod = render::LodMode::Exact;
    x.ro.refine = rm;
    x.ro.refineSteps = steps;
    s.push_back(x);
  };
  for (render::RefineMode rm : {render::RefineMode::None, render::RefineMode::Linear}) {
    Setting x{std::string("(a) march 1/2 cell, ") + render::toString(rm), "baseline", base};
    x.ro.traversal = render::Traversal::March;
    x.ro.refine = rm;
    s.push_back(x);
  }
  exact("(b) no LOD termination", render::RefineMode::None, 16);
  exact("(c) exact, linear", render::RefineMode::Linear, 16);
  exact("exact, bicubic 64", render::RefineMode::Bicubic, 64);
  Setting cpu{"(d) CPU reference, default", "baseline", base};
  cpu.cpu = true;
  s.push_back(cpu);
  return s;
}

/// The CPU reference's frame of `cam` (hits and steps; no colour) on every core, and its wall time.
render::Frame cpuFrame(const reference::HeightPyramid& pyr, const geo::Camera& cam, const reference::CastOptions& co,
                       double& wallMs) {
  render::Frame f;
  f.width = cam.width;
  f.height = cam.height;
  const size_t n = size_t(cam.width) * size_t(cam.height);
  f.hit.assign(4 * n, std::nanf(""));
  f.info.assign(4 * n, 0.f);
  f.rgba.assign(4 * n, 0);
  const reference::Pinhole pin = reference::Pinhole::fromAxes(cam);
  std::atomic<int> nextRow{0};
  auto work = [&] {
    for (int y; (y = nextRow.fetch_add(1)) < cam.height;)
      for (int x = 0; x < cam.width; ++x) {
        const reference::CastHit h = reference::castPixel(pyr, pin, x, y, co);
        const size_t i = size_t(y) * size_t(cam.width) + size_t(x);
        f.info[4 * i + 1] = float(h.steps);
        if (!h.hit) continue;
        f.hit[4 * i] = float(h.col - std::floor(cam.posGrid.x));
        f.hit[4 * i + 1] = float(h.row - std::floor(cam.posGrid.y));
        f.hit[4 * i + 2] = float(h.heightM);
        f.hit[4 * i + 3] = float(h.t);
        f.info[4 * i] = float(h.level);
        f.info[4 * i + 2] = 1;
      }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  const int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  for (int k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

/// One row: a setting on one view (or, view "all", the mean over a store's views).
struct Row {
  std::string store, view, setting, kind;
  double maxError = -1;  ///< the knob's value (-1: not a knob row)
  double ms = 0, stepsPerRay = 0, fetchesPerRay = 0, hitPct = 0;
  RefineError err;
  bool isDefault = false;
};

void countInto(const render::Frame& f, Row& r) {
  const RayCounts c = countRays(f);
  r.stepsPerRay = c.stepsPerRay;
  r.fetchesPerRay = c.fetchesPerRay;
  r.hitPct = 100.0 * c.hitFraction;
}

std::string csvHeader() {
  return "store,view,setting,kind,max_error,width,height,ms,steps_per_ray,fetches_per_ray,hit_pct,mask_pct,"
         "silhouette_mean_px,silhouette_p95_px,silhouette_max_px,depth_p50_cells,depth_p95_cells,image_mean_abs,"
         "psnr_db,default,renderer";
}

std::string csvRow(const Row& r, int w, int h, const std::string& renderer) {
  std::ostringstream o;
  o.precision(10);  // --from-csv prints the same tables again
  o << r.store << "," << r.view << ",\"" << r.setting << "\"," << r.kind << "," << r.maxError << "," << w << "," << h
    << "," << r.ms << "," << r.stepsPerRay << "," << r.fetchesPerRay << "," << r.hitPct << "," << r.err.hitMaskPct
    << "," << r.err.silhouette.meanPx << "," << r.err.silhouette.p95Px << "," << r.err.silhouette.maxPx << ","
    << r.err.depthP50 << "," << r.err.depthP95 << "," << r.err.imageMeanAbs << "," << r.err.psnrDb << ","
    << (r.isDefault ? 1 : 0) << ",\"" << renderer << "\"";
  return o.str();
}

/// The mean of a store's rows per setting (view "all"); the p95 and max silhouette errors are
/// the worst view's.
std::vector<Row> meanOverViews(const std::vector<Row>& rows) {
  std::vector<Row> out;
  std::map<std::string, size_t> at;
  std::map<std::string, int> count;
  for (const Row& r : rows) {
    auto [it, fresh] = at.emplace(r.setting, out.size());
    if (fresh) {
      Row m = r;
      m.view = "all";
      m.ms = m.stepsPerRay = m.fetchesPerRay = m.hitPct = 0;
      m.err = RefineError{};
      out.push_back(m);
    }
    Row& m = out[it->second];
    ++count[r.setting];
    m.ms += r.ms;
    m.stepsPerRay += r.stepsPerRay;
    m.fetchesPerRay += r.fetchesPerRay;
    m.hitPct += r.hitPct;
    m.err.hitMaskPct += r.err.hitMaskPct;
    m.err.silhouette.meanPx += r.err.silhouette.meanPx;
    m.err.silhouette.p95Px = std::max(m.err.silhouette.p95Px, r.err.silhouette.p95Px);
    m.err.silhouette.maxPx = std::max(m.err.silhouette.maxPx, r.err.silhouette.maxPx);
    m.err.depthP50 += r.err.depthP50;
    m.err.depthP95 += r.err.depthP95;
    m.err.imageMeanAbs += r.err.imageMeanAbs;
    m.err.psnrDb += r.err.psnrDb;
  }
  for (Row& m : out) {
    const double n = count[m.setting];
    m.ms /= n;
    m.stepsPerRay /= n;
    m.fetchesPerRay /= n;
    m.hitPct /= n;
    m.err.hitMaskPct /= n;
    m.err.silhouette.meanPx /= n;
    m.err.depthP50 /= n;
    m.err.depthP95 /= n;
    m.err.imageMeanAbs /= n;
    m.err.psnrDb /= n;
  }
  return out;
}

/// Rows no other row beats in both cost and silhouette error (GPU rows only).
std::vector<bool> onFront(const std::vector<Row>& rows, double Row::*cost) {
  std::vector<bool> front(rows.size(), false);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].setting.rfind("(d)", 0) == 0) continue;
    bool dominated = false;
    for (size_t j = 0; j < rows.size() && !dominated; ++j) {
      if (j == i || rows[j].setting.rfind("(d)", 0) == 0) continue;
      const double ci = rows[i].*cost, cj = rows[j].*cost;
      const double ei = rows[i].err.silhouette.meanPx, ej = rows[j].err.silhouette.meanPx;
      dominated = cj <= ci && ej <= ei && (cj < ci || ej < ei);
    }
    front[i] = !dominated;
  }
  return front;
}

void printStoreTable(const std::string& store, const std::vector<Row>& mean) {
  const std::vector<bool> frontT = onFront(mean, &Row::ms), frontF = onFront(mean, &Row::fetchesPerRay);
  const Row* b = nullptr;
  for (const Row& r : mean)
    if (r.setting.rfind("(b)", 0) == 0) b = &r;
  std::printf("\n%s, mean over its views (front: on the Pareto front of silhouette error against ms / fetches):\n\n",
              store.c_str());
  std::printf(
      "| setting | ms | vs (b) | steps/ray | fetches/ray | silhouette px (mean) | p95 (worst view) | mask %% | depth "
      "p50 cells | image err | PSNR dB | front |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (size_t i = 0; i < mean.size(); ++i) {
    const Row& r = mean[i];
    std::printf("| %s%s | %.2f | %.2fx | %.2f | %.2f | %.3f | %.1f | %.3f | %.3f | %.2f | %.1f | %s%s |\n",
                r.setting.c_str(), r.isDefault ? " (default)" : "", r.ms, b ? b->ms / r.ms : 0.0, r.stepsPerRay,
                r.fetchesPerRay, r.err.silhouette.meanPx, r.err.silhouette.p95Px, r.err.hitMaskPct, r.err.depthP50,
                r.err.imageMeanAbs, r.err.psnrDb, frontT[i] ? "time" : "", frontF[i] ? (frontT[i] ? "+fetches" : "fetches") : "");
  }
  std::fflush(stdout);
}

/// The plots of one store's mean rows: silhouette error against ms and against fetches per ray.
void plotStore(const std::string& prefix, const std::string& store, const std::vector<Row>& mean, int w, int h,
               const std::string& renderer) {
  for (int costKind = 0; costKind < 2; ++costKind) {
    cli::PlotSpec p;
    const bool time = costKind == 0;
    p.title = store + " " + std::to_string(w) + "x" + std::to_string(h) + ": error vs " +
              (time ? "time, " + renderer.substr(0, renderer.find(' ')) : "texel fetches (any device)");
    p.xLabel = time ? "ms per frame (mean over the views)" : "texel fetches per ray";
    p.yLabel = "mean silhouette error, px";
    p.series = {"--max-error PX (the knob)", "expert switches", "baselines"};
    p.logX = true;
    for (const Row& r : mean) {
      if (r.setting.rfind("(d)", 0) == 0 && !time) continue;  // the CPU's steps are another walk's
      cli::PlotPoint pt;
      pt.x = time ? r.ms : r.fetchesPerRay;
      pt.y = r.err.silhouette.meanPx;
      pt.series = r.kind == "knob" ? 0 : r.kind == "expert" ? 1 : 2;
      if (r.kind == "knob") pt.label = fmtNum(r.maxError) + " px";
      if (r.kind == "baseline") pt.label = r.setting;
      if (r.kind == "ab") pt.label = "lod-test depth";
      if (r.isDefault) {
        pt.label = "default (" + fmtNum(r.maxError) + " px)";
        pt.highlight = true;
      }
      p.points.push_back(pt);
    }
    const std::string path = prefix + "_" + store + (time ? "_time.png" : "_fetches.png");
    gPlotWriter(path, p);
    std::printf("wrote %s\n", path.c_str());
  }
}

/// The views of a store: its camera set, or --frames poses along --flight.
std::vector<View> sweepViews(const BenchStore& s, const cli::Args& a) {
  const auto flight = a.get("--flight");
  if (!flight) return s.views;
  const geo::Flight f = geo::Flight::load(*flight);
  const int n = int(a.number("--frames", 4, {1, 1000, "frames"}));
  const double hs = a.number("--height-scale", 1, {0.001, 10000, "x"});
  std::vector<View> out;
  for (int k = 0; k < n; ++k) {
    const double t = n == 1 ? 0 : f.duration() * double(k) / double(n - 1);
    out.push_back({"t" + fmtNum(std::round(t * 100) / 100), f.at(t), hs});
  }
  return out;
}

std::vector<double> parseList(const std::string& text, const char* option) {
  std::vector<double> v;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != 0 || !(x >= 0 && x <= 64))
      throw Error(std::string(option) + ": '" + item + "' is not a pixel value in 0..64 (give e.g. 0,0.5,1,2)");
    v.push_back(x);
  }
  if (v.empty()) throw Error(std::string(option) + ": no values (give e.g. 0,0.5,1,2)");
  return v;
}

/// One CSV line's fields ("quoted" fields may hold commas; "" inside is a quote).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      out.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

/// `bench sweep --from-csv FILE [--plot PREFIX]`: the tables and the plots again from a sweep's
/// CSV (the device's terracast-device writes CSVs, no images): every store's mean rows (view
/// "all"), in the file's order.
int runSweepFromCsv(const cli::Args& a, const std::string& path) {
  if (!a.positional.empty())
    throw Error("--from-csv " + path + ": the stores come from the CSV; give no NAME=STORE with it");
  for (const char* o : {"--size", "--max-errors", "--grid", "--flight", "--csv", "--json"})
    if (a.has(o)) throw Error(std::string(o) + ": not with --from-csv (the CSV holds the sweep; give --plot PREFIX)");
  const auto plot = a.get("--plot");
  if (plot && !gPlotWriter) throw Error("--plot: this binary writes no images (terracast-device): run terracast");
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot read the sweep CSV (give the file bench sweep --csv wrote)");
  std::string line;
  if (!std::getline(in, line) || line != csvHeader())
    throw Error(path + ": line 1: not a bench sweep CSV header (give the file bench sweep --csv wrote)");
  struct Store {
    std::string name, renderer;
    int w = 0, h = 0;
    std::vector<Row> mean;
  };
  std::vector<Store> stores;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> f = csvFields(line);
    auto bad = [&](const std::string& why) { return Error(path + ": line " + std::to_string(n) + ": " + why); };
    if (f.size() != 21) throw bad(std::to_string(f.size()) + " fields where the header has 21");
    auto num = [&](size_t i) {
      char* end = nullptr;
      const double x = std::strtod(f[i].c_str(), &end);
      if (f[i].empty() || *end != 0 || !std::isfinite(x)) throw bad("field " + std::to_string(i + 1) + " '" + f[i] + "' is not a number");
      return x;
    };
    if (f[1] != "all") continue;  // per-view rows: the tables and plots are the means
    Row r;
    r.store = f[0];
    r.view = f[1];
    r.setting = f[2];
    r.kind = f[3];
    r.maxError = num(4);
    r.ms = num(7);
    r.stepsPerRay = num(8);
    r.fetchesPerRay = num(9);
    r.hitPct = num(10);
    r.err.hitMaskPct = num(11);
    r.err.silhouette.meanPx = num(12);
    r.err.silhouette.p95Px = num(13);
    r.err.silhouette.maxPx = num(14);
    r.err.depthP50 = num(15);
    r.err.depthP95 = num(16);
    r.err.imageMeanAbs = num(17);
    r.err.psnrDb = num(18);
    r.isDefault = f[19] == "1";
    if (stores.empty() || stores.back().name != r.store) {
      stores.push_back({r.store, f[20], int(num(5)), int(num(6)), {}});
    }
    stores.back().mean.push_back(r);
  }
  if (stores.empty()) throw Error(path + ": no mean rows (view 'all'): was the sweep cut short?");
  for (const Store& s : stores) {
    std::printf("%s: %dx%d on %s (from %s)\n", s.name.c_str(), s.w, s.h, s.renderer.c_str(), path.c_str());
    printStoreTable(s.name, s.mean);
    std::printf("\n");
    if (plot) plotStore(*plot, s.name, s.mean, s.w, s.h, s.renderer);
  }
  return 0;
}

int runBenchSweep(const cli::Args& a) {
  if (const auto csv = a.get("--from-csv")) return runSweepFromCsv(a, *csv);
  if (a.positional.empty()) throw Error("give NAME=STORE ... (or --from-csv FILE for a sweep's CSV again)");
  const auto [w, h] = cli::parseSize(a.get("--size").value_or("320x180"));
  const std::vector<double> maxErrors = parseList(a.get("--max-errors").value_or("0,0.25,0.5,1,2,4,8"), "--max-errors");
  const std::string grid = a.get("--grid").value_or("full");
  if (grid != "full" && grid != "knob") throw Error("--grid: '" + grid + "' is not full or knob");
  const auto plot = a.get("--plot");
  if (plot && !gPlotWriter)
    throw Error("--plot: this binary writes no images (terracast-device): give --csv FILE, or run the sweep with "
                "terracast for the plots");
  if (plot) geo::checkCanWrite(*plot + "_check.png", "--plot");
  BenchSetup b = setUpBench(a, 20, csvHeader().c_str());
  render::EglContext ctx;
  const render::RenderOptions defaults;
  render::RenderOptions base;
  base.earth = render::EarthModel::Flat;  // the flat frame, as the dense reference (flat: bicubic rows too)
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::printf(
      "size %dx%d, earth flat; %d warm-up dispatches per view, then %d rounds x 3 dispatches per setting, interleaved "
      "(median); every tile resident; errors against the dense CPU reference (bilinear level 0) at the same size\n",
      w, h, b.warmup, b.repeats);
  for (const BenchStore& s : b.stores) {
    const clipmap::Manifest& m = s.store.manifest();
    if (clipmap::planResidency(m, 0, 0, 0).slotCount > 2048)
      throw Error(s.store.path() + ": too large for the dense reference (level 0 must fit in memory); sweep a smaller "
                                   "store or a crop of it");
    const geo::Georef g = m.georef();
    render::RayCaster caster(s.store, base);
    const reference::HeightPyramid pyramid(s.store);
    const DenseBounds bounds(pyramid, 1);  // built once a store; each view rescales it
    std::vector<Row> rows;
    for (const View& v : sweepViews(s, a)) {
      render::RenderOptions vb = base;
      vb.heightScale = v.heightScale;
      std::vector<Setting> settings = makeSettings(vb, maxErrors, grid == "full");
      const geo::Camera cam = geo::makeCamera(g, v.pose, vb.fovDeg, w, h);
      const DenseReference ref = denseReference(bounds.withScale(v.heightScale), cam, 0);
      std::vector<render::RenderOptions> gpuSets;
      std::vector<size_t> gpuIndex;
      const size_t first = rows.size();
      for (size_t k = 0; k < settings.size(); ++k) {
        Row r;
        r.store = s.name;
        r.view = v.name;
        r.setting = settings[k].name;
        r.kind = settings[k].kind;
        if (settings[k].kind == "knob") r.maxError = settings[k].ro.maxErrorPx;
        r.isDefault = settings[k].kind == "knob" && settings[k].ro.maxErrorPx == defaults.maxErrorPx;
        render::Frame f;
        if (settings[k].cpu) {
          f = cpuFrame(pyramid, cam, castOptionsFor(settings[k].ro), r.ms);
        } else {
          caster.setOptions(settings[k].ro);
          f = caster.render(cam);
          gpuSets.push_back(settings[k].ro);
          gpuIndex.push_back(k);
        }
        countInto(f, r);
        r.err = compareWithReference(f, ref, cam);
        if (settings[k].cpu) r.err.imageMeanAbs = r.err.psnrDb = 0;  // the reference casts no colour
        rows.push_back(r);
      }
      const std::vector<Timings> t = timeInterleaved(caster, cam, gpuSets, 0, b.warmup, b.repeats);
      for (size_t k = 0; k < gpuIndex.size(); ++k) rows[first + gpuIndex[k]].ms = t[k].medianMs();
      std::printf("  %s %s: %zu settings\n", s.name.c_str(), v.name.c_str(), settings.size());
      std::fflush(stdout);
    }
    const std::vector<Row> mean = meanOverViews(rows);
    printStoreTable(s.name, mean);
    if (b.csvPath) {
      for (const Row& r : rows) b.csv << csvRow(r, w, h, ctx.renderer()) << "\n";
      for (const Row& r : mean) b.csv << csvRow(r, w, h, ctx.renderer()) << "\n";
    }
    if (plot) plotStore(*plot, s.name, mean, w, h, ctx.renderer());
  }
  b.finish();
  return 0;
}

}  // namespace

void setPlotWriter(PlotWriter writer) { gPlotWriter = writer; }

cli::CommandDecl benchSweepCommand() {
  return {
      "sweep",
      "the speed/accuracy trade: --max-error values, expert switches and baselines, timed and against a dense CPU "
      "reference; a table per store, a CSV, Pareto plots",
      "NAME=STORE",
      "stores by name (the name picks the camera set: etopo5, marble, srtm3, olinda, city); each must fit in memory",
      0,
      1 << 20,
      benchViewOptions(
          {{"--size", "WxH", "px", "320x180", "image size of the timing and of the error (the dense reference: keep small)"},
           {"--max-errors", "PX,...", "px", "0,0.25,0.5,1,2,4,8", "the knob's values"},
           {"--grid", "full|knob", "", "full", "knob: the --max-error values and the baselines only"},
           {"--flight", "F.csv", "", "", "views along this flight instead of the camera set"},
           {"--frames", "N", "", "4", "with --flight: poses evenly spread over it"},
           {"--height-scale", "X", "x", "1", "with --flight: vertical exaggeration"},
           {"--plot", "PREFIX", "", "",
            "Pareto plots PREFIX_NAME_time.png and PREFIX_NAME_fetches.png (terracast only)"},
           {"--from-csv", "FILE", "", "", "no sweep: the tables (and with --plot the plots) of a sweep's --csv FILE again"}},
          "20"),
      0,
      runBenchSweep,
      "Example: terracast bench sweep --size 320x180 --plot docs/img/sweep olinda=build/test-stores/olinda.tcs\n"
      "         terracast bench sweep --from-csv sweep_city.csv --plot docs/img/sweep   (a device run's CSV)"};
}

}  // namespace tc::bench
