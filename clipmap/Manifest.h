#pragma once
// The store manifest: what a tile store holds, as a line-based text file (docs/STORE.md).

#include <cstdint>
#include <string>
#include <vector>

#include "clipmap/Codec.h"
#include "geo/Georef.h"

namespace tc::clipmap {

constexpr int kStoreFormatVersion = 1;
constexpr const char* kManifestName = "manifest.txt";
/// A manifest's `source` and `crs-name` are at most this long (longer ones are cut on writing).
constexpr size_t kMaxManifestTextBytes = 4096;
/// Every record before the first `level` fits in this many bytes (Manifest::sizeLimit reads them).
constexpr uint64_t kManifestHeadBytes = 16384;
/// No manifest is longer (about 45 million tiles); a store that needs more is refused.
constexpr uint64_t kMaxManifestBytes = uint64_t(4) << 30;

struct LevelInfo {
  int64_t width = 0, height = 0;  ///< texels: ceil(W / 2^l) x ceil(H / 2^l)
  int tilesX = 0, tilesY = 0;
};

struct TileInfo {
  float minM = 0, maxM = 0;  ///< of the tile's valid texels; NaN if it has none
  uint32_t crc = 0;          ///< CRC-32 of the tile's raw bytes (decoded, with a codec)
  /// With a codec: where the encoded tile lies in its level file (raw: at its index).
  uint64_t offset = 0;
  uint32_t length = 0;
};

/// Smallest L whose top level fits one tile (L >= 1).
int levelCountFor(int64_t width, int64_t height, int tileW, int tileH);
LevelInfo levelInfoFor(int64_t width, int64_t height, int tileW, int tileH, int level);
/// What a texel is: a float32 height (max pyramid), or sRGB-encoded RGBA8 colour (colour layers:
/// parent = the average of its children in linear light, alpha = coverage). Both are 4 bytes.
enum class Texel { F32 = 0, Rgba8Srgb = 1 };
const char* toString(Texel t);

/// "level_03.f32" (heights) or "level_03.rgba" (colour)
std::string levelFileName(int level, Texel texel = Texel::F32);

struct Manifest {
  int version = kStoreFormatVersion;
  Texel texel = Texel::F32;  ///< a `texel` record only when not F32 (height stores are unchanged)
  Codec codec = Codec::Raw;  ///< a `codec` record only when not raw
  double codecMaxError = 0;  ///< lerc: each sample within this many metres of what was built (`codec lerc E`)
  std::string source;
  geo::Crs crs;
  geo::GeoTransform transform;
  int64_t width = 0, height = 0;
  int tileW = 512, tileH = 512;
  double hMinM = 0, hMaxM = 0;
  /// `vertical-datum geoid|ellipsoid` (absent in older stores: geoid)
  geo::HeightDatum datum = geo::HeightDatum::Geoid;
  /// Colour layers: `layer-role overlay` (a vector layer, drawn afresh per level: above the
  /// imagery in the default stack); absent = imagery.
  bool overlay = false;
  std::vector<LevelInfo> levels;
  std::vector<std::vector<TileInfo>> tiles;  ///< [level][ty * tilesX + tx]

  int levelCount() const { return int(levels.size()); }
  geo::Georef georef() const { return geo::Georef(crs, transform, width, height); }
  size_t tileBytes() const { return size_t(tileW) * size_t(tileH) * 4; }
  const TileInfo& tile(int level, int tx, int ty) const {
    return tiles[size_t(level)][size_t(ty) * size_t(levels[size_t(level)].tilesX) + size_t(tx)];
  }

  std::string serialize() const;
  /// Throws tc::Error "PATH: line N: problem" for anything malformed or inconsistent: every
  /// number range-checked, every record checked against the others (docs/STORE.md "Reading").
  /// Takes any bytes: nothing but tc::Error leaves it, and it allocates no more than the text's size.
  static Manifest parse(const std::string& path, const std::string& text);
  /// The most bytes a manifest can hold whose first kManifestHeadBytes (or fewer) are `head`:
  /// what its grid's level and tile records can take. Throws as parse for a bad head.
  static uint64_t sizeLimit(const std::string& path, const std::string& head);
};

}  // namespace tc::clipmap
