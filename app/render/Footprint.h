#pragma once
// Where a store lies on the earth, as the holes it makes in the coarser stores under it when
// several are cast together (StoreStack.h, shaders/holes.glsl): a hit of a coarser store inside
// a finer one's footprint does not count there.

#include <array>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "clipmap/Store.h"
#include "geo/Georef.h"

namespace tc::render {

struct Footprint {
  std::string name;       ///< the store's path, for messages
  bool geographic = false;  ///< edges on meridians and parallels (else on the grid's own lines)
  double west = 0, east = 0, north = 0, south = 0;  ///< degrees (geographic: exact; else the corners' bounds)
  std::array<geo::LatLon, 4> corner{};  ///< the grid's corners: north-west, north-east, south-east, south-west
  double cellMetres = 0;  ///< level-0 cell size at the store's reference latitude (sqrt of Rx Ry)
};

Footprint footprintOf(const clipmap::Store& store);

/// Whether geodetic point p lies in the footprint (its bounds for a projected store).
bool contains(const Footprint& f, geo::LatLon p);

/// The largest footprint's index (by area on the sphere; the coarsest at equal areas).
size_t largestFootprint(const std::vector<Footprint>& fs);
/// The finest footprint holding p (the smaller cell; at equal cells the later): -1 where none does.
int finestFootprintAt(const std::vector<Footprint>& fs, geo::LatLon p);

/// The hole's constraints on the globe (shaders/holes.glsl: w = 0 planes through the earth's
/// centre, w = +-1 latitude cones), 4 per hole: a geographic footprint wider than 180 degrees
/// makes two holes. Empty for a footprint that covers every longitude and both poles.
std::vector<glm::dvec4> globeHoleTerms(const Footprint& f);

/// The hole's constraints in the level-0 grid of `georef` (w = 2 half-planes through the
/// footprint's corners mapped into that grid), 4; empty where a corner lies beyond the grid's
/// CRS (a UTM zone seen from the other side of the earth: the hole cannot touch that store).
std::vector<glm::dvec4> gridHoleTerms(const Footprint& f, const geo::Georef& georef);

}  // namespace tc::render
