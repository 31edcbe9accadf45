#pragma once
// Any single-band GDAL raster (GeoTIFF, NetCDF, SRTM .hgt, VRT, ...) as a RasterSource.

#include <memory>

#include "layers/RasterSource.h"

namespace tc::layers {

struct GdalSourceOptions {
  int band = 0;          ///< 1-based; 0 = the only band (an error if there are several)
  double zFactor = 1.0;  ///< multiplies every valid sample (e.g. 0.3048 for feet)
};

/// Opens path; throws tc::Error "PATH: problem" for a missing file, a non-raster, several bands
/// and no band chosen, an unsupported CRS, a rotated or empty grid.
std::unique_ptr<RasterSource> openGdalSource(const std::string& path, const GdalSourceOptions& options = {});

}  // namespace tc::layers
