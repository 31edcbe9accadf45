#pragma once
#include <string>
#include <vector>

namespace tc::cli {
int runBuild(const std::vector<std::string>& args);
int runInfo(const std::vector<std::string>& args);
int runRender(const std::vector<std::string>& args);
int runBench(const std::vector<std::string>& args);
struct Args;
int runRenderFlight(const Args& a);
}  // namespace tc::cli
