#pragma once
// The commands' entry points (declared with their options in Commands.cpp).
#include <atomic>
#include <functional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tc::geo {
class Flight;
}
namespace tc::layers {
class RasterSource;
}
namespace tc::clipmap {
struct BuildStats;
}

namespace tc::cli {
struct Args;
struct OptionDecl;
int runBuild(const Args& a);
int runInfo(const Args& a);
int runRender(const Args& a);
int runBench(const Args& a);
int runView(const Args& a);
int runLos(const Args& a);
int runViewshed(const Args& a);
int runProfile(const Args& a);
int runRenderFlight(const Args& a, bool cpuBackend = false);
/// The options every build takes: -o, --tile-size, --force, --quiet (app/cli/BuildSynthetic.cpp).
const std::vector<OptionDecl>& buildHeightOptions();
/// A synthetic: spec's source (SYNTHETIC test terrain); null when `spec` is no synthetic: spec.
std::unique_ptr<layers::RasterSource> openSyntheticSpec(const std::string& spec);
/// Builds the heights of `source` into -o with --tile-size and --force: a progress bar on a
/// terminal, Ctrl-C stops cleanly, a summary line unless --quiet. Throws tc::Error.
clipmap::BuildStats buildHeights(layers::RasterSource& source, const Args& a,
                                 const std::function<void(const std::string& tmp)>& beforePublish = {});
/// From now on SIGINT, SIGTERM and SIGHUP only set the returned flag, which the builders poll:
/// an interrupted build removes its working directories and fails with "... interrupted".
const std::atomic<bool>* catchBuildSignals();
/// The most frames one flight gives (render --flight, bench): ten million.
inline constexpr int64_t kMaxFlightFrames = 10'000'000;
/// --step S: seconds between a flight's frames (finite, > 0), `fallback` when not given; tc::Error.
double flightStep(const Args& a, double fallback);
/// Frames of a flight sampled every `step` seconds, both ends included; a tc::Error naming
/// --step (and the step that would do) past kMaxFlightFrames.
int flightFrameCount(const geo::Flight& f, double step);
}  // namespace tc::cli
