// `terracast bench refine NAME=STORE ...`: surface refinement (issue 5). Timing: none, linear and
// bicubic interleaved round by round per view and size (median GPU time, the loss against none).
// Quality (exact LOD, device-independent): each method's hits against a dense reference
// (app/bench/RefineQuality.h): hit-mask disagreement, depth error in level-0 cells (median, p95),
// and the image error of the hillshaded colour against the same shading of the reference surface
// (mean absolute 8-bit difference).
#include <cstdio>
#include <memory>

#include "app/bench/BenchCommands.h"
#include "app/bench/BenchViewSet.h"
#include "app/bench/RefineQuality.h"
#include "app/cli/Args.h"
#include "app/render/EglContext.h"
#include "clipmap/Residency.h"

namespace tc::bench {

namespace {

constexpr render::RefineMode kModes[] = {render::RefineMode::None, render::RefineMode::Linear,
                                         render::RefineMode::Bicubic};

std::vector<render::RenderOptions> optionSets(const render::RenderOptions& base, const View& v, render::LodMode lod) {
  std::vector<render::RenderOptions> sets;
  for (render::RefineMode rm : kModes) {
    render::RenderOptions ro = base;
    ro.refine = rm;
    ro.lod = lod;
    ro.heightScale = v.heightScale;
    sets.push_back(ro);
  }
  return sets;
}

/// The quality rows of one view: each method at exact LOD against the dense reference.
void appendQuality(render::RayCaster& caster, const reference::HeightPyramid& pyramid, const std::string& storeName,
                   const View& v, const render::RenderOptions& base, const geo::Camera& cam,
                   std::vector<std::string>& rows) {
  const DenseReference ref = denseReference(pyramid, cam, v.heightScale);
  const std::vector<render::RenderOptions> sets = optionSets(base, v, render::LodMode::Exact);
  for (size_t k = 0; k < sets.size(); ++k) {
    caster.setOptions(sets[k]);
    const RefineError e = compareWithReference(caster.render(cam), ref, cam);
    char line[320];
    std::snprintf(line, sizeof line, "| %s | %s | %s | %.2f%% | %.3f | %.3f | %.1f |", storeName.c_str(),
                  v.name.c_str(), render::toString(kModes[k]), e.hitMaskPct, e.depthP50, e.depthP95, e.imageMeanAbs);
    rows.push_back(line);
  }
}

void printQuality(int qw, int qh, const std::vector<std::string>& rows) {
  std::printf("\nloss = frame rate lost against none (paper's table 3: linear -20 %%, bicubic -69 %%)\n");
  std::printf("\nquality at exact LOD, %dx%d, against the dense reference (the bilinear interpolant of level 0):\n\n",
              qw, qh);
  std::printf(
      "| store | view | refine | hit-mask disagreement | depth error p50 (cells) | p95 | image error (8-bit, mean abs) "
      "|\n");
  std::printf("|---|---|---|---:|---:|---:|---:|\n");
  for (const std::string& l : rows) std::printf("%s\n", l.c_str());
}

int runBenchRefine(const cli::Args& a) {
  const std::vector<std::pair<int, int>> sizes = cli::parseSizes(a.get("--sizes").value_or(cli::kPaperSizes));
  const auto [qw, qh] = cli::parseSize(a.get("--quality-size").value_or("160x120"), "--quality-size");
  BenchSetup b = setUpBench(a, 100, "store,view,width,height,none_ms,linear_ms,bicubic_ms,renderer");
  render::EglContext ctx;
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::vector<std::string> quality;
  std::printf("\n| store | view | size | none ms | linear ms | bicubic ms | linear loss | bicubic loss |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---:|\n");
  for (const BenchStore& s : b.stores) {
    const clipmap::Manifest& m = s.store.manifest();
    const geo::Georef g = m.georef();
    // The dense reference needs level 0 in memory: only for stores that fit (not City 2).
    const bool allResident = clipmap::planResidency(m, 0, 0, 0).slotCount <= 2048;
    render::RenderOptions base;
    base.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    if (!allResident) base.activeTiles = 5;  // a City-2-size store: an active area around the view
    render::RayCaster caster(s.store, base);
    std::unique_ptr<reference::HeightPyramid> pyramid;
    for (const View& v : s.views) {
      for (const auto& [w, h] : sizes) {
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, w, h);
        const std::vector<Timings> t =
            timeInterleaved(caster, cam, optionSets(base, v, render::LodMode::Paper), 0, b.warmup, b.repeats);
        const double none = t[0].medianMs(), lin = t[1].medianMs(), bic = t[2].medianMs();
        std::printf("| %s | %s | %dx%d | %.3f | %.3f | %.3f | %+.1f%% | %+.1f%% |\n", s.name.c_str(), v.name.c_str(), w,
                    h, none, lin, bic, 100.0 * (none / lin - 1.0), 100.0 * (none / bic - 1.0));
        std::fflush(stdout);
        if (b.csv)
          b.csv << s.name << "," << v.name << "," << w << "," << h << "," << none << "," << lin << "," << bic << ",\""
                << ctx.renderer() << "\"\n";
      }
      // Close-ups only: where a pixel covers several cells (the "down" views) every method
      // samples noise and the comparison measures aliasing, not the surface.
      if (!allResident || v.name.find("down") != std::string::npos) continue;
      if (!pyramid) pyramid = std::make_unique<reference::HeightPyramid>(s.store);
      appendQuality(caster, *pyramid, s.name, v, base, geo::makeCamera(g, v.pose, 50, qw, qh), quality);
    }
  }
  printQuality(qw, qh, quality);
  b.finish();
  return 0;
}

}  // namespace

cli::CommandDecl benchRefineCommand() {
  return {
      "refine",
      "surface refinement per view: none, linear, bicubic; cost, and quality against a dense CPU reference",
      "NAME=STORE",
      "stores by name (the name picks the camera set: etopo5, marble, srtm3, olinda, city)",
      1,
      1 << 20,
      benchViewOptions({{"--sizes", "WxH,...", "px", cli::kPaperSizes, "image sizes of the timing, each view at each"},
                        {"--quality-size", "WxH", "px", "160x120",
                         "image size of the quality comparison (CPU reference: keep small)"}},
                       "100"),
      0,
      runBenchRefine,
      "Example: terracast bench refine --sizes 1920x1080 --quality-size 96x72 olinda=build/test-stores/olinda.tcs"};
}

}  // namespace tc::bench
