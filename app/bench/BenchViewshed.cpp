// terracast bench viewshed (issue 16): the viewshed on the GPU (shaders/viewshed.comp) beside the
// CPU's on every core, the same spec, timed in process (best of --repeats), the cells compared.
// In the device build too: it writes no GeoTIFF (no GDAL there).
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include "app/bench/BenchCommands.h"
#include "app/cli/Args.h"
#include "app/measure/ViewshedGl.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "geo/Goto.h"

namespace tc::bench {

namespace {

int runBenchViewshed(const cli::Args& a) {
  if (a.positional.size() != 1) throw Error("usage: terracast bench viewshed STORE --observer PLACE [--radius M]");
  const auto where = a.get("--observer");
  if (!where) throw Error("--observer PLACE is required (e.g. --observer \"57.70, 11.97\")");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const measure::GroundModel ground(store);
  measure::ViewshedSpec spec;
  spec.observer = geo::parseGoto(*where);
  if (!ground.holds(spec.observer)) throw Error("--observer: outside " + store.path());
  spec.observerHeightM = a.number("--observer-height", 10.0, geo::NumberRange{-1e4, 1e8, "m"});
  spec.radiusM = a.number("--radius", 8000.0, geo::NumberRange{1, 2e6, "m"});
  spec.threads = a.integer("--threads", 0, 0, 1024, "threads");
  const int repeats = a.integer("--repeats", 3, 1, 1000, "runs");
  measure::Viewshed cpu, gl;
  double tCpu = 1e30, tGl = 1e30;
  std::string renderer;
  for (int r = 0; r < repeats; ++r) {
    cpu = measure::viewshed(ground, spec);
    tCpu = std::min(tCpu, cpu.seconds);
    gl = measure::viewshedGl(ground, spec, &renderer);
    tGl = std::min(tGl, gl.seconds);
  }
  int64_t differ = 0;
  for (size_t k = 0; k < cpu.cells.size(); ++k) differ += cpu.cells[k] != gl.cells[k];
  const int64_t targets = cpu.visible + cpu.invisible;
  const int threads = spec.threads > 0 ? spec.threads : int(std::thread::hardware_concurrency());
  std::printf(
      "| backend | on | s (best of %d) | targets | visible | nodes / target | patches / target | cells "
      "differing from cpu |\n|---|---|---:|---:|---:|---:|---:|---:|\n",
      repeats);
  std::printf("| cpu | %d threads | %.3f | %lld | %lld | %.1f | %.1f | - |\n", threads, tCpu, (long long)targets,
              (long long)cpu.visible, double(cpu.nodes) / double(std::max<int64_t>(targets, 1)),
              double(cpu.patches) / double(std::max<int64_t>(targets, 1)));
  std::printf("| gl | %s | %.3f | %lld | %lld | %.1f | %.1f | %lld |\n", renderer.c_str(), tGl, (long long)targets,
              (long long)gl.visible, double(gl.nodes) / double(std::max<int64_t>(targets, 1)),
              double(gl.patches) / double(std::max<int64_t>(targets, 1)), (long long)differ);
  std::printf("gl / cpu time: %.2fx\n", tGl / tCpu);
  return 0;
}

}  // namespace

cli::CommandDecl benchViewshedCommand() {
  return {"viewshed",
          "the viewshed on the GPU beside the CPU's on every core: time, work per target, cells that differ",
          "STORE",
          "the tile store",
          1,
          1,
          {{"--observer", "PLACE", "", "", "where the observer stands (as --goto)"},
           {"--observer-height", "H", "m", "10", "above the ground"},
           {"--radius", "M", "m", "8000", "the farthest target"},
           {"--threads", "N", "threads", "all cores", "the CPU's threads"},
           {"--repeats", "N", "runs", "3", "runs of each (the best is reported; the GPU's includes its context)"}},
          0,
          runBenchViewshed,
          "Example: terracast bench viewshed build/test-stores/srtm3.tcs --observer \"57.70, 11.97\" --radius 8000"};
}

}  // namespace tc::bench
