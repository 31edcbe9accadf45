#pragma once
// Line of sight over a store's terrain (issue 16): is the straight line between two points above
// the ground all the way? The line is straight in ECEF (no refraction), so the earth's curvature
// is exact; the ground is the level-0 surface the renderer refines to: heights bilinear between
// the cell centres (nodata cells are no ground), taken as heights above the ellipsoid as the
// globe caster takes them. Any CRS the store has.

#include <cstdint>

#include "app/measure/Ground.h"

namespace tc::measure {

struct SightEnd {
  geo::LatLon ll;
  double heightM = 0;  ///< above the ellipsoid
};

struct SightResult {
  bool visible = true;
  double distanceM = 0;  ///< the straight line's length
  double geodesicM = 0;  ///< the geodesic between the two places on the ellipsoid (GeographicLib)
  /// Blocked: where the line first meets the ground, and how far from the observer (along the line).
  geo::LatLon blockLL;
  double blockAlongM = 0, blockHeightM = 0;
  /// Visible: the line's lowest clearance over the ground, a level-0 cell or more from either end
  /// (everywhere on a line shorter than two cells), and where (+inf: no ground under the line).
  double minClearanceM = 0, minClearanceAlongM = 0;
  geo::LatLon minClearanceLL;
  int64_t samples = 0;
};

/// The standard atmosphere's refraction coefficient for visible light (gdal_viewshed's default
/// curvature coefficient 0.85714 is 1 minus it): light bends towards the ground along an arc of
/// radius R / k, k times the earth's curvature.
inline constexpr double kStandardRefraction = 1.0 / 7.0;

/// Samples per level-0 cell along the line (each crossing then bisected to a millimetre).
inline constexpr int kSightSamplesPerCell = 16;

/// The line of sight from `from` to `to`: sampled every 1/16 of the smaller level-0 cell side at
/// either end and where it crosses a patch edge of the bilinear ground (a kink), the clearance
/// minimised (golden section) on each stretch that comes within 0.5 m of the ground, the first
/// crossing bisected to 1 mm: exact to about a millimetre. With `refraction` k > 0 the sight
/// line is the arc that bends towards the ground with k times the earth's mean curvature
/// (1 / 6,371,008.8 m): it rises above the straight line by k x (L - x) / 2R at x metres from the
/// observer, L the line's length. The target's own point (the
/// last millimetre) does not block it: a target on the ground is visible unless the ground
/// between rises over the line, or it sits on a slope facing away.
SightResult lineOfSight(const GroundModel& ground, const SightEnd& from, const SightEnd& to, double refraction = 0);

}  // namespace tc::measure
