#pragma once
// Which tiles of each level are resident in VRAM, where they sit in the texture array
// (toroidal slots), and the tile map of l_low (§3.1, §3.4). No GL: the render library uploads
// what this plan says.

#include <cstdint>
#include <functional>
#include <set>
#include <tuple>
#include <vector>

#include "clipmap/Manifest.h"

namespace tc::clipmap {

struct LevelWindow {
  int x0 = 0, y0 = 0;  ///< first resident tile (inclusive)
  int ax = 1, ay = 1;  ///< active area in tiles (the toroidal modulus)
  int slotBase = 0;    ///< first texture-array slot of this level
  bool contains(int tx, int ty) const { return tx >= x0 && tx < x0 + ax && ty >= y0 && ty < y0 + ay; }
  /// Toroidal slot: base + (ty mod ay) * ax + (tx mod ax).
  int slot(int tx, int ty) const { return slotBase + (ty % ay) * ax + (tx % ax); }
};

struct ResidencyPlan {
  std::vector<LevelWindow> levels;
  int slotCount = 0;
  int tileMapW = 0, tileMapH = 0;  ///< level-0 tiles across and down
  std::vector<uint8_t> lLow;       ///< [ty0 * tileMapW + tx0]
  bool allResident = false;
};

using TileKey = std::tuple<int, int, int>;  // level, tx, ty

/// An area of at most size x size tiles of `level` centred on level-0 sample (col, row), clamped
/// into the level (slotBase 0).
LevelWindow centredWindow(const Manifest& m, int level, int size, double col, double row);
/// An area of at most size x size tiles of `level` around centre tile (ctx, cty), clamped into
/// the level (slotBase 0). centredWindow = windowAround the tile under (col, row).
LevelWindow windowAround(const Manifest& m, int level, int size, int ctx, int cty);

/// Fills plan.lLow: per level-0 tile the lowest level l whose covering tile, and that of every
/// coarser level, is inside plan.levels' windows and `resident(l, tx, ty)` (the top level always
/// counts: its one tile is loaded before anything is drawn).
void computeLowLevels(ResidencyPlan& plan, const std::function<bool(int, int, int)>& resident);

/// activeTiles <= 0: every tile of every level resident. Otherwise an active area of at most
/// activeTiles x activeTiles per level centred on the level-0 sample (centreCol, centreRow).
/// Tiles in `failed` are treated as absent: the tile map then points at a coarser level there.
ResidencyPlan planResidency(const Manifest& m, int activeTiles, double centreCol, double centreRow,
                            const std::set<TileKey>& failed = {});

}  // namespace tc::clipmap
