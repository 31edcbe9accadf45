// terracast info STORE: levels, grids, tiles, extent, heights, bytes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "app/cli/Args.h"
#include "app/cli/Commands.h"
#include "clipmap/ColorLayer.h"
#include "clipmap/Store.h"
#include "geo/Error.h"

namespace tc::cli {

int runInfo(const Args& a) {
  if (a.positional.size() != 1) throw Error("usage: terracast info STORE");
  const clipmap::Store store = clipmap::Store::open(a.positional[0]);
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  // Text from the files goes out printable(): a manifest cannot send escape codes to the terminal.
  std::printf("store         %s (format %d)\n", printable(store.path()).c_str(), m.version);
  std::printf("source        %s\n", printable(m.source).c_str());
  std::printf("crs           %s  [%s%s]\n", m.crs.describe().c_str(), printable(m.crs.name).c_str(),
              m.crs.epsg ? (", EPSG:" + std::to_string(m.crs.epsg)).c_str() : "");
  if (m.texel == clipmap::Texel::F32)
    std::printf("heights       above the %s\n", m.datum == geo::HeightDatum::Ellipsoid
                                                    ? "WGS 84 ellipsoid"
                                                    : "geoid (mean sea level; EGM96 where the source names no model)");
  std::printf("grid          %lld x %lld samples, tiles %d x %d, %d levels\n", (long long)m.width, (long long)m.height,
              m.tileW, m.tileH, m.levelCount());
  const glm::dvec2 nw = g.gridToNative({0, 0}), se = g.gridToNative({double(m.width), double(m.height)});
  std::printf("extent native x %.10g .. %.10g, y %.10g .. %.10g\n", nw.x, se.x, se.y, nw.y);
  double latMin = 90, latMax = -90, lonMin = 180, lonMax = -180;
  for (int i = 0; i <= 16; ++i)
    for (int j = 0; j <= 16; ++j) {
      if (i != 0 && i != 16 && j != 0 && j != 16) continue;  // the border is enough
      const geo::LatLon ll = g.gridToGeo({double(m.width) * i / 16.0, double(m.height) * j / 16.0});
      latMin = std::min(latMin, ll.latDeg);
      latMax = std::max(latMax, ll.latDeg);
      lonMin = std::min(lonMin, ll.lonDeg);
      lonMax = std::max(lonMax, ll.lonDeg);
    }
  if (g.wrapsLongitude()) {
    lonMin = -180;
    lonMax = 180;
  }
  std::printf("extent geo    lat %.6f .. %.6f, lon %.6f .. %.6f%s\n", latMin, latMax, lonMin, lonMax,
              g.wrapsLongitude() ? " (wraps in longitude)" : "");
  std::printf("local frame   %.6g m x %.6g m per sample (reference latitude %.4f), %.1f km x %.1f km\n",
              g.metresPerColumn(), g.metresPerRow(), g.referenceLatitudeDeg(),
              g.metresPerColumn() * double(m.width) / 1000.0, g.metresPerRow() * double(m.height) / 1000.0);
  std::printf("heights       %.6g .. %.6g m\n", m.hMinM, m.hMaxM);
  std::printf("level  grid              tiles      empty\n");
  for (int l = 0; l < m.levelCount(); ++l) {
    const clipmap::LevelInfo& li = m.levels[size_t(l)];
    int empty = 0;
    for (const auto& t : m.tiles[size_t(l)]) empty += std::isnan(t.maxM) ? 1 : 0;
    char grid[48], tiles[48];
    std::snprintf(grid, sizeof grid, "%lld x %lld", (long long)li.width, (long long)li.height);
    std::snprintf(tiles, sizeof tiles, "%d x %d = %d", li.tilesX, li.tilesY, li.tilesX * li.tilesY);
    std::printf("%-6d %-17s %-10s %d\n", l, grid, tiles, empty);
  }
  std::printf("bytes on disk %llu (%.1f MiB)\n", (unsigned long long)store.bytesOnDisk(),
              double(store.bytesOnDisk()) / 1048576.0);
  if (m.codec != clipmap::Codec::Raw) {
    uint64_t raw = 0;
    for (const clipmap::LevelInfo& li : m.levels) raw += uint64_t(li.tilesX) * uint64_t(li.tilesY) * m.tileBytes();
    std::printf("codec         %s, %.2fx smaller than raw tiles (%.1f MiB)\n", clipmap::toString(m.codec),
                double(raw) / double(std::max<uint64_t>(store.bytesOnDisk(), 1)), double(raw) / 1048576.0);
    if (m.codec == clipmap::Codec::Lerc && m.codecMaxError == 0) std::printf("              lossless\n");
    if (m.codec == clipmap::Codec::Lerc && m.codecMaxError > 0)
      std::printf(
          "              level 0 within %g m of the source; coarser levels lifted by up to twice that a level\n",
          m.codecMaxError);
  }
  for (const std::string& name : clipmap::listColorLayers(store.path())) {
    const clipmap::Store c =
        clipmap::Store::open(clipmap::colorLayerDir(store.path(), name), clipmap::Texel::Rgba8Srgb);
    const clipmap::Manifest& cm = c.manifest();
    std::printf(
        "colour layer  %s: %lld x %lld texels (%.6g x %.6g per texel, %.3g x %.3g texels per sample), %d levels of %d "
        "x %d tiles, %.1f MiB, from %s\n",
        printable(name).c_str(), (long long)cm.width, (long long)cm.height, cm.transform.dx, -cm.transform.dy,
        m.transform.dx / cm.transform.dx, m.transform.dy / cm.transform.dy, cm.levelCount(), cm.tileW, cm.tileH,
        double(c.bytesOnDisk()) / 1048576.0, printable(cm.source).c_str());
    // Said when a layer is far from the heights' resolution: coarser, it is blurred over many
    // cells; finer, most of it is never seen until close up (and it costs its bytes).
    const double perSample = std::sqrt(std::abs(m.transform.dx / cm.transform.dx * m.transform.dy / cm.transform.dy));
    if (perSample < 0.25)
      std::printf(
          "              note: %s is %.3g times coarser than the heights (one texel over %.3g x %.3g samples)\n",
          printable(name).c_str(), 1 / perSample, cm.transform.dx / m.transform.dx, cm.transform.dy / m.transform.dy);
    else if (perSample > 16)
      std::printf("              note: %s is %.3g times finer than the heights (%.3g x %.3g texels a sample)\n",
                  printable(name).c_str(), perSample, m.transform.dx / cm.transform.dx,
                  m.transform.dy / cm.transform.dy);
  }
  return 0;
}

}  // namespace tc::cli
