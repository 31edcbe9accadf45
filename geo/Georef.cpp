#include "geo/Georef.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Ellipsoid.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/Math.hpp>
#include <GeographicLib/PolarStereographic.hpp>
#include <GeographicLib/TransverseMercator.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "geo/Error.h"
#include "geo/Proj.h"

namespace tc::geo {

namespace {

// UTM and UPS as projections, not as GeographicLib::UTMUPS's zones: UTMUPS refuses a point
// beyond its zone's easting limits (a camera 5 degrees outside a UTM store's zone, or a goto
// seen from 2000 km), yet the projection is defined well beyond it. The series of
// TransverseMercator is exact to 5 nm within 35 degrees of the central meridian (its header);
// the store's frame reaches that far, and a point farther is a tc::Error naming it.
constexpr double kUtmReachDeg = 35;
constexpr double kUtmFalseEasting = 500'000, kUtmFalseNorthingSouth = 10'000'000, kUpsFalseOrigin = 2'000'000;

double centralMeridianDeg(int zone) { return 6.0 * zone - 183.0; }

/// "LAT, LON WHY" (a place the store's frame cannot hold).
Error outsideFrame(LatLon p, const std::string& why) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6f, %.6f ", p.latDeg, p.lonDeg);
  return Error(b + why);
}

/// A WGS84 point in the store's projected CRS (metres), with the convergence (degrees).
glm::dvec2 project(const Crs& crs, LatLon p, double& gammaDeg) {
  if (!(std::abs(p.latDeg) <= 90) || !std::isfinite(p.lonDeg)) throw outsideFrame(p, "is not a place on the Earth");
  double x = 0, y = 0, k = 1;
  if (crs.kind == CrsKind::Projected) {
    glm::dvec2 xy;
    if (!proj::forward(crs.definition, p.lonDeg, p.latDeg, xy))
      throw outsideFrame(p, "is beyond what PROJ can place in " + crs.describe());
    // The convergence from the grid's own image of a short step north (south at the pole).
    const double step = p.latDeg > 89.99 ? -1e-4 : 1e-4;
    glm::dvec2 xy2;
    gammaDeg = 0;
    if (proj::forward(crs.definition, p.lonDeg, p.latDeg + step, xy2)) {
      const glm::dvec2 d = (xy2 - xy) * (step > 0 ? 1.0 : -1.0);
      gammaDeg = -std::atan2(d.x, d.y) * 180.0 / GeographicLib::Math::pi();
    }
    return xy;
  }
  if (crs.kind == CrsKind::Ups) {
    if (crs.north ? p.latDeg < 0 : p.latDeg > 0) throw outsideFrame(p, "is beyond the equator, outside " + crs.describe());
    GeographicLib::PolarStereographic::UPS().Forward(crs.north, p.latDeg, p.lonDeg, x, y, gammaDeg, k);
    return {x + kUpsFalseOrigin, y + kUpsFalseOrigin};
  }
  const double lon0 = centralMeridianDeg(crs.zone);
  if (!(std::abs(std::remainder(p.lonDeg - lon0, 360.0)) <= kUtmReachDeg))
    throw outsideFrame(p, "is more than 35 degrees of longitude from the central meridian of " + crs.describe() + " (" +
                              std::to_string(int(lon0)) + "), beyond what its frame reaches");
  GeographicLib::TransverseMercator::UTM().Forward(lon0, p.latDeg, p.lonDeg, x, y, gammaDeg, k);
  return {x + kUtmFalseEasting, y + (crs.north ? 0.0 : kUtmFalseNorthingSouth)};
}

/// The inverse of project(); a tc::Error for coordinates beyond the frame's reach.
LatLon unproject(const Crs& crs, glm::dvec2 xy) {
  LatLon p{NAN, NAN};
  double gamma = 0, k = 1;
  if (crs.kind == CrsKind::Projected) {
    if (std::abs(xy.x) < 1e12 && std::abs(xy.y) < 1e12 && proj::inverse(crs.definition, xy, p.lonDeg, p.latDeg)) {
      p.latDeg = std::clamp(p.latDeg, -90.0, 90.0);
      p.lonDeg = GeographicLib::Math::AngNormalize(p.lonDeg);
      return p;
    }
    char b[96];
    std::snprintf(b, sizeof b, "x %.6g, y %.6g", xy.x, xy.y);
    throw Error(b + std::string(" is beyond what PROJ can place in ") + crs.describe());
  }
  if (crs.kind == CrsKind::Ups) {
    GeographicLib::PolarStereographic::UPS().Reverse(crs.north, xy.x - kUpsFalseOrigin, xy.y - kUpsFalseOrigin,
                                                     p.latDeg, p.lonDeg, gamma, k);
    if (std::isfinite(p.latDeg) && std::isfinite(p.lonDeg) && (crs.north ? p.latDeg >= 0 : p.latDeg <= 0)) return p;
    throw outsideFrame(p, "is beyond the equator, outside " + crs.describe());
  }
  const double lon0 = centralMeridianDeg(crs.zone);
  if (std::abs(xy.x - kUtmFalseEasting) < 1e8 && std::abs(xy.y) < 1e8)  // farther is garbage, not a place
    GeographicLib::TransverseMercator::UTM().Reverse(lon0, xy.x - kUtmFalseEasting,
                                                     xy.y - (crs.north ? 0.0 : kUtmFalseNorthingSouth), p.latDeg,
                                                     p.lonDeg, gamma, k);
  if (std::isfinite(p.latDeg) && std::abs(std::remainder(p.lonDeg - lon0, 360.0)) <= kUtmReachDeg) return p;
  char b[96];
  std::snprintf(b, sizeof b, "easting %.0f m, northing %.0f m", xy.x, xy.y);
  throw Error(b + std::string(" is more than 35 degrees of longitude from the central meridian of ") + crs.describe() +
              ", beyond what its frame reaches");
}

}  // namespace

