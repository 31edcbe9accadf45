#include "clipmap/Residency.h"

#include <algorithm>
#include <cmath>

namespace tc::clipmap {

LevelWindow centredWindow(const Manifest& m, int level, int size, double col, double row) {
  const double s = std::ldexp(1.0, level);
  const LevelInfo& li = m.levels[size_t(level)];
  // Clamped in double before the conversion: a far-off or NaN centre (an extreme camera) is no
  // undefined int conversion; windowAround clamps the window into the level anyway.
  auto tile = [](double t, int tiles) { return std::isnan(t) ? 0 : int(std::clamp(std::floor(t), -1.0, double(tiles))); };
  return windowAround(m, level, size, tile(col / s / m.tileW, li.tilesX), tile(row / s / m.tileH, li.tilesY));
}

LevelWindow windowAround(const Manifest& m, int level, int size, int ctx, int cty) {
  const LevelInfo& li = m.levels[size_t(level)];
  LevelWindow w;
  w.ax = std::min(size, li.tilesX);
  w.ay = std::min(size, li.tilesY);
  w.x0 = int(std::clamp(int64_t(ctx) - (w.ax - 1) / 2, int64_t(0), int64_t(li.tilesX - w.ax)));
  w.y0 = int(std::clamp(int64_t(cty) - (w.ay - 1) / 2, int64_t(0), int64_t(li.tilesY - w.ay)));
  return w;
}

void computeLowLevels(ResidencyPlan& plan, const std::function<bool(int, int, int)>& resident) {
  // Top-down over the windows, not per level-0 tile: after the levels above l are done, l_low
  // is uniform over each level-l tile's block of level-0 tiles, so a resident level-l tile whose
  // block still reads l + 1 lowers the whole block to l. Cost: the windows plus the blocks they
  // cover (a City-2 tile map has 134k entries; the per-entry walk took milliseconds a frame).
  const int top = int(plan.levels.size()) - 1;
  const int W = plan.tileMapW, H = plan.tileMapH;
  plan.lLow.assign(size_t(W) * size_t(H), uint8_t(std::max(top, 0)));
  for (int l = top - 1; l >= 0; --l) {
    const LevelWindow& w = plan.levels[size_t(l)];
    for (int ty = w.y0; ty < w.y0 + w.ay; ++ty)
      for (int tx = w.x0; tx < w.x0 + w.ax; ++tx) {
        // In int64: tx << l overflows int on a grid of 2^31 samples in tiles of 2.
        const int64_t bx0 = int64_t(tx) << l, by0 = int64_t(ty) << l;
        if (bx0 >= W || by0 >= H) continue;
        uint8_t* first = plan.lLow.data() + size_t(by0) * size_t(W) + size_t(bx0);
        if (*first != uint8_t(l + 1) || !resident(l, tx, ty)) continue;
        const int64_t bx1 = std::min(int64_t(tx + 1) << l, int64_t(W)), by1 = std::min(int64_t(ty + 1) << l, int64_t(H));
        for (int64_t y = by0; y < by1; ++y)
          std::fill_n(plan.lLow.data() + size_t(y) * size_t(W) + size_t(bx0), size_t(bx1 - bx0), uint8_t(l));
      }
  }
}

ResidencyPlan planResidency(const Manifest& m, int activeTiles, double centreCol, double centreRow,
                            const std::set<TileKey>& failed) {
  ResidencyPlan plan;
  plan.allResident = activeTiles <= 0 && failed.empty();
  int slot = 0;
  for (int l = 0; l < m.levelCount(); ++l) {
    const LevelInfo& li = m.levels[size_t(l)];
    LevelWindow w;
    if (activeTiles <= 0) {
      w.ax = li.tilesX;
      w.ay = li.tilesY;
    } else {
      w = centredWindow(m, l, activeTiles, centreCol, centreRow);
    }
    w.slotBase = slot;
    slot += w.ax * w.ay;
    plan.levels.push_back(w);
  }
  plan.slotCount = slot;
  plan.tileMapW = m.levels[0].tilesX;
  plan.tileMapH = m.levels[0].tilesY;
  // A failed tile counts as absent: the tile map then points at a coarser level there.
  computeLowLevels(plan, [&](int l, int tx, int ty) { return failed.count({l, tx, ty}) == 0; });
  return plan;
}

}  // namespace tc::clipmap
