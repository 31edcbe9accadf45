#pragma once
// Opening an OGR vector source and WGS 84 in GIS axis order: what the vector readers of layers/
// (VectorOverlay, PointPlaces) share. GDAL's headers: include from layers/*.cpp only.

#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <memory>
#include <string>

#include "geo/Error.h"

namespace tc::layers {

/// `path` opened read-only as vector data; tc::Error "PATH: OGR cannot open it as vector data
/// (GDAL's reason); give a GeoJSON, Shapefile, GeoPackage, KML, ...WHAT" otherwise.
inline std::unique_ptr<GDALDataset> openVectorSource(const std::string& path, const std::string& what = "") {
  GDALAllRegister();
  GDALDataset* ds =
      GDALDataset::FromHandle(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr));
  if (!ds)
    throw Error(path + ": OGR cannot open it as vector data (" + CPLGetLastErrorMsg() +
                "); give a GeoJSON, Shapefile, GeoPackage, KML, ..." + what);
  return std::unique_ptr<GDALDataset>(ds);
}

/// WGS 84 longitude/latitude (x = longitude): a layer without a CRS is taken as it, as GeoJSON's.
inline OGRSpatialReference wgs84Lonlat() {
  OGRSpatialReference s;
  s.SetWellKnownGeogCS("WGS84");
  s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  return s;
}

}  // namespace tc::layers
