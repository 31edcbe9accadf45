#include "app/render/GlobeFrame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <GeographicLib/Geocentric.hpp>

namespace tc::render {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

GlobeFrame globeFrame(const geo::Georef& georef, const geo::Camera& cam) {
  const geo::LatLon ll = georef.gridToGeo({cam.posGrid.x, cam.posGrid.y});
  const double lat = std::clamp(ll.latDeg, -90.0, 90.0) * kDegToRad, lon = ll.lonDeg * kDegToRad;
  GlobeFrame f;
  const GeographicLib::Geocentric& wgs = GeographicLib::Geocentric::WGS84();
  wgs.Forward(std::clamp(ll.latDeg, -90.0, 90.0), ll.lonDeg, cam.posGrid.z, f.posEcef.x, f.posEcef.y, f.posEcef.z);
  // East, north, up at (lat, lon); at a pole the limit along the camera's meridian.
  const glm::dvec3 e{-std::sin(lon), std::cos(lon), 0.0};
  const glm::dvec3 n{-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
  const glm::dvec3 u{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  auto toEcef = [&](const glm::dvec3& v) { return v.x * e + v.y * n + v.z * u; };
  f.rightEcef = toEcef(cam.right);
  f.upEcef = toEcef(cam.up);
  f.forwardEcef = toEcef(cam.forward);
  return f;
}

std::vector<double> globeBuffer(const geo::Georef& georef) {
  if (georef.crs().kind != geo::CrsKind::Geographic)
    throw std::invalid_argument("--earth globe needs a geographic store (this one is " + georef.crs().describe() + ")");
  const GeographicLib::Geocentric& wgs = GeographicLib::Geocentric::WGS84();
  const double a = wgs.EquatorialRadius(), f = wgs.Flattening(), e2 = f * (2 - f);
  const int64_t w = georef.width(), h = georef.height();
  std::vector<double> out;
  out.reserve(size_t(4 * (2 + w + 1 + h + 1)));
  out.insert(out.end(), {0, 0, 0, 0, a, a * (1 - f), e2, 0});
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