std::string Crs::describe() const {
  switch (kind) {
    case CrsKind::Geographic:
      return "EPSG:4326 (WGS 84 geographic)";
    case CrsKind::Utm:
      return "UTM " + std::to_string(zone) + (north ? "N" : "S");
    case CrsKind::Ups:
      return std::string("UPS ") + (north ? "N" : "S");
    case CrsKind::Projected:
      return (epsg ? "EPSG:" + std::to_string(epsg) + " (" + name + ")" : "'" + name + "'");
  }
  return "?";
}

std::string Crs::gdalDefinition() const {
  switch (kind) {
    case CrsKind::Geographic:
      return "EPSG:4326";
    case CrsKind::Utm:
      return "EPSG:" + std::to_string((north ? 32600 : 32700) + zone);
    case CrsKind::Ups:
      return north ? "EPSG:32661" : "EPSG:32761";
    case CrsKind::Projected:
      return definition;
  }
  return "EPSG:4326";
}

bool Crs::sameAs(const Crs& o) const {
  if (kind != o.kind) return false;
  switch (kind) {
    case CrsKind::Geographic:
      return true;
    case CrsKind::Utm:
      return zone == o.zone && north == o.north;
    case CrsKind::Ups:
      return north == o.north;
    case CrsKind::Projected:
      return definition == o.definition;
  }
  return false;
}

Crs Crs::projected(std::string definition, std::string name, int epsg) {
  Crs c;
  c.kind = CrsKind::Projected;
  c.north = true;
  c.epsg = epsg;
  c.name = std::move(name);
  c.definition = std::move(definition);
  (void)proj::checkProjected(c.definition);
  return c;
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
  } else if (crs_.kind == CrsKind::Projected) {
    // Ground metres per cell at the grid's centre: the geodesic lengths of a cell's step east
    // and north there. They hold the CRS's unit (feet, US survey feet) and its scale factor
    // (Web Mercator's 1/cos(latitude), a national grid's 0.9996), so the frame is true to
    // the ground at its reference point.
    const glm::dvec2 c{0.5 * double(width), 0.5 * double(height)};
    const LatLon mid = gridToGeo(c);
    refLatDeg_ = mid.latDeg;
    const auto& geod = GeographicLib::Geodesic::WGS84();
    auto metresBetween = [&](glm::dvec2 a, glm::dvec2 b) {
      const LatLon pa = gridToGeo(a), pb = gridToGeo(b);
      double s = 0;
      geod.Inverse(pa.latDeg, pa.lonDeg, pb.latDeg, pb.lonDeg, s);
      return s;
    };
    rx_ = metresBetween(c - glm::dvec2(0.5, 0), c + glm::dvec2(0.5, 0));
    ry_ = metresBetween(c - glm::dvec2(0, 0.5), c + glm::dvec2(0, 0.5));
    if (!(rx_ > 0) || !(ry_ > 0) || !std::isfinite(rx_) || !std::isfinite(ry_))
      throw std::invalid_argument("the cell's size on the ground at the grid's centre is not a length");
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
  return unproject(crs_, n);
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
  double gamma = 0;
  return nativeToGrid(project(crs_, p, gamma));
}

double Georef::gridConvergenceDeg(LatLon p) const {
  if (crs_.kind == CrsKind::Geographic) return 0;
  double gamma = 0;
  project(crs_, p, gamma);
  return gamma;
}

glm::dvec2 Georef::gridToLocal(glm::dvec2 g) const { return {g.x * rx_, (double(height_) - g.y) * ry_}; }

glm::dvec2 Georef::localToGrid(glm::dvec2 xy) const { return {xy.x / rx_, double(height_) - xy.y / ry_}; }

}  // namespace tc::geo
