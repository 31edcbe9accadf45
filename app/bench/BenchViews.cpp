// `terracast bench views NAME=STORE ...`: renders real stores from their camera sets at one size
// with each LOD rule and prints ms per frame (GL timer queries where the driver has them; wall
// clock around dispatch + glFinish always), steps and texel fetches per ray. Exact mode (level 0
// everywhere) is the baseline each rule is compared with, in the same invocation.
#include <algorithm>
#include <cstdio>

#include "app/bench/BenchCommands.h"
#include "app/bench/BenchViewSet.h"
#include "app/cli/Args.h"
#include "app/render/EglContext.h"
#include "geo/Error.h"

namespace tc::bench {

namespace {

constexpr render::LodMode kLods[] = {render::LodMode::Exact, render::LodMode::Paper, render::LodMode::Pixel};

/// One view: counts from one read-back frame per rule (and earth model), then the interleaved
/// timing; a row per rule and model. Globe rows also say the flat row's time over theirs.
void benchView(render::RayCaster& caster, const std::string& storeName, const View& v, const geo::Camera& cam,
               const std::vector<render::EarthModel>& earths, int warmup, int repeats, const std::string& renderer,
               std::ostream& csv) {
  std::vector<render::RenderOptions> sets;
  for (render::EarthModel earth : earths)
    for (render::LodMode lod : kLods) {
      render::RenderOptions ro;
      ro.lod = lod;
      ro.refine = render::RefineMode::None;  // the traversal alone, as the paper's table 2
      ro.heightScale = v.heightScale;
      ro.earth = earth;
      sets.push_back(ro);
    }
  std::vector<RayCounts> counts;
  std::vector<const char*> models;  // what each set's frame is cast with: flat, curved, globe
  for (const render::RenderOptions& ro : sets) {
    caster.setOptions(ro);
    counts.push_back(countRays(caster.render(cam)));
    models.push_back(render::toString(caster.frameModel(cam)));
  }
  const std::vector<Timings> t = timeInterleaved(caster, cam, sets, 0, warmup, repeats);
  // The GPU clock where the driver times compute work (llvmpipe's reads ~0), else wall.
  const bool useGpu = median(t[0].gpuMs) > 0.05 * median(t[0].wallMs);
  auto ms = [&](size_t k) { return useGpu ? median(t[k].gpuMs) : median(t[k].wallMs); };
  const size_t perEarth = std::size(kLods);
  for (size_t k = 0; k < sets.size(); ++k) {
    const RayCounts& c = counts[k];
    const size_t e = k / perEarth;
    const double gm = median(t[k].gpuMs), wm = median(t[k].wallMs), ratio = ms(e * perEarth) / ms(k);
    // The same rule in the flat frame (the first model of the set), over this row.
    const double vsFlat = ms(k % perEarth) / ms(k);
    const char* lod = render::toString(kLods[k % perEarth]);
    const char* earth = models[k];
    std::printf("| %s | %s | %s | %s | %.3f | %.2f | %.2fx | %.2fx | %.2f | %.0f | %.2f | %.1f | %.2f |\n",
                storeName.c_str(), v.name.c_str(), earth, lod, gm, wm, ratio, vsFlat, c.stepsPerRay, c.p99Steps,
                c.fetchesPerRay, 100.0 * c.hitFraction, c.meanLevel);
    std::fflush(stdout);
    if (csv)
      csv << storeName << "," << v.name << "," << earth << "," << lod << "," << cam.width << "," << cam.height << ","
          << gm << "," << wm << "," << ratio << "," << vsFlat << "," << c.stepsPerRay << "," << c.p99Steps << ","
          << c.fetchesPerRay << "," << c.hitFraction << "," << c.meanLevel << ",\"" << renderer << "\"\n";
  }
}

int runBenchViews(const cli::Args& a) {
  const auto [w, h] = cli::parseSize(a.get("--size").value_or("1920x1080"));
  BenchSetup b = setUpBench(a, 200,
                            "store,view,earth,lod,width,height,gpu_ms,wall_ms,ratio_vs_exact,ratio_vs_flat,"
                            "steps_per_ray,p99_steps,fetches_per_ray,hit_fraction,mean_level,renderer");
  const std::string earthArg = a.get("--earth").value_or("flat");
  if (earthArg != "flat" && earthArg != "globe" && earthArg != "both")
    throw Error("--earth: '" + earthArg + "' is not flat, globe or both");
  render::EglContext ctx;
  std::printf("device: %s | %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str(), ctx.platform().c_str());
  std::printf(
      "size %dx%d, %d warm-up dispatches per view, then %d rounds x 3 dispatches per rule, interleaved (median); all "
      "tiles resident\n\n",
      w, h, b.warmup, b.repeats);
  std::printf(
      "| store | view | earth | lod | gpu ms | wall ms | vs exact | vs flat | steps/ray | p99 steps | fetches/ray | "
      "hit %% | mean level |\n");
  std::printf("|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const BenchStore& s : b.stores) {
    const geo::Georef g = s.store.georef();
    // globe: the globe on a geographic store, the curved frame on a projected one.
    std::vector<render::EarthModel> earths;
    if (earthArg != "globe") earths.push_back(render::EarthModel::Flat);
    if (earthArg != "flat") earths.push_back(render::EarthModel::Globe);
    render::RayCaster caster(s.store, {});
    for (const View& v : s.views)
      benchView(caster, s.name, v, geo::makeCamera(g, v.pose, 50, w, h), earths, b.warmup, b.repeats, ctx.renderer(),
                b.csv);
  }
  std::printf(
      "\nvs exact = exact-mode time / this row's time (gpu ms where the driver measures compute, else wall ms); vs flat "
      "= the same rule's time in the flat frame / this row's (1.00x on flat rows)\n");
  b.finish();
  return 0;
}

}  // namespace

cli::CommandDecl benchViewsCommand() {
  return {"views",
          "each LOD rule against exact mode per view: ms per frame, steps and texel fetches per ray",
          "NAME=STORE",
          "stores by name (the name picks the camera set: etopo5, marble, srtm3, olinda, city)",
          1,
          1 << 20,
          benchViewOptions({{"--size", "WxH", "px", "1920x1080", "the image size"},
                            {"--earth", "flat|globe|both", "", "flat",
                             "the earth model of the rows: both times each rule flat and on the globe, interleaved "
                             "(a projected store's globe rows are its curved frame)"}},
                           "200"),
          0,
          runBenchViews,
          "Example: terracast bench views --size 1920x1080 etopo5=build/test-stores/etopo5.tcs "
          "srtm3=build/test-stores/srtm3.tcs"};
}

}  // namespace tc::bench
