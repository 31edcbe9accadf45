// `terracast bench soak STORE --flight F --duration S --sample S`: a streamed flight flown in a
// loop for a wall-clock duration, with the process's resident memory and the streaming cache's
// own accounting (tiles resident in VRAM slots, tiles held in RAM) sampled at a fixed interval;
// a table (minute, frames, RSS, VRAM, RAM cache) and a verdict: flat when, after the first
// samples, none of them grows by more than a small threshold (issue 11's soak).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>

#include <epoxy/gl.h>

#include "app/bench/BenchCommands.h"
#include "app/cli/Args.h"
#include "app/cli/CommandLine.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "geo/Flight.h"

namespace tc::bench {

namespace {

/// The process's resident set now (MiB), from /proc/self/statm; 0 where there is none.
double residentMiB() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  if (!(f >> pages >> resident)) return 0;
  return double(resident) * double(::sysconf(_SC_PAGESIZE)) / 1048576.0;
}

/// Video memory in use (MiB) as the NVIDIA driver reports it (GL_NVX_gpu_memory_info); -1 where
/// the driver does not (llvmpipe: "VRAM" is host memory, inside the RSS).
double driverVramUsedMiB() {
  if (!epoxy_has_gl_extension("GL_NVX_gpu_memory_info")) return -1;
  GLint totalKiB = 0, availKiB = 0;
  glGetIntegerv(0x9048 /* GL_GPU_MEMORY_INFO_TOTAL_AVAILABLE_MEMORY_NVX */, &totalKiB);
  glGetIntegerv(0x9049 /* GL_GPU_MEMORY_INFO_CURRENT_AVAILABLE_VIDMEM_NVX */, &availKiB);
  return double(totalKiB - availKiB) / 1024.0;
}

struct Sample {
  double minute = 0;
  long frames = 0;
  double rssMiB = 0, vramMiB = 0, ramCacheMiB = 0, driverVramMiB = -1, fps = 0;
};

int runBenchSoak(const cli::Args& a) {
  if (!a.get("--flight")) throw Error("bench soak: needs --flight F.csv");
  const geo::Flight flight = geo::Flight::load(*a.get("--flight"));
  const double duration = a.number("--duration", 1800, {1, 7 * 86400.0, "s"});
  const double sample = a.number("--sample", 60, {1, 86400, "s"});
  const double step = a.number("--step", 1.0 / 30.0, {1e-4, 3600, "s"});
  const double flatMiB = a.number("--flat-mib", 8, {0, 1e6, "MiB"});
  const int warmSamples = a.integer("--warm-samples", 2, 0, 100000, "samples");
  if (sample > duration) throw Error("--sample: must be at most --duration (seconds)");
  render::RenderOptions ro = cli::renderOptionsFrom(a);
  ro.streaming = true;
  // The render options' --size, with a soak's small default.
  const int w = a.get("--size") ? ro.width : 160, h = a.get("--size") ? ro.height : 90;
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  render::EglContext ctx;
  render::RayCaster caster(store, ro);
  std::printf("device: %s | %s\n", ctx.renderer().c_str(), ctx.version().c_str());
  std::printf("soak: store %s, flight %s (%.1f s, looped, step %.4f s), %dx%d, %.0f s, a sample every %.0f s\n",
              store.path().c_str(), a.get("--flight")->c_str(), flight.duration(), step, w, h, duration, sample);
  const clipmap::ClipmapCache* cache = caster.cache();
  const double tileMiB = double(m.tileBytes()) / 1048576.0;
  const double vramBudgetMiB = cache ? double(cache->vramBytesNeeded()) / 1048576.0 : 0;
  const double ramBudgetMiB = cache ? double(cache->ramBytesNeeded()) / 1048576.0 : 0;
  std::printf("budgets: VRAM slots + tile map %.1f MiB, RAM cache %.1f MiB (the cache's own accounting)\n\n",
              vramBudgetMiB, ramBudgetMiB);
  std::printf("| minute | frames | fps | RSS MiB | VRAM MiB | RAM-cache MiB | driver VRAM MiB |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<Sample> samples;
  long frames = 0, framesAtLast = 0;
  double next = sample, lastT = 0;
  const double loop = std::max(flight.duration(), step);
  for (;;) {
    const double ft = std::fmod(double(frames) * step, loop);
    caster.step(geo::makeCamera(g, flight.at(flight.startTime() + ft), ro.fovDeg, w, h));
    ++frames;
    const double t = elapsed();
    if (t < next && t < duration) continue;
    Sample s;
    s.minute = t / 60.0;
    s.frames = frames;
    s.fps = double(frames - framesAtLast) / std::max(t - lastT, 1e-9);
    s.rssMiB = residentMiB();
    s.vramMiB = cache ? double(cache->tilesResident()) * tileMiB : 0;
    s.ramCacheMiB = cache ? double(cache->tilesInRam()) * tileMiB : 0;
    s.driverVramMiB = driverVramUsedMiB();
    samples.push_back(s);
    char drv[32] = "-";
    if (s.driverVramMiB >= 0) std::snprintf(drv, sizeof drv, "%.1f", s.driverVramMiB);
    std::printf("| %.1f | %ld | %.1f | %.1f | %.1f | %.1f | %s |\n", s.minute, s.frames, s.fps, s.rssMiB, s.vramMiB,
                s.ramCacheMiB, drv);
    std::fflush(stdout);
    framesAtLast = frames;
    lastT = t;
    next += sample;
    if (t >= duration) break;
  }
  // Flat: after the first warmSamples samples (caches filling, the driver's first-use
  // allocations), the largest value minus the value at the end of the warm-up.
  const size_t base = std::min(samples.size() - 1, size_t(warmSamples));
  double growRss = 0, growVram = 0, growRam = 0, growDrv = 0;
  for (size_t i = base; i < samples.size(); ++i) {
    growRss = std::max(growRss, samples[i].rssMiB - samples[base].rssMiB);
    growVram = std::max(growVram, samples[i].vramMiB - samples[base].vramMiB);
    growRam = std::max(growRam, samples[i].ramCacheMiB - samples[base].ramCacheMiB);
    if (samples[i].driverVramMiB >= 0) growDrv = std::max(growDrv, samples[i].driverVramMiB - samples[base].driverVramMiB);
  }
  double peakVram = 0, peakRam = 0;
  for (const Sample& s : samples) peakVram = std::max(peakVram, s.vramMiB), peakRam = std::max(peakRam, s.ramCacheMiB);
  const bool withinBudget = peakVram <= vramBudgetMiB + 1e-9 && peakRam <= ramBudgetMiB + 1e-9;
  const bool flat = growRss < flatMiB && growDrv < flatMiB && withinBudget;
  std::printf(
      "\ngrowth after sample %zu (minute %.1f): RSS %+.1f MiB, VRAM %+.1f MiB, RAM cache %+.1f MiB, driver VRAM %+.1f "
      "MiB; peaks VRAM %.1f of %.1f MiB, RAM cache %.1f of %.1f MiB\n",
      base + 1, samples[base].minute, growRss, growVram, growRam, growDrv, peakVram, vramBudgetMiB, peakRam,
      ramBudgetMiB);
  std::printf("verdict: %s (RSS and driver VRAM growth below %.0f MiB, caches within their budgets)\n",
              flat ? "FLAT" : "GROWING", flatMiB);
  return 0;
}

}  // namespace

cli::CommandDecl benchSoakCommand() {
  return {"soak",
          "a looped streamed flight (--size defaults to 160x90 here) for a wall-clock duration: RSS, VRAM and RAM cache sampled, a flat/growing verdict",
          "STORE",
          "the tile store",
          1,
          1,
          {{"--flight", "F.csv", "", "", "the flight (required), flown in a loop"},
           {"--duration", "S", "s", "1800", "wall-clock time to fly"},
           {"--sample", "S", "s", "60", "time between samples"},
           {"--step", "S", "s", "1/30", "flight time between frames"},
           {"--warm-samples", "N", "", "2", "samples before the baseline of the verdict"},
           {"--flat-mib", "M", "MiB", "8", "growth allowed after the baseline"}},
          render::kCli,
          runBenchSoak,
          "Example: nice -n 19 terracast bench soak build/test-stores/srtm3.tcs --flight assets/flights/srtm3_coast.csv "
          "--size 160x90 --duration 1800 --sample 60"};
}

}  // namespace tc::bench
