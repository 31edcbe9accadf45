#include "app/cli/RenderArgs.h"

#include <algorithm>
#include <cstdlib>
#include <thread>

#include "geo/Error.h"
#include "layers/Colormap.h"

namespace tc::cli {

const std::set<std::string>& renderOptionNames() {
  static const std::set<std::string> names = {
      "--fov",        "--size",           "--lod",         "--lod-bias",    "--height-scale",   "--step-cap",
      "--active",     "--active-area",    "--clip-area",   "--ram-budget",  "--vram-budget",    "--upload-budget",
      "--workers",    "--upload-threads", "--mode",        "--colormap",    "--colormap-range", "--sun",
      "--ambient",    "--shade",          "--color-layer", "--ocio-config", "--display",        "--view",
      "--ocio-input", "--refine",         "--refine-steps"};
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
  // Colour and views (issue 4).
  ro.mode = render::parseViewMode(a.get("--mode").value_or("colormap"));
  ro.colormap = a.get("--colormap").value_or("default");
  ro.colorLayer = a.get("--color-layer").value_or("");
  ro.refine = render::parseRefineMode(a.get("--refine").value_or("none"));
  ro.refineSteps = a.integer("--refine-steps", 16);
  if (ro.refineSteps < 1 || ro.refineSteps > 256) throw Error("--refine-steps must be in 1..256");
  ro.display.config = a.get("--ocio-config").value_or("");
  ro.display.display = a.get("--display").value_or("");
  ro.display.view = a.get("--view").value_or("");
  ro.display.input = a.get("--ocio-input").value_or("");
  if (auto r = a.get("--colormap-range")) ro.colormapRange = layers::parseRange(*r, "--colormap-range");
  if (auto sun = a.get("--sun")) {
    const size_t comma = sun->find(',');
    char* e1 = nullptr;
    char* e2 = nullptr;
    const std::string az = sun->substr(0, comma), el = comma == std::string::npos ? "" : sun->substr(comma + 1);
    ro.sunAzimuthDeg = std::strtod(az.c_str(), &e1);
    ro.sunElevationDeg = std::strtod(el.c_str(), &e2);
    if (az.empty() || el.empty() || *e1 || *e2 || !(ro.sunElevationDeg >= -90 && ro.sunElevationDeg <= 90))
      throw Error("--sun: '" + *sun + "' is not AZIMUTH,ELEVATION in degrees (elevation -90..90)");
  }
  ro.ambient = a.number("--ambient", ro.ambient);
  if (!(ro.ambient >= 0 && ro.ambient <= 1)) throw Error("--ambient must be in 0..1");
  const std::string shade = a.get("--shade").value_or("on");
  if (shade != "on" && shade != "off") throw Error("--shade: '" + shade + "' is not on or off");
  ro.shade = shade == "on";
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
