#pragma once
#include <string>
#include <vector>

namespace tc::cli {
int runBuild(const std::vector<std::string>& args);
int runInfo(const std::vector<std::string>& args);
int runRender(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
int runView(const std::vector<std::string>& args);
struct Args;
int runRenderFlight(const Args& a);
}  // namespace tc::cli
namespace tc::geo {
class Flight;
}
namespace tc::cli {
/// Frames of a flight sampled every `step` seconds, both ends included.
int flightFrameCount(const geo::Flight& f, double step);
}  // namespace tc::cli
