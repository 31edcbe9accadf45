#pragma once
// The host side of the clipmap (§3.1, §3.4): per level an active area of tiles in VRAM
// (toroidal texture-array slots), a larger clip area in RAM, the rest on disk. The render thread
// calls update() once per frame with the clip centre; reads run on worker threads (TileLoader)
// and uploads go through an UploadSink, coarsest level first and within a per-frame byte budget,
// so a frame never waits for the disk: the tile map (l_low) always describes what is resident.
// No GL here: the render library implements the sink, the tests a counting fake.
//
// Tile states (the render thread owns every change): absent (on disk), Loading (queued or being
// read), InRam, Resident (in its slot; its RAM copy is kept while it is in the clip area),
// Failed (unreadable or checksum mismatch: logged once, never retried, a coarser level is used).

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "clipmap/Residency.h"
#include "clipmap/Store.h"
#include "clipmap/TileLoader.h"

namespace tc::clipmap {

enum class TileState { Absent, Loading, InRam, Resident, Failed };
const char* toString(TileState s);

/// Receives the GPU side of residency changes. Render thread only.
class UploadSink {
 public:
  virtual ~UploadSink() = default;
  /// Copy tileW * tileH texels into texture-array slot `slot` (it was free or just released).
  virtual void uploadTile(int slot, const TileKey& key, const float* texels) = 0;
  /// The slot's tile left the active area; nothing references it any more.
  virtual void releaseSlot(int slot) = 0;
  /// l_low per level-0 tile changed (row-major, tilesX0 x tilesY0).
  virtual void updateTileMap(const std::vector<uint8_t>& lLow) = 0;
  /// The frame's uploads are all issued: a sink that batched them (texels stay valid until this
  /// returns) must complete them now, before updateTileMap and before anything is drawn.
  virtual void flush() {}
};

struct ClipmapConfig {
  int activeTiles = 5;                      ///< active area per level, tiles per side (VRAM)
  int clipTiles = 7;                        ///< clip area per level, tiles per side (RAM), >= active
  uint64_t ramBudgetBytes = 0;              ///< 0 = unchecked
  uint64_t vramBudgetBytes = 0;             ///< 0 = unchecked (tiles and tile map only)
  uint64_t uploadBytesPerFrame = 8u << 20;  ///< at least one tile per frame is always allowed
  int workers = 2;
  /// When reads complete: as the workers finish them (real I/O), or the deterministic frame
  /// model (TileLoader.h) that `bench` flights use so that runs load the same tiles per frame.
  LoadModel load;
  /// How far (in tiles) the clip centre may leave its level's centre tile before the areas
  /// move: hysteresis, so a centre that wavers on a tile border does not evict and reload a
  /// row of tiles each frame. 0 = the areas always follow the centre tile.
  double hysteresisTiles = 0.25;
};

struct FrameStats {
  int tilesLoaded = 0;  ///< results accepted into RAM this frame
  int tilesUploaded = 0;
  uint64_t bytesUploaded = 0;
  int staleDropped = 0;  ///< results for tiles no longer wanted
  int cancelled = 0;     ///< queued requests withdrawn because the clip area moved on
  int evicted = 0;       ///< tiles dropped from RAM (left the clip area)
  int failedNew = 0;
  bool tileMapChanged = false;
  size_t pending = 0;  ///< loads queued or in flight after this frame
};

class ClipmapCache {
 public:
  /// Checks the budgets (tc::Error with what the areas need), then loads and uploads the top
  /// tile synchronously so that every place has a resident level before the first frame.
  ClipmapCache(const Store& store, const ClipmapConfig& config, UploadSink& sink);
  ~ClipmapCache();  ///< releases every slot through the sink, stops the workers
  ClipmapCache(const ClipmapCache&) = delete;
  ClipmapCache& operator=(const ClipmapCache&) = delete;

  /// Render thread, once per frame: move the areas to the clip centre (level-0 col, row),
  /// take finished reads, queue new ones, upload within the byte budget, refresh the tile map.
  FrameStats update(double centreCol, double centreRow);

  /// Windows (x0, y0 = the active area), slot bases, and the current l_low tile map.
  const ResidencyPlan& plan() const { return plan_; }
  int slotCount() const { return plan_.slotCount; }
  /// The first frame's clip centre (§3.3) when no centre hit exists yet: a coarse CPU cast of
  /// ray o + t d (grid units, z in scaled metres) against the top level's boxes, which are always
  /// in RAM. Returns false if the ray misses them.
  bool coarseCast(const double o[3], const double d[3], double heightScale, double& col, double& row) const;
  /// l_low at level-0 sample (col, row).
  int lowLevelAt(double col, double row) const;
  TileState state(const TileKey& key) const;
  size_t tilesInRam() const;
  size_t tilesResident() const;
  const std::set<TileKey>& failedTiles() const { return failed_; }
  uint64_t ramBytesNeeded() const { return ramNeeded_; }
  uint64_t vramBytesNeeded() const { return vramNeeded_; }

 private:
  struct Entry {
    TileState state = TileState::Absent;
    uint64_t generation = 0;
    std::shared_ptr<std::vector<float>> texels;
  };
  static uint64_t pack(const TileKey& k);
  void markFailed(const TileKey& key, TileStatus st, FrameStats& fs);
  void rebuildTileMap();

  const Store& store_;
  ClipmapConfig cfg_;
  UploadSink& sink_;
  std::unique_ptr<TileLoader> loader_;
  ResidencyPlan plan_;
  std::vector<LevelWindow> clip_;                ///< clip areas (slotBase unused)
  std::vector<std::pair<int, int>> centreTile_;  ///< per level, the areas' centre tile (with hysteresis)
  std::unordered_map<uint64_t, Entry> entries_;
  std::vector<TileKey> slotOwner_;  ///< level -1 = free
  std::set<TileKey> failed_;
  std::shared_ptr<std::vector<float>> top_;  ///< the top tile's texels
  uint64_t nextGeneration_ = 1;
  uint64_t ramNeeded_ = 0, vramNeeded_ = 0;
};

}  // namespace tc::clipmap
