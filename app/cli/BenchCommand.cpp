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
/// A flight's figures, for the spread over runs.
struct RunSummary {
  double minFps, avgFps, p99Ms, maxMs;
  long tilesLoaded;
  double mib;
  long stalls;
  std::vector<int> tileLoads;  ///< per frame
};

std::string ratio(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", x);
  return b;
}

std::string runLabel(int run, int runs) { return runs > 1 ? " #" + std::to_string(run) : ""; }

std::string loadText(const clipmap::LoadModel& m) {
  if (!m.frameLocked) return "load threads (real I/O)";
  return "load frames (" + std::to_string(m.tilesPerFrame) + " reads started a frame, each tile arriving " +
         std::to_string(m.latencyFrames) + " frames after its request)";
}

/// "1920x1080: 3 runs: avg fps 812.0..1043.2 (1.28x), ..., tiles loaded per frame identical".
std::string spreadText(int w, int h, const std::vector<RunSummary>& r, bool model) {
  auto range = [&](auto get, const char* fmt) {
    double lo = get(r[0]), hi = lo;
    for (const RunSummary& s : r) lo = std::min(lo, double(get(s))), hi = std::max(hi, double(get(s)));
    char b[128];
    std::snprintf(b, sizeof b, fmt, lo, hi);
    return std::string(b) + (lo > 0 && hi > lo ? " (x" + ratio(hi / lo) + ")" : "");
  };
  size_t differ = 0;
  for (const RunSummary& s : r) differ += s.tileLoads == r[0].tileLoads ? 0 : 1;
  char head[64];
  std::snprintf(head, sizeof head, "%dx%d: %zu runs: ", w, h, r.size());
  return head + range([](const RunSummary& s) { return s.avgFps; }, "avg fps %.1f..%.1f") + ", " +
         range([](const RunSummary& s) { return s.minFps; }, "min fps %.1f..%.1f") + ", " +
         range([](const RunSummary& s) { return s.p99Ms; }, "p99 ms %.3f..%.3f") + ", " +
         range([](const RunSummary& s) { return double(s.tilesLoaded); }, "tiles loaded %.0f..%.0f") + ", " +
         range([](const RunSummary& s) { return double(s.stalls); }, "stall frames %.0f..%.0f") +
         "; tiles loaded per frame " +
         (differ == 0 ? std::string("identical in every run")
                      : std::to_string(differ) + " of " + std::to_string(r.size() - 1) + " runs differ from run 1") +
         (model && differ ? " (the frame model should not: report it)" : "");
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
           {"--load", "frames|threads", "", "frames",
            "when tile reads arrive: frames (a deterministic model: --load-rate reads start a frame, each arrives "
            "--load-latency frames later, so every run loads the same tiles in the same frames) or threads (as "
            "fast as the reader threads read them: real I/O, different from run to run)"},
           {"--load-latency", "N", "frames", "2",
            "--load frames: frames from a tile's request to its arrival (1: the next frame)"},
           {"--load-rate", "N", "tiles", "8", "--load frames: reads started per frame (the model's bandwidth)"},
           {"--runs", "N", "", "1 (frames), 3 (threads)",
            "flights per resolution; more than one: the spread (min..max) of every column"},
           {"--quiet", nullptr, "", "", "no table"}},
          render::kCli,
          runBench,
          "Per view, every tile resident: terracast bench views|shading|layers|refine|sweep NAME=STORE ..., bench cpu "
          "STORE (see their "
          "--help).",
          {bench::benchViewsCommand(), bench::benchShadingCommand(), bench::benchLayersCommand(),
           bench::benchRefineCommand(), bench::benchSweepCommand(), bench::benchExtremesCommand(),
           bench::benchSoakCommand(), bench::benchCpuCommand(), bench::benchViewshedCommand()}};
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
  const std::string load = a.get("--load").value_or("frames");
  if (load != "frames" && load != "threads")
    throw Error("--load: '" + load + "' is not a load model (valid: frames, threads)");
  ro.clip.load.frameLocked = load == "frames";
  ro.clip.load.latencyFrames = a.integer("--load-latency", 2, 1, 1000, "frames");
  ro.clip.load.tilesPerFrame = a.integer("--load-rate", 8, 1, 100000, "tiles");
  const int runCount = a.integer("--runs", ro.clip.load.frameLocked ? 1 : 3, 1, 1000, "runs");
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
    frames << "run,width,height,frame,wall_ms,host_ms,gpu_ms,tiles_loaded,tiles_uploaded,pending,l_low_centre,l_want,"
              "stall,centre_col,centre_row,centre_from_hit\n";
  if (csvPath)
    csv << "store,flight,width,height,frames,min_fps,avg_fps,p50_ms,p99_ms,max_ms,gpu_p50_ms,gpu_p99_ms,tiles_loaded,"
           "mib_uploaded,stall_frames,stall_pct,failed_tiles,host_p99_ms,host_max_ms,gpu_max_ms,jumps,centre_from_hit,"
           "renderer,run,load\n";
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::printf(
      "store %s, flight %s (%.1f s, step %.4f s), lod %s, active %dx%d, clip %dx%d, upload budget %.1f MiB/frame, "
      "%d readers, %d upload threads; %s; %d run%s per resolution\n\n",
      store.path().c_str(), a.get("--flight")->c_str(), flight.duration(), step, render::toString(ro.lod),
      ro.clip.activeTiles, ro.clip.activeTiles, ro.clip.clipTiles, ro.clip.clipTiles,
      double(ro.clip.uploadBytesPerFrame) / 1048576.0, ro.clip.workers, ro.uploadThreads,
      loadText(ro.clip.load).c_str(), runCount, runCount == 1 ? "" : "s");
  std::printf(
      "| resolution | frames | min fps | avg fps | p50 ms | p99 ms | max ms | host p99 / max ms | GPU p99 / max ms | "
      "tiles loaded | MiB uploaded | stall frames |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::string> memoryLines, worstLines, spreadLines;
  for (const auto& [w, h] : sizes) {
    std::vector<RunSummary> summaries;
    for (int run = 1; run <= runCount; ++run) {
      render::RayCaster caster(store, ro);  // a cold start per resolution, as in the paper's runs
      const int n = frameCount;
      // Unmeasured casts of what is resident (the top tile) before the flight: the driver's
      // first-use and clock ramp-up costs (a one-time 1.5 ms stall about 40 ms in on NVIDIA) stay
      // out of the measured frames; residency starts cold as before.
      const geo::Camera startCam = geo::makeCamera(g, flight.at(flight.startTime()), fov, w, h);
      for (int k = 0; k < warmups; ++k) caster.warmUp(startCam);
      std::vector<double> wall, gpu, host;
      std::vector<int> uploadsPerFrame, tileLoads;  // tileLoads: per frame (the runs' comparison)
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
        tileLoads.push_back(ft.residency.tilesLoaded);
        bytes += ft.residency.bytesUploaded;
        // A stall frame: the level wanted at the clip centre (l_opt there) was not resident.
        const glm::dvec3 p{ft.centreCol, ft.centreRow, ft.centreZ};
        const int want = reference::lodOptimal(cam, p, m, lodOpt);
        stalls += ft.lowAtCentre > want ? 1 : 0;
        if (framesPath)
          frames << run << "," << w << "," << h << "," << i << "," << ft.wallMs << "," << ft.hostMs << "," << ft.gpuMs
                 << "," << ft.residency.tilesLoaded << "," << ft.residency.tilesUploaded << "," << ft.residency.pending
                 << "," << ft.lowAtCentre << "," << want << "," << (ft.lowAtCentre > want ? 1 : 0) << ","
                 << ft.centreCol << "," << ft.centreRow << "," << (ft.centreFromHit ? 1 : 0) << "\n";
      }
      double total = 0;
      for (double x : wall) total += x;
      const size_t worst = size_t(std::max_element(wall.begin(), wall.end()) - wall.begin());
      const double maxMs = wall[worst];
      char wl[256];
      std::snprintf(
          wl, sizeof wl,
          "%dx%d%s: frame %zu, %.3f ms = host %.3f (residency + uploads) + GPU %.3f + rest %.3f; %d tiles uploaded", w,
          h, runLabel(run, runCount).c_str(), worst, maxMs, host[worst], gpu[worst], maxMs - host[worst] - gpu[worst],
          uploadsPerFrame[worst]);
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
                    "%dx%d%s: peak RSS %.0f MiB, clip-area tiles in RAM %.1f MiB (needs at most %.1f), VRAM %.1f MiB "
                    "(tiles + tile map + images)",
                    w, h, runLabel(run, runCount).c_str(), double(ru.ru_maxrss) / 1024.0, ramTilesMiB,
                    double(caster.cache() ? caster.cache()->ramBytesNeeded() : 0) / 1048576.0, vramMiB);
      memoryLines.push_back(mem);
      std::printf(
          "| %dx%d%s | %d | %.1f | %.1f | %.3f | %.3f | %.3f | %.3f / %.3f | %.3f / %.3f | %ld | %.1f | %ld (%.2f%%) "
          "|\n",
          w, h, runLabel(run, runCount).c_str(), n, minFps, avgFps, percentile(wall, 0.5), percentile(wall, 0.99),
          maxMs, percentile(host, 0.99), hostMax, percentile(gpu, 0.99), gpuMax, tilesLoaded, double(bytes) / 1048576.0,
          stalls, 100.0 * double(stalls) / double(n));
      std::fflush(stdout);
      if (csvPath)
        csv << store.path() << "," << *a.get("--flight") << "," << w << "," << h << "," << n << "," << minFps << ","
            << avgFps << "," << percentile(wall, 0.5) << "," << percentile(wall, 0.99) << "," << maxMs << ","
            << percentile(gpu, 0.5) << "," << percentile(gpu, 0.99) << "," << tilesLoaded << ","
            << double(bytes) / 1048576.0 << "," << stalls << "," << 100.0 * double(stalls) / double(n) << "," << failed
            << "," << percentile(host, 0.99) << "," << hostMax << "," << gpuMax << "," << caster.jumps() << ","
            << caster.centreFromHit() << ",\"" << ctx.renderer() << "\"," << run << "," << load << "\n";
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
                      {"renderer", ctx.renderer()},
                      {"run", run},
                      {"load", load}});
      summaries.push_back(
          {minFps, avgFps, percentile(wall, 0.99), maxMs, tilesLoaded, double(bytes) / 1048576.0, stalls, tileLoads});
    }
    if (runCount > 1) spreadLines.push_back(spreadText(w, h, summaries, ro.clip.load.frameLocked));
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
  for (const std::string& l : spreadLines) std::printf("spread %s\n", l.c_str());
  return 0;
}

}  // namespace tc::cli
