// `terracast bench shading NAME=STORE ...`: the cost of what a hit pixel shows (issue 4): plain
// (colour map, no hillshade), colour-mapped (hillshaded), textured (the store's colour
// layers, trilinear, hillshaded) and split, interleaved round by round, at each size; the baseline
// is the colour-mapped row of the same view and size.
#include <cstdio>

#include "app/bench/BenchCommands.h"
#include "app/bench/BenchViewSet.h"
#include "app/cli/Args.h"
#include "app/render/EglContext.h"

namespace tc::bench {

namespace {

struct Mode {
  render::ViewMode mode;
  bool shade;
};
constexpr Mode kModes[] = {{render::ViewMode::Colormap, false},
                           {render::ViewMode::Colormap, true},
                           {render::ViewMode::Textured, true},
                           {render::ViewMode::Split, true}};
constexpr size_t kBaseline = 1;  // colour-mapped

void printHeader(int warmup, int repeats) {
  std::printf(
      "%d warm-up dispatches per view and size, then %d rounds x 3 dispatches per mode, interleaved (median), paper "
      "LOD rule, all tiles resident\n\n",
      warmup, repeats);
  std::printf(
      "| store | view | size | plain ms | colour-mapped ms | textured ms | split ms | plain | textured | split |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
}

int runBenchShading(const cli::Args& a) {
  const std::vector<std::pair<int, int>> sizes = cli::parseSizes(a.get("--sizes").value_or(cli::kPaperSizes));
  BenchSetup b = setUpBench(a, 100, "store,view,width,height,plain_ms,colormap_ms,textured_ms,split_ms,renderer");
  render::EglContext ctx;
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  printHeader(b.warmup, b.repeats);
  for (const BenchStore& s : b.stores) {
    const geo::Georef g = s.store.georef();
    render::RenderOptions base;
    base.earth = render::EarthModel::Flat;  // the flat frame, as its recorded numbers
    base.mode = render::ViewMode::Textured;  // loads the colour layer; the modes switch below
    render::RayCaster caster(s.store, base);
    for (const View& v : s.views)
      for (const auto& [w, h] : sizes) {
        std::vector<render::RenderOptions> sets;
        for (const Mode& m : kModes) {
          render::RenderOptions ro = base;
          ro.mode = m.mode;
          ro.shade = m.shade;
          ro.heightScale = v.heightScale;
          sets.push_back(ro);
        }
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, w, h);
        const std::vector<Timings> t = timeInterleaved(caster, cam, sets, kBaseline, b.warmup, b.repeats);
        double med[4];
        for (size_t k = 0; k < 4; ++k) med[k] = t[k].medianMs();
        std::printf("| %s | %s | %dx%d | %.3f | %.3f | %.3f | %.3f | %.2fx | %.2fx | %.2fx |\n", s.name.c_str(),
                    v.name.c_str(), w, h, med[0], med[1], med[2], med[3], med[0] / med[1], med[2] / med[1],
                    med[3] / med[1]);
        std::fflush(stdout);
        if (b.csv)
          b.csv << s.name << "," << v.name << "," << w << "," << h << "," << med[0] << "," << med[1] << "," << med[2]
                << "," << med[3] << ",\"" << ctx.renderer() << "\"\n";
      }
  }
  std::printf(
      "\nratios = this mode's time / the colour-mapped time (> 1: slower); gpu ms where the driver times compute, else "
      "wall\n");
  b.finish();
  return 0;
}

}  // namespace

cli::CommandDecl benchShadingCommand() {
  return {"shading",
          "what a hit pixel shows per view: plain, colour-mapped, textured, split (the store's colour layers)",
          "NAME=STORE",
          "stores by name (the name picks the camera set: etopo5, marble, srtm3, olinda)",
          1,
          1 << 20,
          benchViewOptions({{"--sizes", "WxH,...", "px", cli::kPaperSizes, "image sizes, each view at each"}}, "100"),
          0,
          runBenchShading,
          "Example: terracast bench shading --sizes 1920x1080 marble=stores/marble.tcs olinda=stores/olinda.tcs"};
}

}  // namespace tc::bench
