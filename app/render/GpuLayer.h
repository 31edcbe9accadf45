#pragma once
// One tiled layer of a store on the GPU — the heights or a colour layer, the same code for
// both: the texture array of toroidal slots (§3.1), the tile-map texture of l_low (§3.4), the
// upload ring (GlTileSink) every tile goes through, and what decides residency: a ClipmapCache
// when streaming, or a synchronous plan (planResidency) for a static render. The layers differ
// only in their texel format. GL thread only.

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "app/render/GlObjects.h"
#include "app/render/ShaderParams.h"
#include "clipmap/ClipmapCache.h"
#include "clipmap/Residency.h"
#include "clipmap/Store.h"

namespace tc::render {

class GlTileSink;

/// How a layer's 4-byte texels live on the GPU.
struct TexelFormat {
  GLenum internalFormat;  ///< of the texture array: GL_R32F heights, GL_SRGB8_ALPHA8 colour
  GLenum format, type;    ///< how a tile's texels are given: GL_RED/GL_FLOAT, GL_RGBA/GL_UNSIGNED_BYTE
};
/// The format for a store's texel kind.
TexelFormat texelFormatFor(clipmap::Texel t);

class GpuLayer {
 public:
  /// Creates the tile map; the array comes with stream() or the first makeResident().
  /// uploadThreads: threads copying a frame's tiles into the ring (the GL thread included).
  GpuLayer(const clipmap::Store& store, TexelFormat format, int uploadThreads);
  ~GpuLayer();  ///< stops the cache's readers first, then the ring
  GpuLayer(const GpuLayer&) = delete;
  GpuLayer& operator=(const GpuLayer&) = delete;

  /// Streaming: fixed slots for cfg's active areas, filled by a ClipmapCache through the ring.
  /// tc::Error (ending in `hint`) where the GPU has too few array layers for them.
  void stream(const clipmap::ClipmapConfig& cfg, const std::string& hint);
  /// Streaming, once per frame: move the areas to (col, row) in this layer's level-0 texels,
  /// take finished reads, upload within the budget, refresh the tile map.
  clipmap::FrameStats update(double col, double row);
  /// Static: make planResidency(activeTiles, col, row) resident now (0 = every tile), reading
  /// on this thread; a damaged tile is logged once and planned around (a coarser level shows
  /// there). Only tiles a slot does not hold yet are read.
  void makeResident(int activeTiles, double col, double row, const std::string& hint);
  /// Static: every tile resident (a colour layer under a still).
  void fillAll(const std::string& hint) { makeResident(0, 0, 0, hint); }

  /// This layer's part of the shader parameters (grid, tiles, per-level sizes and slots).
  void fillParams(LayerParams& p) const;
  /// Binds the array to texture unit `unit` and the tile map to `unit + 1`.
  void bind(GLuint unit) const { bind(unit, unit + 1); }
  /// Binds the array to `arrayUnit` and the tile map to `mapUnit`.
  void bind(GLuint arrayUnit, GLuint mapUnit) const;
  /// GPU memory of the texture array and the tile map (bytes; the upload ring not counted).
  uint64_t gpuBytes() const;

  const clipmap::Store& store() const { return store_; }
  /// The residency now: the cache's when streaming, else the last static plan.
  const clipmap::ResidencyPlan& plan() const { return cache_ ? cache_->plan() : plan_; }
  const clipmap::ClipmapCache* cache() const { return cache_.get(); }
  /// Static renders' damaged tiles (streaming: cache()->failedTiles()).
  const std::set<clipmap::TileKey>& failedTiles() const { return failed_; }
  uint64_t bytesUploaded() const { return bytesUploaded_; }

 private:
  /// A texture array of `slots` layers and its upload ring (`perFrame` bytes a frame at most).
  void allocate(int slots, uint64_t perFrame, const std::string& need, const std::string& hint);
  bool readSlots(const clipmap::ResidencyPlan& plan);  ///< false: a new damaged tile, re-plan

  const clipmap::Store& store_;
  TexelFormat format_;
  int uploadThreads_;
  GlTexture array_, tileMap_;
  std::unique_ptr<GlTileSink> sink_;
  std::unique_ptr<clipmap::ClipmapCache> cache_;
  clipmap::ResidencyPlan plan_;            ///< static
  std::vector<clipmap::TileKey> slotKey_;  ///< static: what each slot holds; level -1 = empty
  std::set<clipmap::TileKey> failed_;      ///< static
  uint64_t bytesUploaded_ = 0;
  int slots_ = 0;  ///< array layers allocated
};

}  // namespace tc::render
