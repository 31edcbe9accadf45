// The tile reader: Store::open's checks of the level files against the manifest, then
// Store::readTile (pread + CRC), cellHeight and groundHeight over every tile of a small store
// whose level files hold the input's bytes.
//
// Input: byte 0 picks the grid and tile size, byte 1 the corner (the antimeridian, the poles) and
// how the level files are cut: bit 0 right CRCs (else 0, a mismatch), bit 1 the last level file
// takes whatever bytes remain (wrong sizes), bit 2 no padding (short files). The rest fills the
// level files in order, repeated to each level's size unless bit 2.
#include <cmath>
#include <vector>

#include "clipmap/Store.h"
#include "tests/fuzz/FuzzStore.h"
#include "tests/fuzz/FuzzTarget.h"

namespace {

struct Shape {
  int64_t width, height;
  int tileW, tileH;
};
constexpr Shape kShapes[] = {{4, 4, 4, 4}, {6, 5, 4, 4}, {9, 3, 2, 2}, {1, 1, 2, 2}, {16, 2, 8, 2}, {3, 17, 4, 2}};
struct Corner {
  double lat0, lon0;
};
constexpr Corner kCorners[] = {{50, 10}, {89.8, 179.8}, {-90, -180}, {-0.05, -0.05}};

}  // namespace

TC_FUZZ_TARGET(tile) {
  if (size < 2) return 0;
  const Shape& s = kShapes[data[0] % std::size(kShapes)];
  const Corner& c = kCorners[(data[1] >> 4) % std::size(kCorners)];
  const bool rightCrcs = data[1] & 1, lastTakesRest = data[1] & 2, noPadding = data[1] & 4;
  const std::string body = tc::fuzz::text(data + 2, size - 2);
  const int levels = tc::clipmap::levelCountFor(s.width, s.height, s.tileW, s.tileH);
  std::vector<std::string> files;
  size_t at = 0;
  for (int l = 0; l < levels; ++l) {
    const tc::clipmap::LevelInfo li = tc::clipmap::levelInfoFor(s.width, s.height, s.tileW, s.tileH, l);
    size_t want = size_t(li.tilesX) * size_t(li.tilesY) * size_t(s.tileW) * size_t(s.tileH) * 4;
    if (lastTakesRest && l == levels - 1) want = body.size() - std::min(at, body.size());
    std::string f;
    while (f.size() < want && !body.empty()) {
      if (at >= body.size()) {
        if (noPadding) break;
        at = 0;
      }
      const size_t n = std::min(want - f.size(), body.size() - at);
      f.append(body, at, n);
      at += n;
    }
    files.push_back(std::move(f));
  }
  const std::string dir = tc::fuzz::writeStore(s.width, s.height, s.tileW, s.tileH, files, rightCrcs, c.lat0, c.lon0);
  return tc::fuzz::guarded([&] {
    const tc::clipmap::Store store = tc::clipmap::Store::open(dir);
    const tc::clipmap::Manifest& m = store.manifest();
    std::vector<float> texels(size_t(m.tileW) * size_t(m.tileH));
    for (int l = 0; l < m.levelCount(); ++l) {
      const tc::clipmap::LevelInfo& li = m.levels[size_t(l)];
      for (int ty = 0; ty < li.tilesY; ++ty)
        for (int tx = 0; tx < li.tilesX; ++tx) {
          const tc::clipmap::TileStatus st = store.readTile(l, tx, ty, texels.data());
          if (rightCrcs) tc::fuzz::check(st == tc::clipmap::TileStatus::Ok, "a tile with its right CRC does not read");
        }
      for (const int64_t col : {int64_t(-1), int64_t(0), li.width - 1, li.width})
        for (const int64_t row : {int64_t(-1), int64_t(0), li.height - 1, li.height}) (void)store.cellHeight(l, col, row);
    }
    for (const double dLat : {-1.0, 0.0, 0.005, 0.02, 1.0})
      for (const double dLon : {-1.0, 0.0, 0.005, 0.02, 1.0}) {
        const double h = store.groundHeight({c.lat0 + dLat, c.lon0 + dLon});
        tc::fuzz::check(!std::isnan(h), "groundHeight is NaN");
      }
  });
}
