#pragma once
// Named points from any OGR source (GeoJSON, Shapefile, GeoPackage, KML, CSV with geometry; any
// CRS): the placemarks of `--placemarks FILE` (issue 16).

#include <string>
#include <vector>

namespace tc::layers {

struct PointPlace {
  double latDeg = 0, lonDeg = 0;  ///< WGS 84
  std::string name;
};

/// Every point (and each point of a multipoint) of every layer of `path`, in WGS 84 (a layer
/// without a CRS is taken as WGS 84 longitude/latitude, as GeoJSON's), in the file's order. The
/// name is the feature's field `name` (any case) where set, else its first set string field, else "". Other
/// geometries are skipped. Throws tc::Error naming the file when OGR cannot open it, a layer's
/// CRS cannot be transformed to WGS 84, or it holds no point.
std::vector<PointPlace> readPointPlaces(const std::string& path);

}  // namespace tc::layers
