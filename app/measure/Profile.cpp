#include "app/measure/Profile.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>

#include <algorithm>
#include <cmath>

namespace tc::measure {

std::vector<ProfilePoint> profile(const GroundModel& ground, const geo::LatLon& a, const geo::LatLon& b, int samples) {
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  const GeographicLib::GeodesicLine line = geod.InverseLine(a.latDeg, a.lonDeg, b.latDeg, b.lonDeg);
  const double length = line.Distance();
  samples = std::max(samples, 2);
  std::vector<ProfilePoint> out(static_cast<size_t>(samples));
  for (int k = 0; k < samples; ++k) {
    ProfilePoint& p = out[size_t(k)];
    p.distanceM = k == samples - 1 ? length : length * double(k) / double(samples - 1);
    double lat, lon;
    line.Position(p.distanceM, lat, lon);
    if (k == 0) lat = a.latDeg, lon = a.lonDeg;  // the ends exactly as given
    if (k == samples - 1) lat = b.latDeg, lon = b.lonDeg;
    p.ll = {lat, lon};
    p.heightM = ground.storeHeightAt(p.ll);
  }
  return out;
}

ProfileStats profileStats(const std::vector<ProfilePoint>& points) {
  ProfileStats s;
  if (points.empty()) return s;
  s.lengthM = points.back().distanceM;
  s.minM = INFINITY;
  s.maxM = -INFINITY;
  double prev = NAN;
  for (const ProfilePoint& p : points) {
    if (std::isnan(p.heightM)) {
      ++s.nodata;
      continue;
    }
    s.minM = std::min(s.minM, p.heightM);
    s.maxM = std::max(s.maxM, p.heightM);
    if (!std::isnan(prev)) (p.heightM > prev ? s.ascentM : s.descentM) += std::abs(p.heightM - prev);
    prev = p.heightM;
  }
  return s;
}

}  // namespace tc::measure
