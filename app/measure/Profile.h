#pragma once
// An elevation profile (issue 16): the ground's heights along the geodesic between two places
// (GeographicLib), in the store's own heights (above the geoid where `terracast info` says so),
// from level 0 bilinear between cell centres (Ground.h).

#include <vector>

#include "app/measure/Ground.h"

namespace tc::measure {

struct ProfilePoint {
  double distanceM = 0;  ///< along the geodesic from the start
  geo::LatLon ll;
  double heightM = 0;  ///< NaN on nodata
};

struct ProfileStats {
  double lengthM = 0;   ///< along the geodesic (on the ellipsoid)
  double surfaceM = 0;  ///< along the ground: the 3D length of the polyline through the samples (nodata: flat)
  double minM = 0, maxM = 0;         ///< over the points with ground
  double ascentM = 0, descentM = 0;  ///< the sums of the rises and falls between points
  int nodata = 0;                    ///< points on nodata
};

/// The samples a profile from `a` to `b` takes by default: one per level-0 cell along the way
/// (the smaller cell side at either end), both ends included, at most a million.
int samplesPerCell(const GroundModel& ground, const geo::LatLon& a, const geo::LatLon& b);
/// `samples` >= 2 points equally spaced along the geodesic from `a` to `b`, both included.
std::vector<ProfilePoint> profile(const GroundModel& ground, const geo::LatLon& a, const geo::LatLon& b, int samples);
ProfileStats profileStats(const std::vector<ProfilePoint>& points);

/// A measured path (the viewer's measuring tool, issue 16): legs between picked places, each
/// along the geodesic (GeographicLib) and along the ground (a profile with a sample per level-0
/// cell: its surfaceM).
struct PathLeg {
  geo::LatLon from, to;
  double geodesicM = 0, surfaceM = 0;
  double azimuthDeg = 0;                  ///< at `from`, clockwise from north
  double fromHeightM = 0, toHeightM = 0;  ///< the store's heights (NaN on nodata)
  std::vector<ProfilePoint> line;         ///< up to 65 of the profile's samples, both ends included: to draw the leg
};
struct PathMeasure {
  std::vector<PathLeg> legs;
  double geodesicM = 0, surfaceM = 0;  ///< the legs' sums
};
PathMeasure measurePath(const GroundModel& ground, const std::vector<geo::LatLon>& places);

}  // namespace tc::measure
