// tc-bench: renders real stores from a fixed camera set at a given size with each LOD rule and
// prints ms per frame (GL timer queries where the driver has them; wall clock around
// dispatch + glFinish always), steps and texel fetches per ray. Exact mode (level 0 everywhere)
// is the baseline each LOD rule is compared with, in the same invocation.
//
//   tc-bench [--size 1920x1080] [--repeats N] [--warmup N] [--csv out.csv] NAME=STORE ...
//   tc-bench build synthetic:... -o STORE        (the builder, for machines without GDAL)
//   tc-bench flight STORE --flight F ...         (= terracast bench)
//   tc-bench shading NAME=STORE ...              (plain / colour-mapped / textured / split, issue 4)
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
#include "app/cli/Commands.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/SyntheticGlobal.h"
#include "layers/SyntheticSource.h"
#include "app/render/EglContext.h"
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
  std::vector<std::pair<int, int>> sizes;
  {
    std::stringstream ss(a.get("--sizes").value_or("1024x768,1280x1024,1920x1080"));
    for (std::string item; std::getline(ss, item, ',');) sizes.push_back(cli::parseSize(item));
  }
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
    const auto eq = spec.find('=');
    if (eq == std::string::npos) throw Error("tc-bench: '" + spec + "' is not NAME=STORE");
    const std::string name = spec.substr(0, eq);
    const clipmap::Store store = clipmap::Store::open(spec.substr(eq + 1));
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

int main(int argc, char** argv) {
  try {
    if (argc > 1 && std::string(argv[1]) == "shading") return benchShading({argv + 2, argv + argc});
    if (argc > 1 && std::string(argv[1]) == "build") return buildSynthetic({argv + 2, argv + argc});
    if (argc > 1 && std::string(argv[1]) == "flight") return cli::runBench({argv + 2, argv + argc});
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
      const auto eq = spec.find('=');
      if (eq == std::string::npos) throw Error("tc-bench: '" + spec + "' is not NAME=STORE");
      const std::string name = spec.substr(0, eq);
      const clipmap::Store store = clipmap::Store::open(spec.substr(eq + 1));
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
