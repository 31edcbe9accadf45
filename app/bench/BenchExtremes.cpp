// `terracast bench extremes NAME=STORE ...`: extreme cameras per store (app/bench/Extremes.h),
// each rendered on the GPU and cast by the CPU reference; a row per store (cameras, pixels, NaN
// pixels, hit-mask agreement min and mean, the worst camera), a row per category, every failing
// camera with the pose that reproduces it, and a verdict over every camera (the only refusal
// allowed: a camera further from a UTM zone than its frame reaches).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>
#include <sstream>

#include "app/bench/BenchCommands.h"
#include "app/bench/Extremes.h"
#include "app/cli/Args.h"
#include "app/render/EglContext.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"

namespace tc::bench {

namespace {

bool failed(const CameraResult& r) {
  return !r.error.empty() || r.nanPixels > 0 || r.misplaced || r.agreement() < kMinMaskAgreement;
}

void printFailure(const std::string& store, const CameraResult& r) {
  const ExtremeCamera& c = r.camera;
  std::printf("  %s #%d %s, lod %s, fov %g, --camera %s: ", store.c_str(), c.index, c.category.c_str(),
              render::toString(c.lod), c.fovDeg, poseText(c.pose).c_str());
  if (!r.error.empty()) {
    std::printf("refused: %s\n", r.error.c_str());
    return;
  }
  std::printf("mask %.4f (GPU %d hits, reference %d of %d), %d NaN pixels%s\n", r.agreement(), r.gpuHits, r.cpuHits,
              r.pixels, r.nanPixels, r.misplaced ? ", camera misplaced on the grid" : "");
}

int runBenchExtremes(const cli::Args& a) {
  const auto [w, h] = cli::parseSize(a.get("--size").value_or("64x36"));
  const int count = a.integer("--cameras", 1000, 1, 10'000'000, "cameras");
  const int seed = a.integer("--seed", 1, 0, 2'000'000'000);
  const int maxListed = a.integer("--failures", 40, 0, 10'000'000, "cameras");
  const int only = a.integer("--only", -1, -1, 10'000'000);
  // Kept in memory and written atomically at the end (checked up front): a failed run leaves none.
  const std::optional<std::string> csvPath = a.get("--csv");
  if (csvPath) geo::checkCanWrite(*csvPath, "--csv");
  std::ostringstream csv;
  if (csvPath) {
    csv << "store,kind,camera,category,lod,fov,lat,lon,alt,heading,pitch,roll,pixels,nan_pixels,mask_agree,"
           "gpu_hits,cpu_hits,both_hit,pos_within_cell,misplaced,lifted,error\n";
  }
  std::vector<std::pair<std::string, std::string>> specs;
  for (const std::string& s : a.positional) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) throw Error("'" + s + "' is not NAME=STORE");
    specs.emplace_back(s.substr(0, eq), s.substr(eq + 1));
  }
  render::EglContext ctx;
  std::printf("device: %s | %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str(), ctx.platform().c_str());
  std::printf("%d cameras per store at %dx%d, seed %d; threshold: 0 NaN pixels, 0 refused, mask agreement >= %.1f %%\n\n",
              count, w, h, seed, 100 * kMinMaskAgreement);
  struct StoreRun {
    std::string name;
    StoreKind kind;
    std::vector<CameraResult> results;
    double seconds;
  };
  std::vector<StoreRun> runs;
  for (const auto& [name, path] : specs) {
    const clipmap::Store store = clipmap::Store::open(path);
    const reference::HeightPyramid pyr(store);
    const auto t0 = std::chrono::steady_clock::now();
    render::RayCaster caster(store, {});
    std::vector<ExtremeCamera> cams = extremeCameras(pyr, count, uint64_t(seed));
    if (only >= 0) {
      if (only >= count) throw Error("--only: camera " + std::to_string(only) + " is not among the " +
                                     std::to_string(count) + " (--cameras)");
      cams = {cams[size_t(only)]};
    }
    StoreRun run{name, storeKind(store.georef()), runExtremeCameras(caster, store, pyr, cams, w, h), 0};
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (const CameraResult& r : run.results) {
      const ExtremeCamera& c = r.camera;
      if (csvPath)
        csv << name << "," << toString(run.kind) << "," << c.index << "," << c.category << ","
            << render::toString(c.lod) << "," << c.fovDeg << "," << poseText(c.pose) << "," << r.pixels << ","
            << r.nanPixels << "," << r.maskAgree << "," << r.gpuHits << "," << r.cpuHits << "," << r.bothHit << ","
            << r.posWithinCell << "," << (r.misplaced ? 1 : 0) << "," << (r.lifted ? 1 : 0) << ",\"" << r.error << "\"\n";
    }
    runs.push_back(std::move(run));
  }
  std::printf(
      "| store | kind | cameras | refused | lifted | pixels | NaN pixels | misplaced | mask min | mask mean | worst camera | s |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n");
  for (const StoreRun& run : runs) {
    const ExtremeSummary s = summarise(run.results);
    std::string worst = "-";
    if (s.worst >= 0) {
      const ExtremeCamera& c = run.results[size_t(s.worst)].camera;
      worst = "#" + std::to_string(c.index) + " " + c.category + " (" + poseText(c.pose) + ")";
    }
    int lifted = 0;
    for (const CameraResult& r : run.results) lifted += r.lifted ? 1 : 0;
    std::printf("| %s | %s | %d | %d | %d | %lld | %lld | %d | %.4f | %.5f | %s | %.0f |\n", run.name.c_str(),
                toString(run.kind), s.cameras, s.refused, lifted, (long long)s.pixels, (long long)s.nanPixels, s.misplaced,
                100 * s.minAgreement, 100 * s.meanAgreement(), worst.c_str(), run.seconds);
  }
  std::printf("\nmask min / mean: per-camera / pixel-weighted %% of pixels where GPU and reference agree on hit;"
              " lifted: cameras below the ground, lifted above it first as render and view do\n\n");
  std::printf("| store | category | cameras | refused | NaN pixels | misplaced | mask min | mask mean |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|\n");
  for (const StoreRun& run : runs) {
    std::vector<std::string> cats;
    for (const CameraResult& r : run.results)
      if (std::find(cats.begin(), cats.end(), r.camera.category) == cats.end()) cats.push_back(r.camera.category);
    for (const std::string& cat : cats) {
      const ExtremeSummary s = summarise(run.results, cat);
      std::printf("| %s | %s | %d | %d | %lld | %d | %.4f | %.5f |\n", run.name.c_str(), cat.c_str(), s.cameras, s.refused, (long long)s.nanPixels, s.misplaced,
                  100 * s.minAgreement, 100 * s.meanAgreement());
    }
  }
  std::printf("\nfailing cameras (refused, NaN, misplaced or mask < %.1f %%):\n", 100 * kMinMaskAgreement);
  for (const StoreRun& run : runs) {
    int listed = 0, total = 0;
    for (const CameraResult& r : run.results)
      if (failed(r)) {
        ++total;
        if (listed++ < maxListed) printFailure(run.name, r);
      }
    if (total > maxListed) std::printf("  %s: %d more (--failures N, --csv FILE)\n", run.name.c_str(), total - maxListed);
  }
  std::printf("\nverdict:\n");
  for (const StoreRun& run : runs) {
    // Every camera counts but those refused as designed (refusedAsDesigned).
    std::vector<CameraResult> counted;
    int designedRefusals = 0;
    for (const CameraResult& r : run.results) {
      if (refusedAsDesigned(r)) {
        ++designedRefusals;
        continue;
      }
      counted.push_back(r);
    }
    const ExtremeSummary s = summarise(counted);
    const bool pass = s.refused == 0 && s.nanPixels == 0 && s.misplaced == 0 && s.meanAgreement() >= kMinMaskAgreement;
    std::printf("  %s: %s (%d cameras: %d refused, %lld NaN pixels, %d misplaced, mask mean %.5f %%)", run.name.c_str(),
                pass ? "PASS" : "FAIL", s.cameras, s.refused, (long long)s.nanPixels, s.misplaced,
                100 * s.meanAgreement());
    if (designedRefusals > 0)
      std::printf("; %d more refused as designed (over 35 degrees from the UTM zone)", designedRefusals);
    std::printf("\n");
  }
  if (csvPath) geo::writeFileAtomically(*csvPath, csv.str());
  return 0;
}

}  // namespace

cli::CommandDecl benchExtremesCommand() {
  return {"extremes",
          "extreme cameras against the CPU reference: NaN pixels, refused cameras, hit-mask agreement",
          "NAME=STORE",
          "stores by name (any name; the store's CRS picks the camera kinds: global, regional, projected)",
          1,
          1 << 20,
          {{"--cameras", "N", "", "1000", "cameras per store (categories cycle; a prefix of a set is a smaller set)"},
           {"--size", "WxH", "px", "64x36", "the image size"},
           {"--seed", "S", "", "1", "the cameras' seed"},
           {"--failures", "N", "", "40", "failing cameras listed per store"},
           {"--only", "I", "", "", "run only camera I of the set (a failing camera again; TC_DEBUG=1 lists its pixels)"},
           {"--csv", "FILE", "", "", "one row per camera"}},
          0,
          runBenchExtremes,
          "Example: terracast bench extremes etopo5=build/test-stores/etopo5.tcs olinda=build/test-stores/olinda.tcs "
          "--cameras 1000 --size 64x36"};
}

}  // namespace tc::bench
