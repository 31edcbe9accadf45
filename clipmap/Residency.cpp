#include "clipmap/Residency.h"

#include <algorithm>
#include <cmath>

namespace tc::clipmap {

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
      w.ax = std::min(activeTiles, li.tilesX);
      w.ay = std::min(activeTiles, li.tilesY);
      const double s = std::ldexp(1.0, l);
      const int ctx = int(std::floor(centreCol / s / m.tileW));
      const int cty = int(std::floor(centreRow / s / m.tileH));
      w.x0 = std::clamp(ctx - (w.ax - 1) / 2, 0, li.tilesX - w.ax);
      w.y0 = std::clamp(cty - (w.ay - 1) / 2, 0, li.tilesY - w.ay);
    }
    w.slotBase = slot;
    slot += w.ax * w.ay;
    plan.levels.push_back(w);
  }
  plan.slotCount = slot;
  plan.tileMapW = m.levels[0].tilesX;
  plan.tileMapH = m.levels[0].tilesY;
  plan.lLow.assign(size_t(plan.tileMapW) * size_t(plan.tileMapH), 0);
  const int top = m.levelCount() - 1;
  for (int ty = 0; ty < plan.tileMapH; ++ty)
    for (int tx = 0; tx < plan.tileMapW; ++tx) {
      // Lowest level with it and every coarser level resident here. The top tile is always
      // resident (a failed top tile leaves nothing to render and is reported by the caller).
      int low = top;
      for (int l = top - 1; l >= 0; --l) {
        const int ltx = tx >> l, lty = ty >> l;
        if (!plan.levels[size_t(l)].contains(ltx, lty) || failed.count({l, ltx, lty})) break;
        low = l;
      }
      plan.lLow[size_t(ty) * size_t(plan.tileMapW) + size_t(tx)] = uint8_t(low);
    }
  return plan;
}

}  // namespace tc::clipmap
