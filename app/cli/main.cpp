// terracast: one binary, one subcommand per job (DESIGN.md "Commands").
#include <cstdio>
#include <string>
#include <vector>

#include "app/cli/Commands.h"
#include "geo/Error.h"

namespace {

const char* kUsage =
    "usage: terracast <command> [options]\n"
    "  build SRC -o STORE [--band N] [--z-factor F] [--tile-size N] [--force] [--quiet]\n"
    "        SRC: any single-band GDAL raster (GeoTIFF, NetCDF, SRTM .hgt, VRT, ...) in EPSG:4326 or\n"
    "        a UTM/UPS zone, or synthetic:fractal:WxH[:SEED] (synthetic test terrain)\n"
    "  info STORE\n"
    "  render STORE --camera LAT,LON,ALT,HEADING,PITCH[,ROLL] [--fov DEG] [--size WxH]\n"
    "        [--lod paper|pixel|exact] [--lod-bias B] [--height-scale S] [--step-cap N]\n"
    "        [--active N] [-o out.png] [--exr out.exr]\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  const std::vector<std::string> rest(argv + 2, argv + argc);
  try {
    if (cmd == "build") return tc::cli::runBuild(rest);
    if (cmd == "info") return tc::cli::runInfo(rest);
    if (cmd == "render") return tc::cli::runRender(rest);
    if (cmd == "bench") return tc::cli::runBench(rest);
    if (cmd == "view") return tc::cli::runView(rest);
    std::fprintf(stderr, "terracast: unknown command '%s'\n%s", cmd.c_str(), kUsage);
    return 2;
  } catch (const tc::Error& e) {
    std::fprintf(stderr, "terracast %s: %s\n", cmd.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "terracast %s: internal error: %s\n", cmd.c_str(), e.what());
    return 3;
  }
}
