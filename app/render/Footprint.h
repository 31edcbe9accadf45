#pragma once
// Where a store lies on the earth, as the holes it makes in the coarser stores under it when
// several are cast together (StoreStack.h, shaders/holes.glsl): a hit of a coarser store inside
// a finer one's footprint does not count there.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "clipmap/Store.h"
#include "geo/Georef.h"

namespace tc::render {

/// Where a store has data within its grid: one bit per cell of level `level` (set where any
/// level-0 sample under the cell is valid: the max pyramid's cell is not nodata), row-major,
/// 32 cells a word; the coarsest level no wider or taller than 1024 cells. Null in a
/// Footprint: data everywhere.
struct Coverage {
  int level = 0, width = 0, height = 0;
  std::vector<uint32_t> bits;
  bool at(int64_t col, int64_t row) const {  ///< level-`level` cell
    if (col < 0 || row < 0 || col >= width || row >= height) return false;
    const size_t i = size_t(row) * size_t(width) + size_t(col);
    return (bits[i >> 5] >> (i & 31)) & 1u;
  }
};

struct Footprint {
  std::string name;       ///< the store's path, for messages
  bool geographic = false;  ///< edges on meridians and parallels (else on the grid's own lines)
  double west = 0, east = 0, north = 0, south = 0;  ///< degrees (geographic: exact; else the corners' bounds)
  std::array<geo::LatLon, 4> corner{};  ///< the grid's corners: north-west, north-east, south-east, south-west
  double cellMetres = 0;  ///< level-0 cell size at the store's reference latitude (sqrt of Rx Ry)
  int64_t width = 0, height = 0;  ///< the level-0 grid
  /// Where it has data (null: everywhere): a hole in a coarser store is only where this store
  /// has ground, so that its nodata shows the coarser store.
  std::shared_ptr<const Coverage> coverage;
};

/// Its geometry (coverage stays null: coverageOf reads tiles, and only a store that makes holes
/// needs it).
Footprint footprintOf(const clipmap::Store& store);
/// Where the store has data (Coverage; null where it has data everywhere): reads the tiles of
/// its coarsest level no wider or taller than 1024 cells.
std::shared_ptr<const Coverage> coverageOf(const clipmap::Store& store);

/// Whether geodetic point p lies in the footprint (its bounds for a projected store).
bool contains(const Footprint& f, geo::LatLon p);

/// The largest footprint's index (by area on the sphere; the coarsest at equal areas).
size_t largestFootprint(const std::vector<Footprint>& fs);
/// The finest footprint holding p (the smaller cell; at equal cells the later): -1 where none does.
int finestFootprintAt(const std::vector<Footprint>& fs, geo::LatLon p);

/// The hole's constraints on the globe (shaders/holes.glsl: w = 0 planes through the earth's
/// centre, w = +-1 latitude cones), 4 per hole, in the order north, east, south, west edge of
/// the grid: a geographic footprint wider than 180 degrees makes two holes. Empty for a
/// footprint that covers every longitude and both poles.
std::vector<glm::dvec4> globeHoleTerms(const Footprint& f);

/// holes.glsl's coverage lookup of each hole that globeHoleTerms (globe) or gridHoleTerms makes
/// of f, two dvec4 a hole: (first word of its bits in the masks buffer, or -1 for none; width,
/// height, 2^level) and (first level-0 column the hole covers, its columns, the rows, 0).
/// `wordOffset`: where f's Coverage bits start in the masks buffer.
std::vector<glm::dvec4> holeCoverageTerms(const Footprint& f, bool globe, size_t holes, int64_t wordOffset);

/// The hole's constraints in the level-0 grid of `georef` (w = 2 half-planes through the
/// footprint's corners mapped into that grid; north, east, south, west), 4; empty where a corner lies beyond the grid's
/// CRS (a UTM zone seen from the other side of the earth: the hole cannot touch that store).
std::vector<glm::dvec4> gridHoleTerms(const Footprint& f, const geo::Georef& georef);

}  // namespace tc::render
