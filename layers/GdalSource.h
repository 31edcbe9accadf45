#pragma once
// Any single-band GDAL raster (GeoTIFF, NetCDF, SRTM .hgt, VRT, ...) as a RasterSource.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "layers/RasterSource.h"

namespace tc::layers {

struct GdalSourceOptions {
  int band = 0;          ///< 1-based; 0 = the only band (an error if there are several)
  /// Multiplies every valid sample (0.3048 for feet). Unset: the file's own height unit, the
  /// vertical CRS's of a compound CRS or else the band's (GDAL's unit type: m, ft, US survey
  /// foot, cm, ...), converted to metres; metres where the file says none.
  std::optional<double> zFactor;
  /// --crs: reproject the heights at build with GDAL's warper (bilinear, read through a warped
  /// VRT band by band, never whole in memory) into this CRS (EPSG:CODE or any text GDAL's
  /// SetFromUserInput takes); empty: the raster's own grid.
  std::string targetCrs;
  /// --assign-crs: the CRS the raster is in (any text GDAL's SetFromUserInput takes: EPSG:4326,
  /// a WKT, a PROJ string), replacing the file's own or giving one where it has none.
  std::string assignCrs;
};

/// Opens path; throws tc::Error "PATH: problem" for a missing file, a non-raster, several bands
/// and no band chosen, an unsupported CRS, a rotated or empty grid.
std::unique_ptr<RasterSource> openGdalSource(const std::string& path, const GdalSourceOptions& options = {});

/// The rasters named: a folder's (every file GDAL recognises, by name), a quoted glob's matches,
/// a file as it is. tc::Error for a folder with none, a glob matching nothing, a file given twice.
std::vector<std::string> expandRasterInputs(const std::vector<std::string>& inputs);

/// Several tiles of one grid as one raster (a mosaic, through an in-memory GDAL VRT): a folder of
/// .hgt or GeoTIFF tiles, a list, a glob. Every tile must share the first one's CRS, pixel size,
/// grid (origins whole pixels apart), bands and type: tc::Error naming the tile and what to do
/// otherwise. Where tiles overlap the later (by name) wins; where none lies, nodata. One input
/// that is a single raster is openGdalSource.
std::unique_ptr<RasterSource> openGdalMosaic(const std::vector<std::string>& inputs, const GdalSourceOptions& options = {});

}  // namespace tc::layers
