// Building the heights of a store from an open source (progress bar, Ctrl-C, summary), and
// `build` for synthetic: specs only: the builder without GDAL, as the device build has it.
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>

#include "app/cli/Args.h"
#include "app/cli/CommandLine.h"
#include "app/cli/Commands.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/SyntheticGlobal.h"
#include "geo/Error.h"
#include "geo/Number.h"
#include "layers/SyntheticSource.h"

namespace tc::cli {

namespace {
std::atomic<bool> gCancel{false};
extern "C" void onSignal(int) { gCancel.store(true); }
}  // namespace

const std::vector<OptionDecl>& buildHeightOptions() {
  static const std::vector<OptionDecl> options = {
      {"-o", "STORE", "", "", "the store to write (a directory, built atomically)"},
      {"--tile-size", "N", "samples", "512", "tile side"},
      {"--codec", "raw|zstd[:LEVEL]|lerc[:MAXERR]", "", "raw",
       "each tile as raw float32, zstd-compressed (lossless; LEVEL 1..19, default 5: higher is smaller and slower "
       "to build, as fast to read), or LERC within MAXERR metres of the source (default 0.01; 0: lossless) "
       "(docs/STORE.md \"Codecs\"; decoded by the loader's workers)"},
      {"--vertical", "geoid|ellipsoid", "", "",
       "what the heights are measured from (default: what the file's CRS says: a 3D CRS such as EPSG:4979 the "
       "ellipsoid, else the geoid)"},
      {"--force", nullptr, "", "", "replace an existing store (or colour layer)"},
      {"--quiet", nullptr, "", "", "no progress bar, no summary"}};
  return options;
}

std::unique_ptr<layers::RasterSource> openSyntheticSpec(const std::string& spec) {
  if (spec.rfind("synthetic:global:", 0) == 0) return clipmap::openSyntheticGlobal(spec);
  return layers::isSyntheticSpec(spec) ? layers::openSyntheticSource(spec) : nullptr;
}

const std::atomic<bool>* catchBuildSignals() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGHUP, onSignal);  // the terminal closed: as Ctrl-C
  return &gCancel;
}

clipmap::BuildStats buildHeights(layers::RasterSource& source, const Args& a,
                                 const std::function<void(const std::string& tmp)>& beforePublish) {
  const std::string out = *a.get("-o");
  clipmap::BuildOptions bo;
  bo.tileSize = a.integer("--tile-size", 512, 16, 8192, "samples");
  if (const auto c = a.get("--codec")) {
    const size_t colon = c->find(':');
    const std::optional<clipmap::Codec> codec = clipmap::codecFromString(c->substr(0, colon));
    if (!codec) throw Error("--codec: '" + printable(*c) + "' is not a codec (raw, zstd[:LEVEL] or lerc[:MAXERR])");
    bo.codec = *codec;
    if (*codec == clipmap::Codec::Lerc) {
      bo.maxError = 0.01;
      if (colon != std::string::npos) {
        const std::optional<double> v = geo::parseFinite(c->substr(colon + 1));
        const double e = v.value_or(-1);
        if (!(e >= 0) || e > 1000)
          throw Error("--codec: '" + printable(*c) + "': MAXERR is metres, 0..1000 (0: lossless)");
        bo.maxError = e;
      }
    } else if (*codec == clipmap::Codec::Zstd) {
      if (colon != std::string::npos) {
        const std::optional<double> v = geo::parseFinite(c->substr(colon + 1));
        const double level = v.value_or(0);
        if (!(level >= 1 && level <= 19) || level != std::floor(level))
          throw Error("--codec: '" + printable(*c) + "': LEVEL is zstd's compression level, 1..19 (default " +
                      std::to_string(clipmap::kDefaultZstdLevel) + ")");
        bo.zstdLevel = int(level);
      }
    } else if (colon != std::string::npos) {
      throw Error("--codec: '" + printable(*c) + "': raw takes no parameter (zstd:LEVEL, lerc:MAXERR)");
    }
  }
  if (const auto v = a.get("--vertical")) {
    if (*v != "geoid" && *v != "ellipsoid")
      throw Error("--vertical: '" + printable(*v) + "' is neither geoid nor ellipsoid");
    bo.heightDatum = *v == "ellipsoid" ? geo::HeightDatum::Ellipsoid : geo::HeightDatum::Geoid;
  }
  bo.force = a.has("--force");
  bo.cancel = catchBuildSignals();
  bo.beforePublish = beforePublish;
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
  const clipmap::BuildStats st = clipmap::buildStore(source, out, bo);
  if (bar) std::fputc('\n', stderr);
  if (!a.has("--quiet")) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s: %lld x %lld samples, %d levels, %lld tiles, %.1f MiB, heights %.6g .. %.6g m, %.1f s\n",
                out.c_str(), (long long)source.width(), (long long)source.height(), st.levels, (long long)st.tiles,
                double(st.bytes) / 1048576.0, st.hMinM, st.hMaxM, s);
    if (bo.codec != clipmap::Codec::Raw)
      std::printf("  (%s tiles: %.1f MiB raw, %.2fx smaller)\n", clipmap::toString(bo.codec),
                  double(st.rawBytes) / 1048576.0, double(st.rawBytes) / double(std::max<uint64_t>(st.bytes, 1)));
    if (bo.codec == clipmap::Codec::Lerc)
      std::printf(
          "  (lerc: level 0 within %.6g m of the source, %.6g m at most measured; coarser levels lifted to bound "
          "it)\n",
          bo.maxError, st.maxErrorM);
    if (const std::string note = source.heightNote(); !note.empty()) std::printf("  (%s)\n", note.c_str());
    std::printf(
        "  (heights above the %s%s)\n",
        bo.heightDatum.value_or(source.heightDatum()) == geo::HeightDatum::Ellipsoid ? "WGS 84 ellipsoid" : "geoid",
        bo.heightDatum ? ", --vertical" : "");
  }
  return st;
}

namespace {

int runBuildSynthetic(const Args& a) {
  if (!a.get("-o")) throw Error("needs -o STORE");
  const std::unique_ptr<layers::RasterSource> source = openSyntheticSpec(a.positional[0]);
  if (!source) throw Error("'" + a.positional[0] + "' is not a synthetic: spec; this build reads no rasters (no GDAL)");
  buildHeights(*source, a);
  return 0;
}

}  // namespace

CommandDecl buildSyntheticCommand() {
  return {"build",
          "a synthetic: spec -> a max-pyramid tile store (SYNTHETIC test terrain; no GDAL here)",
          "SPEC",
          "synthetic:fractal:WxH[:SEED], synthetic:city[:WxH[:CELL_M[:SEED]]] or synthetic:global:STORE",
          1,
          1,
          buildHeightOptions(),
          0,
          runBuildSynthetic,
          "Example: terracast-device build synthetic:city -o /tmp/city.tcs --force"};
}

}  // namespace tc::cli
