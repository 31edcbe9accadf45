#pragma once
// WGS 84 longitude/latitude to and from the native coordinates of any CRS PROJ knows (a
// national grid, a State Plane zone in US survey feet, Web Mercator), through PROJ's own
// choice of operation (proj_create_crs_to_crs: the one GDAL's OGRCoordinateTransformation
// takes). PROJ objects are not thread-safe: each thread has its own context and operations,
// made on its first use of a definition and kept for the thread's life. Any thread may call
// these.

#include <string>

#include <glm/vec2.hpp>

namespace tc::geo::proj {

/// Checks that `definition` (WKT, PROJJSON or AUTHORITY:CODE) is a projected CRS PROJ can
/// transform to and from WGS 84; returns the metres of one unit of its easting axis (1 for
/// metres, 0.3048 for the foot, 1200/3937 for the US survey foot). A tc::Error with PROJ's
/// reason otherwise.
double checkProjected(const std::string& definition);

/// Metres per unit of a compound CRS's vertical part (0.3048006 for NAVD88 height (ftUS)); 0
/// when `definition` has none (not compound, or PROJ cannot read it). `unitName` gets its name.
double verticalUnitMetres(const std::string& definition, std::string& unitName);

/// The EGM96 geoid's height above the WGS 84 ellipsoid (metres; ellipsoidal height = geoid
/// height + N) at a point: PROJ's vgridshift over proj-data's 15' grid (egm96_15.gtx),
/// bilinear. tc::Error saying what to install where the grid is missing.
double egm96UndulationM(double latDeg, double lonDeg);

/// WGS 84 (longitude, latitude in degrees) to native (easting, northing) in the CRS's units;
/// false where PROJ has no answer (beyond the projection's domain).
bool forward(const std::string& definition, double lonDeg, double latDeg, glm::dvec2& xy);
/// Native (easting, northing) to WGS 84 (longitude, latitude in degrees); false where PROJ has
/// no answer.
bool inverse(const std::string& definition, glm::dvec2 xy, double& lonDeg, double& latDeg);

}  // namespace tc::geo::proj
