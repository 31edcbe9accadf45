// terracast build SRC -o STORE: a source raster -> max-pyramid tile store, out of core.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/SyntheticGlobal.h"
#include "geo/Error.h"
#include "layers/GdalSource.h"
#include "layers/SyntheticSource.h"

namespace tc::cli {

namespace {
std::atomic<bool> gCancel{false};
extern "C" void onSignal(int) { gCancel.store(true); }
}  // namespace

int runBuild(const std::vector<std::string>& argv) {
  const Args a = parseArgs(argv, {"-o", "--band", "--z-factor", "--tile-size"}, {"--force", "--quiet"});
  if (a.positional.size() != 1 || !a.get("-o"))
    throw Error("usage: terracast build SRC -o STORE [--band N] [--z-factor F] [--tile-size N] [--force]");
  const std::string src = a.positional[0], out = *a.get("-o");
  layers::GdalSourceOptions so;
  so.band = a.integer("--band", 0);
  so.zFactor = a.number("--z-factor", 1.0);
  if (a.has("--band") && so.band < 1) throw Error("--band must be >= 1");
  if (!(so.zFactor > 0)) throw Error("--z-factor must be positive");
  std::unique_ptr<layers::RasterSource> source = src.rfind("synthetic:global:", 0) == 0
                                                     ? clipmap::openSyntheticGlobal(src)
                                                 : layers::isSyntheticSpec(src) ? layers::openSyntheticSource(src)
                                                                                : layers::openGdalSource(src, so);

  clipmap::BuildOptions bo;
  bo.tileSize = a.integer("--tile-size", 512);
  bo.force = a.has("--force");
  bo.cancel = &gCancel;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const bool bar = !a.has("--quiet") && ::isatty(2);
  const auto t0 = std::chrono::steady_clock::now();
  if (bar)
    bo.progress = [&](int64_t done, int64_t total) {
      const int width = 40, filled = int(double(width) * double(done) / double(total));
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\rbuilding %s [%.*s%*s] %3d%% %.0fs", out.c_str(), filled,
                   "========================================", width - filled, "",
                   int(100.0 * double(done) / double(total)), s);
      std::fflush(stderr);
    };
  const clipmap::BuildStats st = clipmap::buildStore(*source, out, bo);
  if (bar) std::fputc('\n', stderr);
  if (!a.has("--quiet")) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %lld x %lld samples, %d levels, %lld tiles, %.1f MiB, heights %.6g .. %.6g m, %.1f s\n",
                out.c_str(), (long long)source->width(), (long long)source->height(), st.levels, (long long)st.tiles,
                double(st.bytes) / 1048576.0, st.hMinM, st.hMaxM, s);
  }
  return 0;
}

}  // namespace tc::cli
