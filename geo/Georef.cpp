#include "geo/Georef.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Math.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  if (!(gt.dx > 0) || !(gt.dy < 0) || !std::isfinite(gt.x0) || !std::isfinite(gt.y0) || !std::isfinite(gt.dx) ||
      !std::isfinite(gt.dy))
    throw std::invalid_argument("geotransform is not north-up with positive pixel size");
  const double east = gt.x0 + gt.dx * double(width), south = gt.y0 + gt.dy * double(height);
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.10g", v);
    return std::string(b);
  };
  if (crs_.kind == CrsKind::Geographic) {
    // Half a cell of slack at each edge: a pixel-is-point grid with samples on the poles and the
    // seam (ETOPO5: 90.0417 .. -90.0417) is a whole-globe grid, not an impossible one.
    const double slackY = 0.5 * -gt.dy + 1e-9, slackX = 0.5 * gt.dx + 1e-9;
    if (gt.y0 > 90 + slackY || south < -90 - slackY || gt.y0 < -90 || south > 90)
      throw std::invalid_argument("impossible extent: latitudes " + num(south) + " .. " + num(gt.y0) +
                                  " are not within -90 .. 90");
    if (east - gt.x0 > 360 + 2 * slackX)
      throw std::invalid_argument("impossible extent: it spans " + num(east - gt.x0) +
                                  " degrees of longitude, more than 360");
    if (gt.x0 < -360 - slackX || east > 360 + slackX)
      throw std::invalid_argument("impossible extent: longitudes " + num(gt.x0) + " .. " + num(east) +
                                  " are not within -360 .. 360");
    if (gt.dx < 1e-12 || -gt.dy < 1e-12) throw std::invalid_argument("cell size below 1e-12 degrees");
  } else {
    // UTM and UPS coordinates are thousands of kilometres at most; anything beyond 100,000 km
    // (or a cell below a nanometre) is not a place on the Earth.
    constexpr double kMaxM = 1e8, kMinCellM = 1e-9;
    if (!(std::abs(gt.x0) <= kMaxM && std::abs(east) <= kMaxM && std::abs(gt.y0) <= kMaxM && std::abs(south) <= kMaxM))
      throw std::invalid_argument("impossible extent: x " + num(gt.x0) + " .. " + num(east) + ", y " + num(south) +
                                  " .. " + num(gt.y0) + " m are beyond any place on the Earth");
    if (gt.dx < kMinCellM || -gt.dy < kMinCellM) throw std::invalid_argument("cell size below a nanometre");
  }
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
    // Wrap into [x0, x0 + 360): every longitude has exactly one column range.
    lon = gt_.x0 + std::fmod(std::fmod(lon - gt_.x0, 360.0) + 360.0, 360.0);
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
