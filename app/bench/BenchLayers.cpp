// `terracast bench layers NAME=STORE ...`: what each colour layer of a stack costs (issue 13).
// Per view, the colour-mapped frame (the baseline) and the textured frame with the store's
// layers drawn one more at a time, bottom first (the stack resolveLayers gives, every layer
// opaque, those above switched off), interleaved round by round; then each layer's memory: its
// texture array with every tile resident (as these frames draw it) and with the streaming
// defaults' active areas. Each layer keeps its own pyramid, clipmap and l_tex.
#include <cstdio>

#include "app/bench/BenchCommands.h"
#include "app/bench/BenchViewSet.h"
#include "app/cli/Args.h"
#include "app/render/EglContext.h"
#include "clipmap/Residency.h"

namespace tc::bench {

namespace {

constexpr double kMiB = 1048576.0;

int runBenchLayers(const cli::Args& a) {
  const std::vector<std::pair<int, int>> sizes = cli::parseSizes(a.get("--sizes").value_or("1920x1080"));
  BenchSetup b = setUpBench(a, 100, "store,view,width,height,layers_on,ms,ratio_to_colormap,renderer");
  render::EglContext ctx;
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::printf(
      "%d warm-up dispatches per view and size, then %d rounds x 3 dispatches per set, interleaved (median), paper "
      "LOD rule, all tiles resident, hillshaded\n\n",
      b.warmup, b.repeats);
  for (const BenchStore& s : b.stores) {
    const geo::Georef g = s.store.georef();
    render::RenderOptions base;
    base.mode = render::ViewMode::Textured;  // opens the stack; the sets switch layers below
    render::RayCaster caster(s.store, base);
    const std::vector<render::LayerChoice> stack = caster.colorLayers();
    std::printf("%s: %zu colour layers, bottom first\n\n", s.name.c_str(), stack.size());
    std::printf("| view | size | colour-mapped ms |");
    for (size_t k = 1; k <= stack.size(); ++k) std::printf(" %zu layer%s ms |", k, k > 1 ? "s" : "");
    for (size_t k = 1; k <= stack.size(); ++k) std::printf(" %zu |", k);
    std::printf("\n|---|---|---:|");
    for (size_t k = 0; k < 2 * stack.size(); ++k) std::printf("---:|");
    std::printf("\n");
    for (const View& v : s.views)
      for (const auto& [w, h] : sizes) {
        std::vector<render::RenderOptions> sets;
        render::RenderOptions cm = base;
        cm.mode = render::ViewMode::Colormap;
        cm.heightScale = v.heightScale;
        sets.push_back(cm);
        for (size_t on = 1; on <= stack.size(); ++on) {
          render::RenderOptions ro = base;
          ro.heightScale = v.heightScale;
          ro.layers = stack;
          for (size_t k = 0; k < stack.size(); ++k) ro.layers[k].visible = k < on;
          sets.push_back(ro);
        }
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, w, h);
        const std::vector<Timings> t = timeInterleaved(caster, cam, sets, 0, b.warmup, b.repeats);
        const double ms0 = t[0].medianMs();
        std::printf("| %s | %dx%d | %.3f |", v.name.c_str(), w, h, ms0);
        for (size_t k = 1; k < t.size(); ++k) std::printf(" %.3f |", t[k].medianMs());
        for (size_t k = 1; k < t.size(); ++k) std::printf(" %.2fx |", t[k].medianMs() / ms0);
        std::printf("\n");
        std::fflush(stdout);
        for (size_t k = 0; k < t.size(); ++k)
          if (b.csv)
            b.csv << s.name << "," << v.name << "," << w << "," << h << "," << k << "," << t[k].medianMs() << ","
                  << t[k].medianMs() / ms0 << ",\"" << ctx.renderer() << "\"\n";
      }
    std::printf("\n| layer | texels | tile | levels | GPU MiB (all resident) | GPU MiB (streamed, %d x %d active) |\n"
                "|---|---|---:|---:|---:|---:|\n",
                base.clip.activeTiles, base.clip.activeTiles);
    for (size_t k = 0; k < stack.size(); ++k) {
      const clipmap::Manifest& m = caster.colorStore(k)->manifest();
      const clipmap::ResidencyPlan p = clipmap::planResidency(m, base.clip.activeTiles, 0, 0);
      std::printf("| %s | %lld x %lld | %d | %d | %.1f | %.1f |\n", stack[k].name.c_str(), (long long)m.width,
                  (long long)m.height, m.tileW, m.levelCount(), double(caster.colorGpuBytes(k)) / kMiB,
                  double(uint64_t(p.slotCount) * m.tileBytes()) / kMiB);
    }
    std::printf("| (heights) | %lld x %lld | %d | %d | %.1f | |\n\n", (long long)s.store.manifest().width,
                (long long)s.store.manifest().height, s.store.manifest().tileW, s.store.manifest().levelCount(),
                double(caster.heightGpuBytes()) / kMiB);
    std::printf("\n");
  }
  std::printf(
      "N layers = the bottom N of the stack drawn, opaque (those above off, not read); ratios = that time / the "
      "colour-mapped time; gpu ms where the driver times compute, else wall\n");
  b.finish();
  return 0;
}

}  // namespace

cli::CommandDecl benchLayersCommand() {
  return {"layers",
          "what each colour layer of a stack costs per view: time with 1, 2, ... layers drawn, GPU memory per layer",
          "NAME=STORE",
          "stores by name (the name picks the camera set: etopo5, marble, srtm3, olinda)",
          1,
          1 << 20,
          benchViewOptions({{"--sizes", "WxH,...", "px", "1920x1080", "image sizes, each view at each"}}, "100"),
          0,
          runBenchLayers,
          "Example: terracast bench layers etopo5=stores/etopo5.tcs (a store with several colour layers: build "
          "--color IMG --color-name NAME -o STORE adds one)"};
}

}  // namespace tc::bench
