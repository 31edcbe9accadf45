#pragma once
// The commands' entry points (declared with their options in Commands.cpp).
#include <string>
#include <vector>

namespace tc::geo {
class Flight;
}

namespace tc::cli {
struct Args;
int runBuild(const Args& a);
int runInfo(const Args& a);
int runRender(const Args& a);
int runBench(const Args& a);
int runView(const Args& a);
int runRenderFlight(const Args& a);
/// Frames of a flight sampled every `step` seconds, both ends included.
int flightFrameCount(const geo::Flight& f, double step);
}  // namespace tc::cli
