#include "clipmap/Residency.h"

#include <algorithm>
#include <cmath>

namespace tc::clipmap {

LevelWindow centredWindow(const Manifest& m, int level, int size, double col, double row) {
  const LevelInfo& li = m.levels[size_t(level)];
  LevelWindow w;
  w.ax = std::min(size, li.tilesX);
  w.ay = std::min(size, li.tilesY);
  const double s = std::ldexp(1.0, level);
  const int ctx = int(std::floor(col / s / m.tileW)), cty = int(std::floor(row / s / m.tileH));
  w.x0 = std::clamp(ctx - (w.ax - 1) / 2, 0, li.tilesX - w.ax);
  w.y0 = std::clamp(cty - (w.ay - 1) / 2, 0, li.tilesY - w.ay);
  return w;
}

void computeLowLevels(ResidencyPlan& plan, const std::function<bool(int, int, int)>& resident) {
  const int top = int(plan.levels.size()) - 1;
  plan.lLow.assign(size_t(plan.tileMapW) * size_t(plan.tileMapH), 0);
  for (int ty = 0; ty < plan.tileMapH; ++ty)
    for (int tx = 0; tx < plan.tileMapW; ++tx) {
      int low = top;
      for (int l = top - 1; l >= 0; --l) {
        const int ltx = tx >> l, lty = ty >> l;
        if (!plan.levels[size_t(l)].contains(ltx, lty) || !resident(l, ltx, lty)) break;
        low = l;
      }
      plan.lLow[size_t(ty) * size_t(plan.tileMapW) + size_t(tx)] = uint8_t(low);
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
