// tc-bench: renders real stores from a fixed camera set at a given size with each LOD rule and
// prints ms per frame (GL timer queries where the driver has them; wall clock around
// dispatch + glFinish always), steps and texel fetches per ray. Exact mode (level 0 everywhere)
// is the baseline each LOD rule is compared with, in the same invocation.
//
//   tc-bench [--size 1920x1080] [--repeats N] [--warmup N] [--csv out.csv] NAME=STORE ...
//   tc-bench build synthetic:... -o STORE        (the builder, for machines without GDAL)
//   tc-bench flight STORE --flight F ...         (= terracast bench)
//   tc-bench shading NAME=STORE ...              (plain / colour-mapped / textured / split, issue 4)
//   tc-bench refine NAME=STORE ...               (none / linear / bicubic: cost and quality, issue 5)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/Args.h"
#include "app/cli/CommandLine.h"
#include "app/cli/Commands.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/SyntheticGlobal.h"
#include "layers/SyntheticSource.h"
#include "app/reference/CpuRayCaster.h"
#include "app/render/EglContext.h"
#include "layers/Colormap.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"

using namespace tc;

namespace {

struct View {
  std::string name;
  geo::CameraPose pose;
  double heightScale;
};

/// The fixed camera set, by store name (the names scripts/bench.sh uses).
std::vector<View> viewsFor(const std::string& store) {
  if (store == "etopo5" || store == "marble")
    return {{"down-india", {20, 80, 3500000, 0, -90, 0}, 1},
            {"oblique-himalaya", {18, 86, 900000, 0, -22, 0}, 20},
            {"low-alps", {44.5, 7.0, 60000, 45, -12, 0}, 20},
            {"grazing-andes", {-22, -75, 9000, 80, -2, 0}, 5}};
  if (store == "srtm3")
    return {{"down", {57.5, 11.5, 90000, 0, -90, 0}, 1},
            {"oblique-gothenburg", {57.55, 11.70, 6000, 30, -30, 0}, 3},
            {"low-coast", {57.72, 11.80, 400, 90, -8, 0}, 3},
            {"grazing", {57.3, 11.9, 200, 0, -1, 0}, 3}};
  if (store == "olinda")
    return {{"down", {-7.995, -34.871, 14000, 0, -90, 0}, 1},
            {"oblique", {-8.07, -34.87, 2500, 0, -35, 0}, 5},
            {"low", {-8.02, -34.90, 300, 45, -10, 0}, 5},
            {"grazing", {-8.03, -34.92, 120, 20, -2, 0}, 5}};
  throw Error("tc-bench: no camera set for store name '" + store + "' (etopo5, marble, srtm3, olinda)");
}

/// "NAME=STORE" -> (NAME, STORE).
std::pair<std::string, std::string> splitSpec(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos) throw Error("tc-bench: '" + spec + "' is not NAME=STORE");
  return {spec.substr(0, eq), spec.substr(eq + 1)};
}

