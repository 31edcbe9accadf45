#include "geo/Georef.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Math.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tc::geo {

std::string Crs::describe() const {
  switch (kind) {
    case CrsKind::Geographic:
      return "EPSG:4326 (WGS 84 geographic)";
    case CrsKind::Utm:
      return "UTM " + std::to_string(zone) + (north ? "N" : "S");
    case CrsKind::Ups:
      return std::string("UPS ") + (north ? "N" : "S");
  }
  return "?";
}

Crs Crs::utm(int zone, bool north, std::string name) {
  Crs c;
  c.kind = CrsKind::Utm;
  c.zone = zone;
  c.north = north;
  c.epsg = (north ? 32600 : 32700) + zone;
  c.name = std::move(name);
  return c;
}

Georef::Georef(Crs crs, GeoTransform gt, int64_t width, int64_t height)
    : crs_(std::move(crs)), gt_(gt), width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("empty grid");
  if (!(gt.dx > 0) || !(gt.dy < 0) || !std::isfinite(gt.x0) || !std::isfinite(gt.y0))
    throw std::invalid_argument("geotransform is not north-up with positive pixel size");
  if (crs_.kind == CrsKind::Geographic) {
    const auto& e = GeographicLib::Ellipsoid::WGS84();
    const double spanLon = gt.dx * double(width);
    wraps_ = spanLon >= 359.999;
    const double degToRad = GeographicLib::Math::pi() / 180.0;
    if (wraps_) {
      // Global grid: the equator's circumference across, the mean meridian down (table 1 of the
      // paper: ~40,075 km x ~20,000 km).
      refLatDeg_ = 0;
      rx_ = e.EquatorialRadius() * degToRad * gt.dx;
      ry_ = e.QuarterMeridian() / 90.0 * -gt.dy;
    } else {
      const double latN = std::min(90.0, gt.y0), latS = std::max(-90.0, gt.y0 + gt.dy * double(height));
      refLatDeg_ = 0.5 * (latN + latS);
      rx_ = e.CircleRadius(refLatDeg_) * degToRad * gt.dx;
      ry_ = e.MeridionalCurvatureRadius(refLatDeg_) * degToRad * -gt.dy;
    }
  } else {
    rx_ = gt.dx;
    ry_ = -gt.dy;
    LatLon c = gridToGeo({0.5 * double(width), 0.5 * double(height)});
    refLatDeg_ = c.latDeg;
  }
}

glm::dvec2 Georef::gridToNative(glm::dvec2 g) const { return {gt_.x0 + g.x * gt_.dx, gt_.y0 + g.y * gt_.dy}; }

glm::dvec2 Georef::nativeToGrid(glm::dvec2 xy) const { return {(xy.x - gt_.x0) / gt_.dx, (xy.y - gt_.y0) / gt_.dy}; }

LatLon Georef::gridToGeo(glm::dvec2 g) const {
  glm::dvec2 n = gridToNative(g);
  if (crs_.kind == CrsKind::Geographic) return {std::clamp(n.y, -90.0, 90.0), GeographicLib::Math::AngNormalize(n.x)};
  double lat = 0, lon = 0;
  GeographicLib::UTMUPS::Reverse(crs_.kind == CrsKind::Ups ? 0 : crs_.zone, crs_.north, n.x, n.y, lat, lon,
                                 /*mgrslimits=*/false);
  return {lat, lon};
}

glm::dvec2 Georef::geoToGrid(LatLon p) const {
  if (crs_.kind == CrsKind::Geographic) {
    double lon = p.lonDeg;
    if (wraps_) {
      // Wrap into [x0, x0 + 360): every longitude has exactly one column range.
      lon = gt_.x0 + std::fmod(std::fmod(lon - gt_.x0, 360.0) + 360.0, 360.0);
    } else {
      // A regional grid has edges: keep the longitude continuous, on the branch nearest the
      // grid's centre (a point just west of the grid stays west of it, never 360 degrees east).
      const double centre = gt_.x0 + 0.5 * gt_.dx * double(width_);
      lon = centre + std::remainder(lon - centre, 360.0);
    }
    return nativeToGrid({lon, p.latDeg});
  }
  int zone = 0;
  bool north = true;
  double x = 0, y = 0;
  GeographicLib::UTMUPS::Forward(p.latDeg, p.lonDeg, zone, north, x, y, crs_.kind == CrsKind::Ups ? 0 : crs_.zone);
  if (north != crs_.north) {
    // Same zone, other hemisphere: UTM's false northing differs by 10,000 km.
    y += north ? 10'000'000.0 : -10'000'000.0;
  }
  return nativeToGrid({x, y});
}

double Georef::gridConvergenceDeg(LatLon p) const {
  if (crs_.kind == CrsKind::Geographic) return 0;
  int zone = 0;
  bool north = true;
  double x, y, gamma, k;
  GeographicLib::UTMUPS::Forward(p.latDeg, p.lonDeg, zone, north, x, y, gamma, k,
                                 crs_.kind == CrsKind::Ups ? 0 : crs_.zone);
  return gamma;
}

glm::dvec2 Georef::gridToLocal(glm::dvec2 g) const { return {g.x * rx_, (double(height_) - g.y) * ry_}; }

glm::dvec2 Georef::localToGrid(glm::dvec2 xy) const { return {xy.x / rx_, double(height_) - xy.y / ry_}; }

}  // namespace tc::geo
