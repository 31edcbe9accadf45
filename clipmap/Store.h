#pragma once
// Read access to an on-disk tile store. Any tile is read on its own (pread at a fixed offset) and
// checked against the manifest's CRC. readTile may be called from several threads at once.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "clipmap/Manifest.h"
#include "geo/Georef.h"

namespace tc::clipmap {

enum class TileStatus { Ok, Unreadable, ChecksumMismatch };
const char* toString(TileStatus s);

class Store {
 public:
  /// Opens and validates dir (manifest, level files of the expected sizes) as a store of `texel`s:
  /// heights unless told otherwise, so that a colour layer given as a height store is refused.
  /// Throws tc::Error "DIR: problem" if it is not a complete store of that kind.
  static Store open(const std::string& dir, Texel texel = Texel::F32);

  Store(Store&&) noexcept;
  Store& operator=(Store&&) noexcept;
  ~Store();

  const Manifest& manifest() const { return manifest_; }
  const std::string& path() const { return dir_; }
  /// Bytes of the manifest and all level files.
  uint64_t bytesOnDisk() const { return bytesOnDisk_; }

  /// Reads tile (tx, ty) of level into dst (tileW * tileH floats, row-major, NaN = nodata).
  TileStatus readTile(int level, int tx, int ty, float* dst) const;
  /// Every cell of a level (float32 heights; f32 stores only), row-major, width x height, NaN =
  /// nodata. Throws tc::Error "DIR: tile L/X/Y: STATUS (rebuild ...)" for a damaged tile.
  std::vector<float> readLevel(int level) const;
  /// The same for a colour layer (rgba8-srgb texels): one uint32 a texel (its bytes R, G, B, A
  /// in memory order), 0 (transparent) beyond the grid's last tile.
  std::vector<uint32_t> readLevelRgba8(int level) const;
  /// The height of level-`level` cell (col, row) in metres (reads its tile); NaN for nodata, a
  /// damaged tile or a cell outside the level. The last few tiles read this way are kept: the
  /// viewer asks under its camera every frame.
  float cellHeight(int level, int64_t col, int64_t row) const;
  /// The level-0 height (metres) under a place; the data's minimum outside the grid or for nodata.
  double groundHeight(const geo::LatLon& ll) const;
  /// Whether a place is on the level-0 grid's closed extent (a global store's poles, a regional
  /// one's east and south edges included).
  bool holds(const geo::LatLon& ll) const;
  /// The level-0 grid's georeference, made once when the store opens.
  const geo::Georef& georef() const;
  /// A place (goto) as a grid point on the ground, z = height x heightScale; throws tc::Error
  /// "WHAT: PLACE is outside STORE" when the grid does not hold it.
  glm::dvec3 placeOnGround(const geo::LatLon& ll, double heightScale, const std::string& what) const;

 private:
  struct PointCache;
  Store();
  /// ll's level-0 grid position (-1, -1 where it has none) and whether it is on the closed extent.
  bool gridOf(const geo::LatLon& ll, glm::dvec2& g) const;
  /// groundHeight at a grid position.
  double groundHeightAt(glm::dvec2 g) const;
  template <class T>
  std::vector<T> readLevelAs(int level, T fill) const;
  std::string dir_;
  Manifest manifest_;
  std::vector<int> fds_;
  uint64_t bytesOnDisk_ = 0;
  std::unique_ptr<PointCache> points_;
};

}  // namespace tc::clipmap
