#pragma once
// A colour raster for a colour layer (issue 4): sRGB-encoded RGBA8, north row first, alpha =
// coverage (0 where the source has no data), with its own grid and georeference.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geo/Georef.h"

namespace tc::layers {

struct ColorImage {
  std::string source;
  int64_t width = 0, height = 0;
  std::vector<uint8_t> rgba;  ///< width * height * 4
  geo::Crs crs;
  geo::GeoTransform transform;
};

struct ColorReadOptions {
  std::vector<int> bands;  ///< 1-based red, green, blue (one band = grey); empty = 1,2,3 or 1
  /// Contrast stretch: none (values are already 0..255 display values), auto (each band's 2nd
  /// to 98th percentile to 0..255, as QGIS's cumulative cut), or a fixed LO..HI for all bands.
  enum class Stretch { None, Auto, Fixed } stretch = Stretch::None;
  double lo = 0, hi = 255;
  /// West, south, east, north in the height store's CRS units: places a plain image (no
  /// georeference, e.g. a JPEG) or overrides the raster's own. Its CRS is then `extentCrs`.
  std::optional<std::array<double, 4>> extent;
  geo::Crs extentCrs;
  /// The heights' CRS: a georeferenced raster in another CRS is reprojected into it with GDAL's
  /// warper (bilinear, at about its own resolution; alpha marks where the source covers).
  std::optional<geo::Crs> targetCrs;
  /// The heights' native extent (west, south, east, north in targetCrs units): a reprojected
  /// raster is cropped to it (a margin of 2 % around), so a world image warped into a UTM store
  /// holds that store's part only.
  std::optional<std::array<double, 4>> targetExtent;
};

/// Reads any GDAL raster (GeoTIFF, JPEG, PNG, ...) as a colour image; tc::Error "PATH: problem"
/// for a missing file, bad bands, no georeference and no extent, an unsupported CRS.
ColorImage readColorRaster(const std::string& path, const ColorReadOptions& options);

}  // namespace tc::layers
