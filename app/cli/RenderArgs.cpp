#include "app/cli/RenderArgs.h"

#include <algorithm>
#include <thread>

#include "geo/Error.h"

namespace tc::cli {

const std::set<std::string>& renderOptionNames() {
  static const std::set<std::string> names = {"--fov",          "--size",          "--lod",         "--lod-bias",
                                              "--height-scale", "--step-cap",      "--active",      "--active-area",
                                              "--clip-area",    "--ram-budget",    "--vram-budget", "--upload-budget",
                                              "--workers",      "--upload-threads"};
  return names;
}

render::RenderOptions renderOptionsFrom(const Args& a) {
  render::RenderOptions ro;
  ro.lod = render::parseLodMode(a.get("--lod").value_or("paper"));
  ro.lodBias = a.number("--lod-bias", 0);
  ro.heightScale = a.number("--height-scale", 1);
  ro.stepCap = a.integer("--step-cap", 0);
  ro.activeTiles = a.integer("--active", 0);
  if (!(ro.heightScale > 0)) throw Error("--height-scale must be positive");
  if (ro.stepCap < 0 || ro.activeTiles < 0) throw Error("--step-cap and --active must be >= 0");
  // Streaming (issue 3): sizes in tiles per side, budgets in MiB.
  ro.clip.activeTiles = a.integer("--active-area", 5);
  ro.clip.clipTiles = a.integer("--clip-area", 7);
  const double mib = 1048576.0;
  ro.clip.ramBudgetBytes = uint64_t(a.number("--ram-budget", 0) * mib);
  ro.clip.vramBudgetBytes = uint64_t(a.number("--vram-budget", 0) * mib);
  ro.clip.uploadBytesPerFrame = uint64_t(a.number("--upload-budget", 8) * mib);
  // Reader threads: a quarter of the cores, 2 to 4 (reads are short; more only contend).
  ro.clip.workers = a.integer("--workers", std::clamp(int(std::thread::hardware_concurrency()) / 4, 2, 4));
  ro.uploadThreads = a.integer("--upload-threads", std::clamp(int(std::thread::hardware_concurrency()) / 4, 1, 4));
  if (ro.clip.activeTiles < 1 || ro.clip.clipTiles < 1 || ro.clip.workers < 1 || ro.uploadThreads < 1)
    throw Error("--active-area, --clip-area, --workers and --upload-threads must be >= 1");
  if (a.number("--ram-budget", 0) < 0 || a.number("--vram-budget", 0) < 0 || a.number("--upload-budget", 8) <= 0)
    throw Error("budgets must be positive (MiB)");
  return ro;
}

}  // namespace tc::cli
