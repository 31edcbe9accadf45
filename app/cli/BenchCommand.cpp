// `terracast bench STORE --flight F --sizes WxH,...`: a streamed flight per resolution, the
// paper's table 2 columns (frames, min fps, avg fps) plus p50/p99 frame time, tiles loaded,
// bytes uploaded and stall frames; CSV and JSON on request. Its subcommands views, shading and
// refine (app/bench/) bench single views. No GDAL, no image files: this file also builds into
// the device build (terracast-device).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include <sys/resource.h>

#include <nlohmann/json.hpp>

#include "app/bench/BenchCommands.h"
#include "app/bench/BenchViewSet.h"
#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "app/cli/CommandLine.h"
#include "app/reference/CpuRayCaster.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/Flight.h"

namespace tc::cli {

namespace {
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p * double(v.size() - 1) + 0.5))];
}
}  // namespace

CommandDecl benchCommand() {
  return {"bench",
          "streamed flights per resolution: fps, frame times, tiles and bytes moved",
          "STORE",
          "the tile store",
          1,
          1,
          {{"--flight", "F.csv", "", "", "the flight (required)"},
           {"--sizes", "WxH,...", "px", "1024x768,1280x1024,1920x1080", "resolutions, one flight each"},
           {"--step", "S", "s", "1/60", "time between frames"},
           {"--warmup", "N", "casts", "200", "unmeasured casts before each flight"},
           {"--csv", "FILE", "", "", "one summary row per resolution"},
           {"--json", "FILE", "", "", "the summary as JSON"},
           {"--frames-csv", "FILE", "", "", "one row per frame"},
           {"--quiet", nullptr, "", "", "no table"}},
          render::kCli,
          runBench,
          "Per view, every tile resident: terracast bench views|shading|layers|refine|sweep NAME=STORE ... (see their "
          "--help).",
          {bench::benchViewsCommand(), bench::benchShadingCommand(), bench::benchLayersCommand(), bench::benchRefineCommand(),
           bench::benchSweepCommand(), bench::benchExtremesCommand(), bench::benchSoakCommand()}};
}

double flightStep(const Args& a, double fallback) {
  const double step = a.number("--step", fallback, {0, 1e9, "s"});
  if (!(step > 0)) throw Error("--step: '" + *a.get("--step") + "' is not a positive number of seconds");
  return step;
}

int flightFrameCount(const geo::Flight& f, double step) {
  // In double: a tiny step gives more frames than an int holds (1e-12 s made it wrap).
  const double n = std::floor(f.duration() / step + 1e-9) + 1;
  if (!(n <= double(kMaxFlightFrames))) {
    // The smallest step that does, rounded up to three digits (so that it does).
    const double least = f.duration() / double(kMaxFlightFrames - 1);
    const double unit = std::pow(10.0, std::floor(std::log10(least)) - 2);
    char b[256];
    std::snprintf(b, sizeof b,
                  "--step: %g s gives %.3g frames over the flight's %g s, more than %lld; give --step %.3g or more",
                  step, n, f.duration(), (long long)kMaxFlightFrames, std::ceil(least / unit) * unit);
    throw Error(b);
  }
  return int(n);
}

