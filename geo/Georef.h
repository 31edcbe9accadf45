#pragma once
// Georeference of a raster grid: CRS + north-up geotransform, and the maps between grid
// (column, row), native CRS coordinates, WGS84 geographic coordinates and the projected local
// frame. Double precision throughout. Any thread may call any const member.

#include <cmath>
#include <cstdint>
#include <string>

#include <glm/vec2.hpp>

namespace tc::geo {

/// The coordinate reference systems terracast renders (DESIGN.md "Frames and precision").
/// What heights are measured from: the geoid (mean sea level: EGM96 where the file names no
/// model, as SRTM, ETOPO and most DEMs) or the WGS 84 ellipsoid (GNSS, many lidar DSMs).
enum class HeightDatum { Geoid, Ellipsoid };
inline const char* toString(HeightDatum d) { return d == HeightDatum::Ellipsoid ? "ellipsoid" : "geoid"; }

enum class CrsKind {
  Geographic,  ///< EPSG:4326 longitude/latitude in degrees (x = lon, y = lat)
  Utm,         ///< UTM zone 1..60, metres, WGS84 (SIRGAS 2000 / ETRS89 treated as such)
  Ups,         ///< Universal Polar Stereographic, metres
  Projected,   ///< any other projected CRS PROJ knows (`definition`), in its own linear unit
};

struct Crs {
  CrsKind kind = CrsKind::Geographic;
  int zone = 0;       ///< UTM zone 1..60; 0 for Geographic and UPS
  bool north = true;  ///< hemisphere for UTM and UPS
  int epsg = 4326;    ///< EPSG code as read from the source (informative)
  std::string name;   ///< human-readable name as read from the source
  /// Projected only: the CRS as PROJ reads it, "EPSG:2193" where the source names an EPSG code,
  /// else its WKT2 on one line. Horizontal only (heights are converted to metres at build).
  std::string definition;

  /// "EPSG:4326", "UTM 25S", "UPS N", "EPSG:2193 (NZGD2000 / New Zealand Transverse Mercator 2000)".
  std::string describe() const;
  /// The CRS for GDAL's warper (-t_srs) and PROJ: "EPSG:32725", or the definition.
  std::string gdalDefinition() const;
  /// True when both place a grid's coordinates identically (same kind, zone, hemisphere, definition).
  bool sameAs(const Crs& o) const;
  /// A WGS84 UTM zone (EPSG 326zz / 327zz) with a display name.
  static Crs utm(int zone, bool north, std::string name);
  /// A projected CRS through PROJ; a tc::Error (PROJ's reason) when PROJ cannot use it.
  static Crs projected(std::string definition, std::string name, int epsg);
};

/// GDAL-style north-up geotransform without rotation: x = x0 + col*dx, y = y0 + row*dy, with
/// dy < 0. Pixel-is-area: column 0 spans [x0, x0 + dx].
struct GeoTransform {
  double x0 = 0, dx = 1, y0 = 0, dy = -1;
};

struct LatLon {
  double latDeg = 0, lonDeg = 0;
};

class Georef {
 public:
  Georef() = default;
  /// Throws std::invalid_argument for a non-north-up transform or an empty grid.
  Georef(Crs crs, GeoTransform gt, int64_t width, int64_t height);

  const Crs& crs() const { return crs_; }
  const GeoTransform& transform() const { return gt_; }
  int64_t width() const { return width_; }
  int64_t height() const { return height_; }

  /// Metres per column (Rx) and per row (Ry) of the local frame. For projected CRSs the pixel
  /// size; for geographic grids the ellipsoid's radii at the reference latitude (the equator and
  /// the mean meridian for global grids, the centre latitude otherwise).
  double metresPerColumn() const { return rx_; }
  double metresPerRow() const { return ry_; }
  double referenceLatitudeDeg() const { return refLatDeg_; }
  /// True for geographic grids spanning the full 360 degrees of longitude.
  bool wrapsLongitude() const { return wraps_; }
  /// On a grid that wraps: the columns of one turn around the globe (360 / dx, rounded; W for a
  /// grid of exactly 360 degrees, W - 1 for one whose last column repeats its first). Else 0.
  int64_t wrapColumns() const { return wraps_ ? int64_t(std::llround(360.0 / gt_.dx)) : 0; }

  glm::dvec2 gridToNative(glm::dvec2 colRow) const;
  glm::dvec2 nativeToGrid(glm::dvec2 xy) const;
  /// Grid (col, row) to WGS84. Latitudes beyond the poles are clamped to +-90.
  LatLon gridToGeo(glm::dvec2 colRow) const;
  /// WGS84 to grid (col, row). For geographic grids spanning 360 degrees the longitude is
  /// wrapped into [west edge, west edge + 360), so a 0..360 grid accepts -180..180 and the
  /// reverse; for regional ones it is taken within 180 degrees of the grid's centre (a point
  /// west of the grid gets a negative column).
  glm::dvec2 geoToGrid(LatLon p) const;
  /// Bearing of grid north, clockwise from true north, in degrees (0 for geographic grids).
  double gridConvergenceDeg(LatLon p) const;

  /// Local frame (x east, y north, metres): x = col*Rx, y = (H - row)*Ry.
  glm::dvec2 gridToLocal(glm::dvec2 colRow) const;
  glm::dvec2 localToGrid(glm::dvec2 xy) const;

 private:
  Crs crs_;
  GeoTransform gt_;
  int64_t width_ = 0, height_ = 0;
  double rx_ = 1, ry_ = 1, refLatDeg_ = 0;
  bool wraps_ = false;
};

}  // namespace tc::geo
