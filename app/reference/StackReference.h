#pragma once
// Independent CPU reference for several stores cast together (render::StoreStack), written from
// the definition of the composite surface rather than from the shader (shaders/holes.glsl):
//
//   The composite ground at a geodetic position is the level-0 cell height (the cell holding the
//   point: flat-topped boxes) of the finest store whose grid holds the point and has data there
//   (its nodata is the next store's ground; no store's: no ground): the smallest level-0 cell
//   (sqrt of the metres per column and per row at the grid's reference latitude), at equal cells
//   the later store. Store heights are heights above the WGS84 ellipsoid.
//
// A ray (ECEF, double) is marched from the camera in steps, each point turned into geodetic
// coordinates (geo::geodeticFromEcef); the first point under the composite ground is the hit,
// refined by bisection between it and the sample before. Steps: far above the ground they are
// safe skips (geodetic height is 1-Lipschitz along the ray, and the ground within a radius is
// bounded by block maxima of the stores' level-0 heights, computed here from level 0); near the
// ground a fraction of the level-0 cell of the finest store near the point. A ray above every
// store's highest cell and rising can never come down (geodetic height is convex along a line
// outside the ellipsoid): a miss. Boxes the ray clips within less than one step are missed:
// a sampler, not an exact caster (CpuRayCaster.h, GlobeCaster.h are the exact ones for one store).
//
// No GL, no tc_render. Any thread may call the const members at once.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "clipmap/Store.h"
#include "geo/Georef.h"
#include "geo/Globe.h"

namespace tc::reference {

struct StackMarch {
  /// Near the ground: the step as a fraction of the smaller side (metres) of the level-0 cell of
  /// the finest store at, or within that step of, the point.
  double stepFraction = 0.03125;
  double maxDistanceM = 5.0e6;  ///< a ray that has not hit by then misses
  int maxSteps = 1000000;       ///< the same (a guard)
  /// The rule reversed (the COARSEST store owns the ground): for tests that must see their
  /// comparison fail.
  bool coarsestWins = false;
};

struct StackHit {
  bool hit = false;
  double t = 0;                                ///< metres along the unit ECEF ray
  double latDeg = 0, lonDeg = 0, heightM = 0;  ///< the hit point (geodetic height of the ray there)
  double groundM = 0;                          ///< the composite ground there
  int store = -1;                              ///< whose ground (index into the stores given)
  int steps = 0;                               ///< march samples (bisection not counted)
};

class StackReference {
 public:
  /// Reads every store's level 0 (throws tc::Error for a damaged tile). The stores need not
  /// outlive this.
  explicit StackReference(const std::vector<const clipmap::Store*>& stores);
  ~StackReference();
  StackReference(StackReference&&) noexcept;
  StackReference& operator=(StackReference&&) noexcept;

  size_t size() const;
  /// Level-0 cell size (metres, sqrt of Rx Ry at the grid's reference latitude): the rule's key.
  double cellMetres(size_t store) const;
  /// Sides (east, north) of store's level-0 cell at latitude latDeg, metres.
  glm::dvec2 cellSidesM(size_t store, double latDeg) const;

  struct Ground {
    int store = -1;  ///< the store owning the point; -1 where no grid holds it
    double heightM = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no ground (nodata, or no store)
  };
  Ground groundAt(geo::LatLon p, bool coarsestWins = false) const;

  StackHit castRay(glm::dvec3 originEcef, glm::dvec3 unitDirEcef, const StackMarch& march = {}) const;
  /// The ray through pixel centre (px + 0.5, py + 0.5) of cam (py = 0 the top row).
  StackHit castPixel(const geo::GlobeCamera& cam, int px, int py, const StackMarch& march = {}) const;

  struct Layer;

 private:
  double stepAt(const geo::Geodetic& g, const StackMarch& march) const;
  std::vector<std::unique_ptr<Layer>> layers_;
  double hMaxAll_ = -std::numeric_limits<double>::infinity();
  double minStep_ = 0;  ///< the near-ground step's floor (metres)
};

}  // namespace tc::reference
