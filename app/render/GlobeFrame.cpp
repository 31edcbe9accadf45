#include "app/render/GlobeFrame.h"

#include <algorithm>
#include <cmath>

#include "geo/Error.h"
#include "geo/Globe.h"

namespace tc::render {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

GlobeFrame globeFrame(const geo::Georef& georef, const geo::Camera& cam) {
  const geo::LatLon ll = georef.gridToGeo({cam.posGrid.x, cam.posGrid.y});
  const double latDeg = std::clamp(ll.latDeg, -90.0, 90.0);
  // The local axes (x east, y north, z up) in the ENU basis at the camera (geo/Globe.h: at a
  // pole the limit along the camera's meridian), as geo::makeGlobeCamera composes them.
  const geo::EnuBasis enu = geo::enuBasis(latDeg, ll.lonDeg);
  auto toEcef = [&](const glm::dvec3& v) { return v.x * enu.east + v.y * enu.north + v.z * enu.up; };
  GlobeFrame f;
  f.posEcef = geo::ecefFromGeodetic(latDeg, ll.lonDeg, cam.posGrid.z);
  f.rightEcef = toEcef(cam.right);
  f.upEcef = toEcef(cam.up);
  f.forwardEcef = toEcef(cam.forward);
  return f;
}

std::vector<double> globeBuffer(const geo::Georef& georef) {
  if (georef.crs().kind != geo::CrsKind::Geographic)
    throw Error("--earth globe: needs a geographic store (this one is " + georef.crs().describe() +
                "); use --earth flat");
  const double a = geo::wgs84EquatorialRadiusM(), b = geo::wgs84PolarRadiusM(), e2 = geo::wgs84EccentricitySq();
  const int64_t w = georef.width(), h = georef.height();
  std::vector<double> out;
  out.reserve(size_t(4 * (2 + w + 1 + h + 1)));
  out.insert(out.end(), {0, 0, 0, 0, a, b, e2, 0});
  const geo::GeoTransform& gt = georef.transform();
  for (int64_t i = 0; i <= w; ++i) {
    const double lon = (gt.x0 + double(i) * gt.dx) * kDegToRad;
    out.insert(out.end(), {std::sin(lon), std::cos(lon), 0, 0});
  }
  for (int64_t j = 0; j <= h; ++j) {
    const double latDeg = std::clamp(gt.y0 + double(j) * gt.dy, -90.0, 90.0), lat = latDeg * kDegToRad;
    const double s = std::sin(lat), nRadius = a / std::sqrt(1 - e2 * s * s);
    out.insert(out.end(), {latDeg == 90 ? 1.0 : latDeg == -90 ? -1.0 : s, std::cos(lat), nRadius, 0});
  }
  return out;
}

}  // namespace tc::render
