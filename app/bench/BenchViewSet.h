#pragma once
// What `terracast bench views|shading|refine` share: the stores named NAME=STORE with their
// camera sets (CSV files, assets/bench/views_NAME.csv), their common options, and the
// interleaved timing of several option sets on one camera. Main (GL) thread only.

#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/cli/CommandLine.h"
#include "app/reference/CpuRayCaster.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::bench {

/// One camera of a set, with the height exaggeration it is seen with.
struct View {
  std::string name;
  geo::CameraPose pose;
  double heightScale = 1;
};

/// Reads a camera set: a header `name,lat,lon,alt,heading,pitch,roll,height_scale` (degrees,
/// metres above the datum) or, for stores without fixed geography (the SYNTHETIC city),
/// `name,col_fraction,row_fraction,alt,...` (the position as fractions of the grid, placed
/// through `georef`); `#` comments and blank lines allowed. Throws tc::Error "FILE: line N: ...".
std::vector<View> loadViews(const std::string& path, const geo::Georef& georef);

/// The camera set of a store name: `--views FILE` if given, else views_NAME.csv in the source
/// tree's assets/bench/ (TC_SOURCE_DIR), else in ./assets/bench/ (a copy of the tree, as on the
/// GPU device). Throws tc::Error naming the file when there is none.
std::string viewsFileFor(const std::string& storeName, const cli::Args& a);

/// A NAME=STORE argument: the store, open, and its camera set.
struct BenchStore {
  std::string name;
  clipmap::Store store;
  std::vector<View> views;
};
BenchStore openBenchStore(const std::string& spec, const cli::Args& a);

/// A per-view bench's options: `own`, then --repeats, --warmup (with the given default), --csv,
/// --views.
std::vector<cli::OptionDecl> benchViewOptions(std::vector<cli::OptionDecl> own, const char* warmupDefault);

/// What a per-view bench starts from: the stores of its NAME=STORE arguments, --repeats and
/// --warmup (checked: >= 1, >= 0), and the --csv rows (its directory checked up front, the rows
/// kept in memory and written atomically by finish(), so a failed run leaves no CSV).
struct BenchSetup {
  std::vector<BenchStore> stores;
  int repeats = 5, warmup = 0;
  std::ostringstream csv;
  std::optional<std::string> csvPath;
  void finish() const;  ///< writes --csv (tc::Error naming it if that fails)
};
BenchSetup setUpBench(const cli::Args& a, int warmupDefault, const char* csvHeader);

double median(std::vector<double> v);

/// The CPU reference's rule for a shader rule (Paper, Pixel; Exact, and Auto unresolved, as Exact:
/// resolve it with render::effectiveLod first).
reference::LodRule referenceRule(render::LodMode rule);

/// The CPU reference's options for render options: the rule the shader runs (auto resolved:
/// effectiveLod, effectiveLodBias), height scale, step cap, refinement and --max-error.
reference::CastOptions castOptionsFor(const render::RenderOptions& ro);

/// What one read-back frame says per ray: steps, texel fetches (one height texel a step, the
/// tile-map and refinement reads the shader counts, 5 to shade a hit: centre and four
/// neighbours), the hit fraction and the mean level of the hits.
struct RayCounts {
  double stepsPerRay = 0, p99Steps = 0, fetchesPerRay = 0, hitFraction = 0, meanLevel = 0;
};
RayCounts countRays(const render::Frame& f);

/// The dispatch times (ms) of one option set: GPU timer query and wall clock, one per dispatch.
struct Timings {
  std::vector<double> gpuMs, wallMs;
  /// The median of each dispatch's GPU time where the driver times compute work (llvmpipe's
  /// timer reads ~0), else its wall time.
  double medianMs() const;
};

/// Warms the GPU up with `warmup` dispatches of sets[warmWith] (clocks ramp from idle), then
/// `repeats` rounds in which every set takes 3 dispatches in turn, so that clock drift hits them
/// all alike. One Timings per set, in order.
std::vector<Timings> timeInterleaved(render::RayCaster& caster, const geo::Camera& cam,
                                     const std::vector<render::RenderOptions>& sets, size_t warmWith, int warmup,
                                     int repeats);

}  // namespace tc::bench
