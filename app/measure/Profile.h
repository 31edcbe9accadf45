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
  double lengthM = 0;
  double minM = 0, maxM = 0;         ///< over the points with ground
  double ascentM = 0, descentM = 0;  ///< the sums of the rises and falls between points
  int nodata = 0;                    ///< points on nodata
};

/// `samples` >= 2 points equally spaced along the geodesic from `a` to `b`, both included.
std::vector<ProfilePoint> profile(const GroundModel& ground, const geo::LatLon& a, const geo::LatLon& b, int samples);
ProfileStats profileStats(const std::vector<ProfilePoint>& points);

}  // namespace tc::measure
