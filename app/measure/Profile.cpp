#include "app/measure/Profile.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/GeodesicLine.hpp>

#include <algorithm>
#include <cmath>

namespace tc::measure {

namespace {

/// The mean radius of curvature sqrt(M N) of WGS 84 at a latitude (metres).
double meanRadiusM(double latDeg) {
  const double a = GeographicLib::Constants::WGS84_a(), f = GeographicLib::Constants::WGS84_f();
  const double e2 = f * (2 - f), s = std::sin(latDeg * M_PI / 180.0), w = 1 - e2 * s * s;
  return a * std::sqrt(1 - e2) / w;  // sqrt(M N) = a sqrt(1 - e2) / (1 - e2 sin^2)
}

}  // namespace

int samplesPerCell(const GroundModel& ground, const geo::LatLon& a, const geo::LatLon& b) {
  double length = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latDeg, a.lonDeg, b.latDeg, b.lonDeg, length);
  const double cell = std::min(ground.cellMetresAt(a), ground.cellMetresAt(b));
  return std::max(2, int(std::min(1e6, std::ceil(length / cell) + 1)));
}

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
  for (size_t i = 1; i < points.size(); ++i) {
    // Along the ground: the horizontal step at the samples' mean height (the ellipsoid's mean
    // radius of curvature there), and the rise; flat where a sample is nodata.
    const ProfilePoint &p = points[i - 1], &q = points[i];
    const double ds = q.distanceM - p.distanceM, dh = q.heightM - p.heightM;
    if (std::isnan(dh)) {
      s.surfaceM += ds;
      continue;
    }
    const double r = meanRadiusM(0.5 * (p.ll.latDeg + q.ll.latDeg));
    s.surfaceM += std::hypot(ds * (1 + 0.5 * (p.heightM + q.heightM) / r), dh);
  }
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

namespace tc::measure {

PathMeasure measurePath(const GroundModel& ground, const std::vector<geo::LatLon>& places) {
  PathMeasure m;
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  for (size_t i = 1; i < places.size(); ++i) {
    PathLeg leg;
    leg.from = places[i - 1];
    leg.to = places[i];
    double azi2 = 0;
    geod.Inverse(leg.from.latDeg, leg.from.lonDeg, leg.to.latDeg, leg.to.lonDeg, leg.geodesicM, leg.azimuthDeg, azi2);
    const std::vector<ProfilePoint> pts = profile(ground, leg.from, leg.to, samplesPerCell(ground, leg.from, leg.to));
    leg.surfaceM = profileStats(pts).surfaceM;
    leg.fromHeightM = pts.front().heightM;
    leg.toHeightM = pts.back().heightM;
    const size_t every = (pts.size() + 63) / 64;
    for (size_t k = 0; k < pts.size(); k += every) leg.line.push_back(pts[k]);
    if (leg.line.back().distanceM != pts.back().distanceM) leg.line.push_back(pts.back());
    m.geodesicM += leg.geodesicM;
    m.surfaceM += leg.surfaceM;
    m.legs.push_back(leg);
  }
  return m;
}

}  // namespace tc::measure