/// --sizes WxH,WxH,... (default the paper's three resolutions).
std::vector<std::pair<int, int>> sizesFrom(const cli::Args& a) {
  std::vector<std::pair<int, int>> sizes;
  std::stringstream ss(a.get("--sizes").value_or("1024x768,1280x1024,1920x1080"));
  for (std::string item; std::getline(ss, item, ',');) sizes.push_back(cli::parseSize(item));
  return sizes;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

/// `tc-bench build SYNTHETIC_SPEC -o STORE`: the builder without GDAL (the GPU device has none).
int buildSynthetic(const std::vector<std::string>& argv) {
  const cli::Args a = cli::parseArgs(argv, {"-o", "--tile-size"}, {"--force"});
  if (a.positional.size() != 1 || !a.get("-o") || !layers::isSyntheticSpec(a.positional[0]))
    throw Error("usage: tc-bench build synthetic:... -o STORE [--tile-size N] [--force]");
  auto src = a.positional[0].rfind("synthetic:global:", 0) == 0 ? clipmap::openSyntheticGlobal(a.positional[0])
                                                                : layers::openSyntheticSource(a.positional[0]);
  clipmap::BuildOptions bo;
  bo.tileSize = a.integer("--tile-size", 512);
  bo.force = a.has("--force");
  const auto t0 = std::chrono::steady_clock::now();
  int64_t last = -1;
  bo.progress = [&](int64_t done, int64_t total) {
    const int64_t pct = 100 * done / total;
    if (pct / 10 != last / 10)
      std::fprintf(stderr, "  %lld%% %.0f s\n", (long long)pct,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    last = pct;
  };
  const clipmap::BuildStats st = clipmap::buildStore(*src, *a.get("-o"), bo);
  std::printf("%s (SYNTHETIC): %lld x %lld, %d levels, %lld tiles, %.1f GiB, %.1f s\n", a.get("-o")->c_str(),
              (long long)src->width(), (long long)src->height(), st.levels, (long long)st.tiles,
              double(st.bytes) / 1073741824.0,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

/// `tc-bench shading NAME=STORE ... [--sizes ...]`: the cost of what a hit pixel shows (issue 4):
/// plain (colour map, no hillshade), colour-mapped (hillshaded), textured (the store's first colour
/// layer, trilinear, hillshaded) and split, interleaved round by round, at each size; the baseline
/// is the colour-mapped row of the same view and size.
int benchShading(const std::vector<std::string>& argv) {
  const cli::Args a = cli::parseArgs(argv, {"--sizes", "--repeats", "--csv", "--warmup"}, {});
  if (a.positional.empty())
    throw Error(
        "usage: tc-bench shading [--sizes 1024x768,1280x1024,1920x1080] [--repeats N] [--csv F] NAME=STORE ...");
  const std::vector<std::pair<int, int>> sizes = sizesFrom(a);
  const int repeats = a.integer("--repeats", 5), warmup = a.integer("--warmup", 100);
  render::EglContext ctx;
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::printf(
      "%d warm-up dispatches per view and size, then %d rounds x 3 dispatches per mode, interleaved (median), paper "
      "LOD rule, all tiles resident\n\n",
      warmup, repeats);
  std::printf(
      "| store | view | size | plain ms | colour-mapped ms | textured ms | split ms | plain | textured | split |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
  std::ofstream csv;
  if (auto c = a.get("--csv")) {
    csv.open(*c);
    csv << "store,view,width,height,plain_ms,colormap_ms,textured_ms,split_ms,renderer\n";
  }
  struct Mode {
    render::ViewMode mode;
    bool shade;
  };
  const Mode modes[] = {{render::ViewMode::Colormap, false},
                        {render::ViewMode::Colormap, true},
                        {render::ViewMode::Textured, true},
                        {render::ViewMode::Split, true}};
  for (const std::string& spec : a.positional) {
    const auto [name, path] = splitSpec(spec);
    const clipmap::Store store = clipmap::Store::open(path);
    const geo::Georef g = store.manifest().georef();
    render::RenderOptions base;
    base.mode = render::ViewMode::Textured;  // loads the colour layer; the modes switch below
    render::RayCaster caster(store, base);
    for (const View& v : viewsFor(name))
      for (const auto& [w, h] : sizes) {
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, w, h);
        auto optionsFor = [&](const Mode& m) {
          render::RenderOptions ro = base;
          ro.mode = m.mode;
          ro.shade = m.shade;
          ro.heightScale = v.heightScale;
          return ro;
        };
        caster.setOptions(optionsFor(modes[1]));
        caster.timeDispatches(cam, warmup);
        std::vector<std::vector<double>> ms(4);
        for (int r = 0; r < repeats; ++r)
          for (size_t k = 0; k < 4; ++k) {
            caster.setOptions(optionsFor(modes[k]));
            for (const auto& [gm, wm] : caster.timeDispatches(cam, 3)) ms[k].push_back(gm > 0.05 * wm ? gm : wm);
          }
        double med[4];
        for (size_t k = 0; k < 4; ++k) med[k] = median(ms[k]);
        std::printf("| %s | %s | %dx%d | %.3f | %.3f | %.3f | %.3f | %.2fx | %.2fx | %.2fx |\n", name.c_str(),
                    v.name.c_str(), w, h, med[0], med[1], med[2], med[3], med[0] / med[1], med[2] / med[1],
                    med[3] / med[1]);
        std::fflush(stdout);
        if (csv)
          csv << name << "," << v.name << "," << w << "," << h << "," << med[0] << "," << med[1] << "," << med[2] << ","
              << med[3] << ",\"" << ctx.renderer() << "\"\n";
      }
  }
  std::printf(
      "\nratios = this mode's time / the colour-mapped time (> 1: slower); gpu ms where the driver times compute, else "
      "wall\n");
  return 0;
}

/// Camera sets by grid position (fractions of the grid), for stores without fixed geography
/// (the SYNTHETIC city).
std::vector<View> gridViews(const std::string& store, const geo::Georef& g) {
  if (store != "city") return viewsFor(store);
  auto at = [&](double fx, double fy, double alt, double heading, double pitch) {
    const geo::LatLon ll = g.gridToGeo({fx * double(g.width()), fy * double(g.height())});
    return geo::CameraPose{ll.latDeg, ll.lonDeg, alt, heading, pitch, 0};
  };
  return {{"street", at(0.5, 0.55, 80, 30, -12), 1},
          {"roofs", at(0.4, 0.4, 160, 120, -35), 1},
          {"down", at(0.5, 0.5, 400, 0, -90), 1}};
}

/// `tc-bench refine NAME=STORE ... [--sizes ...]`: surface refinement (issue 5). Timing: none,
/// linear and bicubic interleaved round by round per view and size (median GPU time, the loss
/// against none). Quality (exact LOD, device-independent): each method's hits against a dense
/// reference, the ray's exact crossing of the bilinear interpolant of the level-0 samples found
/// by fine marching and bisection on the CPU: hit-mask disagreement, depth error in level-0
/// cells (median, p95), and the image error of the hillshaded colour against the same shading of
/// the reference surface (mean absolute 8-bit difference).
int benchRefine(const std::vector<std::string>& argv) {
  const cli::Args a = cli::parseArgs(argv, {"--sizes", "--repeats", "--warmup", "--csv", "--quality-size"}, {});
  if (a.positional.empty()) throw Error("usage: tc-bench refine [--sizes ...] [--quality-size WxH] NAME=STORE ...");
  const std::vector<std::pair<int, int>> sizes = sizesFrom(a);
  const auto [qw, qh] = cli::parseSize(a.get("--quality-size").value_or("160x120"));
  const int repeats = a.integer("--repeats", 5), warmup = a.integer("--warmup", 100);
  render::EglContext ctx;
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  const render::RefineMode modes[] = {render::RefineMode::None, render::RefineMode::Linear,
                                      render::RefineMode::Bicubic};
  std::ofstream csv;
  if (auto c = a.get("--csv")) {
    csv.open(*c);
    csv << "store,view,width,height,none_ms,linear_ms,bicubic_ms,renderer\n";
  }
  std::vector<std::string> quality;
  std::printf("\n| store | view | size | none ms | linear ms | bicubic ms | linear loss | bicubic loss |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|\n");
  for (const std::string& spec : a.positional) {
    const auto [name, path] = splitSpec(spec);
    const clipmap::Store store = clipmap::Store::open(path);
    const clipmap::Manifest& m = store.manifest();
    const geo::Georef g = m.georef();
    const bool allResident = clipmap::planResidency(m, 0, 0, 0).slotCount <= 2048;
    render::RenderOptions base;
    if (!allResident) base.activeTiles = 5;  // a City-2-size store: an active area around the view
    render::RayCaster caster(store, base);
    for (const View& v : gridViews(name, g)) {
      auto optionsFor = [&](render::RefineMode rm, render::LodMode lod) {
        render::RenderOptions ro = base;
        ro.refine = rm;
        ro.lod = lod;
        ro.heightScale = v.heightScale;
        return ro;
      };
      for (const auto& [w, h] : sizes) {
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, w, h);
        caster.setOptions(optionsFor(render::RefineMode::None, render::LodMode::Paper));
        caster.timeDispatches(cam, warmup);
        std::vector<std::vector<double>> ms(3);
        for (int r = 0; r < repeats; ++r)
          for (size_t k = 0; k < 3; ++k) {
            caster.setOptions(optionsFor(modes[k], render::LodMode::Paper));
            for (const auto& [gm, wm] : caster.timeDispatches(cam, 3)) ms[k].push_back(gm > 0.05 * wm ? gm : wm);
          }
        const double none = median(ms[0]), lin = median(ms[1]), bic = median(ms[2]);
        std::printf("| %s | %s | %dx%d | %.3f | %.3f | %.3f | %+.1f%% | %+.1f%% |\n", name.c_str(), v.name.c_str(), w,
                    h, none, lin, bic, 100.0 * (none / lin - 1.0), 100.0 * (none / bic - 1.0));
        std::fflush(stdout);
        if (csv)
          csv << name << "," << v.name << "," << w << "," << h << "," << none << "," << lin << "," << bic << ",\""
              << ctx.renderer() << "\"\n";
      }
      // Quality at exact LOD against the dense reference.
      const geo::Camera cam = geo::makeCamera(g, v.pose, 50, qw, qh);
      const reference::HeightPyramid* pyr = nullptr;
      std::unique_ptr<reference::HeightPyramid> own;
      if (allResident) {
        own = std::make_unique<reference::HeightPyramid>(store);
        pyr = own.get();
      }
      if (!pyr) continue;  // the dense reference needs level 0 in memory
      // Close-ups only: where a pixel covers several cells (the "down" views) every method
      // samples noise and the comparison measures aliasing, not the surface.
      if (v.name.find("down") != std::string::npos) continue;
      const double S = v.heightScale;
      auto H0 = [&](int64_t c, int64_t r) {
        const float x = pyr->at(0, std::clamp<int64_t>(c, 0, m.width - 1), std::clamp<int64_t>(r, 0, m.height - 1));
        return std::isnan(x) ? double(m.hMinM) * S : double(x) * S;
      };
      auto bil = [&](double x, double y, glm::dvec2* grad) {
        const double u = x - 0.5, w2 = y - 0.5, fu = std::floor(u), fv = std::floor(w2);
        const int64_t i = int64_t(fu), j = int64_t(fv);
        const double ax = u - fu, ay = w2 - fv;
        const double h00 = H0(i, j), h10 = H0(i + 1, j), h01 = H0(i, j + 1), h11 = H0(i + 1, j + 1);
        if (grad) *grad = {(1 - ay) * (h10 - h00) + ay * (h11 - h01), (1 - ax) * (h01 - h00) + ax * (h11 - h10)};
        return (1 - ay) * ((1 - ax) * h00 + ax * h10) + ay * ((1 - ax) * h01 + ax * h11);
      };
      const layers::Colormap cmap = layers::resolveColormap("default", m.hMaxM);
      const double az = 315 * 3.14159265358979 / 180, el = 40 * 3.14159265358979 / 180;
      const glm::dvec3 sun{std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el)};
      std::vector<double> tRef(size_t(qw) * size_t(qh), -1);
      std::vector<std::array<int, 3>> cRef(tRef.size());
      for (int py = 0; py < qh; ++py)
        for (int px = 0; px < qw; ++px) {
          const glm::dvec3 o = cam.posGrid, d = cam.localToGridDir(cam.rayLocal(px + 0.5, py + 0.5));
          // March in 1/16 cell steps from where the ray enters the data's box.
          const double hxy = std::hypot(d.x, d.y), zRange = (m.hMaxM - m.hMinM) * S + 1;
          double dt = hxy > 0 ? 0.0625 / hxy : 1e300;
          if (d.z != 0) dt = std::min(dt, 0.002 * zRange / std::abs(d.z));
          // Within the data's box [0, W] x [0, H] x [H_min, H_max] (slabs).
          double t = 0, tEnd = 1e300;
          const double lo3[3] = {0, 0, m.hMinM * S - 1}, hi3[3] = {double(m.width), double(m.height), m.hMaxM * S};
          for (int k = 0; k < 3; ++k) {
            if (d[k] == 0) {
              if (o[k] < lo3[k] || o[k] > hi3[k]) tEnd = -1;
              continue;
            }
            const double ta = (lo3[k] - o[k]) / d[k], tb = (hi3[k] - o[k]) / d[k];
            t = std::max(t, std::min(ta, tb));
            tEnd = std::min(tEnd, std::max(ta, tb));
          }
          double tPrev = t;
          bool found = false;
          for (int k = 0; k < 4000000 && !found && t <= tEnd; ++k, t += dt) {
            const glm::dvec3 p = o + t * d;
            if (p.z <= bil(p.x, p.y, nullptr)) {
              double lo = tPrev, hi = t;
              for (int b = 0; b < 50; ++b) {
                const double mid = 0.5 * (lo + hi);
                const glm::dvec3 q = o + mid * d;
                (q.z <= bil(q.x, q.y, nullptr) ? hi : lo) = mid;
              }
              t = hi;
              found = true;
              break;
            }
            tPrev = t;
          }
          if (!found) continue;
          const size_t i = size_t(py * qw + px);
          tRef[i] = t;
          const glm::dvec3 p = o + t * d;
          glm::dvec2 gr;
          const double hz = bil(p.x, p.y, &gr);
          const glm::dvec3 n = glm::normalize(glm::dvec3(-gr.x / cam.metresPerColumn, gr.y / cam.metresPerRow, 1.0));
          const layers::Rgb alb = cmap.linearAt(hz / S);
          const double lam = std::max(glm::dot(n, sun), 0.0), shade = 0.3 + 0.7 * lam;
          for (int c = 0; c < 3; ++c)
            cRef[i][size_t(c)] = int(std::lround(layers::linearToSrgb(float(alb[size_t(c)] * shade)) * 255));
        }
      for (const render::RefineMode rm : modes) {
        caster.setOptions(optionsFor(rm, render::LodMode::Exact));
        const render::Frame f = caster.render(cam);
        std::vector<double> err;
        double imgErr = 0;
        int mismatch = 0, both = 0;
        for (size_t i = 0; i < tRef.size(); ++i) {
          const bool gh = !std::isnan(f.hit[4 * i]), rh = tRef[i] >= 0;
          mismatch += gh != rh;
          if (!gh || !rh) continue;
          ++both;
          const glm::dvec3 d =
              cam.localToGridDir(cam.rayLocal(double(i % size_t(qw)) + 0.5, double(i / size_t(qw)) + 0.5));
          err.push_back(std::abs(double(f.hit[4 * i + 3]) - tRef[i]) * std::hypot(d.x, d.y));
          for (int c = 0; c < 3; ++c) imgErr += std::abs(int(f.rgba[4 * i + size_t(c)]) - cRef[i][size_t(c)]);
        }
        std::sort(err.begin(), err.end());
        char line[320];
        std::snprintf(line, sizeof line, "| %s | %s | %s | %.2f%% | %.3f | %.3f | %.1f |", name.c_str(), v.name.c_str(),
                      render::toString(rm), 100.0 * mismatch / double(tRef.size()),
                      err.empty() ? 0.0 : err[err.size() / 2], err.empty() ? 0.0 : err[err.size() * 95 / 100],
                      both ? imgErr / (3.0 * both) : 0.0);
        quality.push_back(line);
      }
    }
  }
  std::printf("\nloss = frame rate lost against none (paper's table 3: linear -20 %%, bicubic -69 %%)\n");
  std::printf("\nquality at exact LOD, %dx%d, against the dense reference (the bilinear interpolant of level 0):\n\n",
              qw, qh);
  std::printf(
      "| store | view | refine | hit-mask disagreement | depth error p50 (cells) | p95 | image error (8-bit, mean abs) "
      "|\n");
  std::printf("|---|---|---|---:|---:|---:|---:|\n");
  for (const std::string& l : quality) std::printf("%s\n", l.c_str());
  return 0;
}

int main(int argc, char** argv) {
  try {
    if (argc > 1 && std::string(argv[1]) == "refine") return benchRefine({argv + 2, argv + argc});
    if (argc > 1 && std::string(argv[1]) == "shading") return benchShading({argv + 2, argv + argc});
    if (argc > 1 && std::string(argv[1]) == "build") return buildSynthetic({argv + 2, argv + argc});
    if (argc > 1 && std::string(argv[1]) == "flight") {
      // The same command line as `terracast bench`.
      std::vector<char*> args(argv, argv + argc);
      static char bench[] = "bench";
      args[1] = bench;
      return cli::runCommandLine(int(args.size()), args.data());
    }
    const cli::Args a = cli::parseArgs({argv + 1, argv + argc}, {"--size", "--repeats", "--csv", "--warmup"}, {});
    const auto [w, h] = cli::parseSize(a.get("--size").value_or("1920x1080"));
    const int repeats = a.integer("--repeats", 5);
    const int warmup = a.integer("--warmup", 200);
    if (a.positional.empty()) throw Error("usage: tc-bench [--size WxH] [--repeats N] [--csv F] NAME=STORE ...");
    render::EglContext ctx;
    std::printf("device: %s | %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str(), ctx.platform().c_str());
    std::printf(
        "size %dx%d, %d warm-up dispatches per view, then %d rounds x 3 dispatches per rule, interleaved (median); all "
        "tiles resident\n\n",
        w, h, warmup, repeats);
    std::printf(
        "| store | view | lod | gpu ms | wall ms | vs exact | steps/ray | p99 steps | fetches/ray | hit %% | mean "
        "level |\n");
    std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    std::ofstream csv;
    if (auto c = a.get("--csv")) {
      csv.open(*c);
      csv << "store,view,lod,width,height,gpu_ms,wall_ms,ratio_vs_exact,steps_per_ray,p99_steps,fetches_per_ray,hit_"
             "fraction,mean_level,renderer\n";
    }
    for (const std::string& spec : a.positional) {
      const auto [name, path] = splitSpec(spec);
      const clipmap::Store store = clipmap::Store::open(path);
      const geo::Georef g = store.manifest().georef();
      render::RayCaster caster(store, {});
      for (const View& v : viewsFor(name)) {
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, w, h);
        const render::LodMode lods[] = {render::LodMode::Exact, render::LodMode::Paper, render::LodMode::Pixel};
        auto optionsFor = [&](render::LodMode lod) {
          render::RenderOptions ro;
          ro.lod = lod;
          ro.heightScale = v.heightScale;
          return ro;
        };
        // Counts from one read-back frame per rule.
        std::map<render::LodMode, render::Frame> frames;
        for (render::LodMode lod : lods) {
          caster.setOptions(optionsFor(lod));
          frames[lod] = caster.render(cam);
        }
        // Timing: warm the GPU up (clocks ramp from idle), then interleave the rules round by
        // round so clock drift hits all of them alike; median per rule.
        caster.setOptions(optionsFor(render::LodMode::Exact));
        caster.timeDispatches(cam, warmup);
        std::map<render::LodMode, std::vector<double>> gpu, wall;
        for (int r = 0; r < repeats; ++r)
          for (render::LodMode lod : lods) {
            caster.setOptions(optionsFor(lod));
            for (const auto& [gm, wm] : caster.timeDispatches(cam, 3)) {
              gpu[lod].push_back(gm);
              wall[lod].push_back(wm);
            }
          }
        // The GPU clock where the driver times compute work (llvmpipe's reads ~0), else wall.
        const bool useGpu = median(gpu[render::LodMode::Exact]) > 0.05 * median(wall[render::LodMode::Exact]);
        const double exactMs = useGpu ? median(gpu[render::LodMode::Exact]) : median(wall[render::LodMode::Exact]);
        for (render::LodMode lod : lods) {
          const render::Frame& f = frames[lod];
          const size_t n = size_t(w) * size_t(h);
          std::vector<float> steps(n);
          double sumSteps = 0, fetches = 0, hits = 0, levels = 0;
          for (size_t i = 0; i < n; ++i) {
            steps[i] = f.info[4 * i + 1];
            sumSteps += steps[i];
            const bool hit = f.info[4 * i + 2] > 0.5f;
            // Per step one height texel; per box hit one tile-map texel; 5 height texels to
            // shade a hit (centre and four neighbours).
            fetches += double(steps[i]) + double(f.info[4 * i + 3]) + (hit ? 5 : 0);
            hits += hit ? 1 : 0;
            levels += hit ? double(f.info[4 * i]) : 0;
          }
          std::nth_element(steps.begin(), steps.begin() + long(n * 99 / 100), steps.end());
          const double gm = median(gpu[lod]), wm = median(wall[lod]);
          const double ratio = exactMs / (useGpu ? gm : wm);
          std::printf("| %s | %s | %s | %.3f | %.2f | %.2fx | %.2f | %.0f | %.2f | %.1f | %.2f |\n", name.c_str(),
                      v.name.c_str(), render::toString(lod), gm, wm, ratio, sumSteps / double(n),
                      double(steps[n * 99 / 100]), fetches / double(n), 100.0 * hits / double(n),
                      hits > 0 ? levels / hits : 0.0);
          std::fflush(stdout);
          if (csv)
            csv << name << "," << v.name << "," << render::toString(lod) << "," << w << "," << h << "," << gm << ","
                << wm << "," << ratio << "," << sumSteps / double(n) << "," << steps[n * 99 / 100] << ","
                << fetches / double(n) << "," << hits / double(n) << "," << (hits > 0 ? levels / hits : 0.0) << ",\""
                << ctx.renderer() << "\"\n";
        }
      }
    }
    std::printf(
        "\nvs exact = exact-mode time / this row's time (gpu ms where the driver measures compute, else wall ms)\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tc-bench: %s\n", e.what());
    return 1;
  }
}