int runBench(const Args& a) {
  if (a.positional.size() != 1 || !a.get("--flight"))
    throw Error(
        "usage: terracast bench STORE --flight F.csv [--sizes 1024x768,1280x1024,1920x1080] [--step S] [--csv F] "
        "[--json F] [--frames-csv F] [--warmup N]");
  const geo::Flight flight = geo::Flight::load(*a.get("--flight"));
  const double step = flightStep(a, 1.0 / 60.0);
  const int warmups = std::max(1, a.integer("--warmup", 200, 0, 1000000, "casts"));
  const int frameCount = flightFrameCount(flight, step);  // before anything is opened
  // The outputs are checked up front (a missing directory fails before the flights, issue 11),
  // kept in memory and written atomically at the end: a failed run leaves none of them.
  const std::optional<std::string> csvPath = a.get("--csv"), jsonPath = a.get("--json"),
                                   framesPath = a.get("--frames-csv");
  if (csvPath) geo::checkCanWrite(*csvPath, "--csv");
  if (jsonPath) geo::checkCanWrite(*jsonPath, "--json");
  if (framesPath) geo::checkCanWrite(*framesPath, "--frames-csv");
  render::RenderOptions ro = renderOptionsFrom(a);
  ro.streaming = true;
  const double fov = ro.fovDeg;
  const std::vector<std::pair<int, int>> sizes = parseSizes(a.get("--sizes").value_or(kPaperSizes));
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  render::EglContext ctx;
  const reference::CastOptions lodOpt = bench::castOptionsFor(ro);
  std::ostringstream csv, frames;  // frames: one row per frame: where the time went, what moved, the stall test
  nlohmann::json runs = nlohmann::json::array();  // one object per resolution
  if (framesPath)
    frames << "width,height,frame,wall_ms,host_ms,gpu_ms,tiles_loaded,tiles_uploaded,pending,l_low_centre,l_want,stall,"
              "centre_col,centre_row,centre_from_hit\n";
  if (csvPath)
    csv << "store,flight,width,height,frames,min_fps,avg_fps,p50_ms,p99_ms,max_ms,gpu_p50_ms,gpu_p99_ms,tiles_loaded,"
           "mib_uploaded,stall_frames,stall_pct,failed_tiles,host_p99_ms,host_max_ms,gpu_max_ms,jumps,centre_from_hit,"
           "renderer\n";
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::printf(
      "store %s, flight %s (%.1f s, step %.4f s), lod %s, active %dx%d, clip %dx%d, upload budget %.1f MiB/frame, "
      "%d readers, %d upload threads\n\n",
      store.path().c_str(), a.get("--flight")->c_str(), flight.duration(), step, render::toString(ro.lod),
      ro.clip.activeTiles, ro.clip.activeTiles, ro.clip.clipTiles, ro.clip.clipTiles,
      double(ro.clip.uploadBytesPerFrame) / 1048576.0, ro.clip.workers, ro.uploadThreads);
  std::printf(
      "| resolution | frames | min fps | avg fps | p50 ms | p99 ms | max ms | host p99 / max ms | GPU p99 / max ms | "
      "tiles loaded | MiB uploaded | stall frames |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::string> memoryLines, worstLines;
  for (const auto& [w, h] : sizes) {
    render::RayCaster caster(store, ro);  // a cold start per resolution, as in the paper's runs
    const int n = frameCount;
    // Unmeasured casts of what is resident (the top tile) before the flight: the driver's
    // first-use and clock ramp-up costs (a one-time 1.5 ms stall about 40 ms in on NVIDIA) stay
    // out of the measured frames; residency starts cold as before.
    const geo::Camera startCam = geo::makeCamera(g, flight.at(flight.startTime()), fov, w, h);
    for (int k = 0; k < warmups; ++k) caster.warmUp(startCam);
    std::vector<double> wall, gpu, host;
    std::vector<int> uploadsPerFrame;
    long tilesLoaded = 0, stalls = 0;
    uint64_t bytes = 0;
    for (int i = 0; i < n; ++i) {
      const geo::Camera cam = geo::makeCamera(g, flight.at(flight.startTime() + i * step), fov, w, h);
      const render::FrameTiming ft = caster.step(cam);
      wall.push_back(ft.wallMs);
      gpu.push_back(ft.gpuMs);
      host.push_back(ft.hostMs);
      uploadsPerFrame.push_back(ft.residency.tilesUploaded);
      tilesLoaded += ft.residency.tilesLoaded;
      bytes += ft.residency.bytesUploaded;
      // A stall frame: the level wanted at the clip centre (l_opt there) was not resident.
      const glm::dvec3 p{ft.centreCol, ft.centreRow, ft.centreZ};
      const int want = reference::lodOptimal(cam, p, m, lodOpt);
      stalls += ft.lowAtCentre > want ? 1 : 0;
      if (framesPath)
        frames << w << "," << h << "," << i << "," << ft.wallMs << "," << ft.hostMs << "," << ft.gpuMs << ","
               << ft.residency.tilesLoaded << "," << ft.residency.tilesUploaded << "," << ft.residency.pending << ","
               << ft.lowAtCentre << "," << want << "," << (ft.lowAtCentre > want ? 1 : 0) << "," << ft.centreCol << ","
               << ft.centreRow << "," << (ft.centreFromHit ? 1 : 0) << "\n";
    }
    double total = 0;
    for (double x : wall) total += x;
    const size_t worst = size_t(std::max_element(wall.begin(), wall.end()) - wall.begin());
    const double maxMs = wall[worst];
    char wl[256];
    std::snprintf(
        wl, sizeof wl,
        "%dx%d: frame %zu, %.3f ms = host %.3f (residency + uploads) + GPU %.3f + rest %.3f; %d tiles uploaded", w, h,
        worst, maxMs, host[worst], gpu[worst], maxMs - host[worst] - gpu[worst], uploadsPerFrame[worst]);
    worstLines.push_back(wl);
    const double hostMax = *std::max_element(host.begin(), host.end()),
                 gpuMax = *std::max_element(gpu.begin(), gpu.end());
    const double avgFps = 1000.0 * double(n) / total, minFps = 1000.0 / maxMs;
    const size_t failed = caster.cache() ? caster.cache()->failedTiles().size() : 0;
    // Memory: what the clipmap holds (RAM tiles, VRAM slots + tile map) and the output images
    // (two RGBA32F + one RGBA8 per pixel), next to the process's peak RSS.
    struct rusage ru {};
    ::getrusage(RUSAGE_SELF, &ru);
    const double ramTilesMiB = caster.cache() ? double(caster.cache()->tilesInRam() * m.tileBytes()) / 1048576.0 : 0;
    const double vramMiB = (caster.cache() ? double(caster.cache()->vramBytesNeeded()) : 0) / 1048576.0 +
                           double(size_t(w) * size_t(h) * 36) / 1048576.0;
    char mem[256];
    std::snprintf(mem, sizeof mem,
                  "%dx%d: peak RSS %.0f MiB, clip-area tiles in RAM %.1f MiB (needs at most %.1f), VRAM %.1f MiB "
                  "(tiles + tile map + images)",
                  w, h, double(ru.ru_maxrss) / 1024.0, ramTilesMiB,
                  double(caster.cache() ? caster.cache()->ramBytesNeeded() : 0) / 1048576.0, vramMiB);
    memoryLines.push_back(mem);
    std::printf(
        "| %dx%d | %d | %.1f | %.1f | %.3f | %.3f | %.3f | %.3f / %.3f | %.3f / %.3f | %ld | %.1f | %ld (%.2f%%) |\n",
        w, h, n, minFps, avgFps, percentile(wall, 0.5), percentile(wall, 0.99), maxMs, percentile(host, 0.99), hostMax,
        percentile(gpu, 0.99), gpuMax, tilesLoaded, double(bytes) / 1048576.0, stalls,
        100.0 * double(stalls) / double(n));
    std::fflush(stdout);
    if (csvPath)
      csv << store.path() << "," << *a.get("--flight") << "," << w << "," << h << "," << n << "," << minFps << ","
          << avgFps << "," << percentile(wall, 0.5) << "," << percentile(wall, 0.99) << "," << maxMs << ","
          << percentile(gpu, 0.5) << "," << percentile(gpu, 0.99) << "," << tilesLoaded << ","
          << double(bytes) / 1048576.0 << "," << stalls << "," << 100.0 * double(stalls) / double(n) << "," << failed
          << "," << percentile(host, 0.99) << "," << hostMax << "," << gpuMax << "," << caster.jumps() << ","
          << caster.centreFromHit() << ",\"" << ctx.renderer() << "\"\n";
    runs.push_back({{"store", store.path()},
                    {"flight", *a.get("--flight")},
                    {"width", w},
                    {"height", h},
                    {"frames", n},
                    {"min_fps", minFps},
                    {"avg_fps", avgFps},
                    {"p50_ms", percentile(wall, 0.5)},
                    {"p99_ms", percentile(wall, 0.99)},
                    {"tiles_loaded", tilesLoaded},
                    {"bytes_uploaded", bytes},
                    {"stall_frames", stalls},
                    {"failed_tiles", failed},
                    {"renderer", ctx.renderer()}});
  }
  if (csvPath) geo::writeFileAtomically(*csvPath, csv.str());
  if (framesPath) geo::writeFileAtomically(*framesPath, frames.str());
  if (jsonPath)
    geo::writeFileAtomically(*jsonPath, runs.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  std::printf(
      "\nframe time = residency update + uploads + cast, ending with glFinish (wall clock); %d unmeasured warm-up "
      "casts first\n",
      warmups);
  for (const std::string& l : worstLines) std::printf("worst %s\n", l.c_str());
  for (const std::string& l : memoryLines) std::printf("memory %s\n", l.c_str());
  return 0;
}

}  // namespace tc::cli
