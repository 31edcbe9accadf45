#pragma once
// A colour raster for a colour layer (issue 4): sRGB-encoded RGBA8, north row first, alpha =
// coverage (0 where the source has no data), with its own grid and georeference.

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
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

/// A colour raster read in bands of rows, north row first, as sRGB RGBA8 (alpha = coverage):
/// what the colour layer builder streams, so that an image of any size is built in bounded
/// memory (issue 13). Used from one thread at a time.
class ColorSource {
 public:
  virtual ~ColorSource() = default;
  /// Rows [row0, row0 + count) into dst, width * 4 bytes per row. tc::Error naming the source
  /// on a read failure.
  virtual void readRows(int64_t row0, int64_t count, uint8_t* dst) = 0;

  std::string source;
  int64_t width = 0, height = 0;
  geo::Crs crs;
  geo::GeoTransform transform;
};

/// An image in memory as a ColorSource (tests, small images).
class ColorImageSource final : public ColorSource {
 public:
  explicit ColorImageSource(const ColorImage& img) : img_(img) {
    source = img.source;
    width = img.width;
    height = img.height;
    crs = img.crs;
    transform = img.transform;
  }
  void readRows(int64_t row0, int64_t count, uint8_t* dst) override {
    const size_t rowBytes = size_t(width) * 4;
    std::copy_n(img_.rgba.data() + size_t(row0) * rowBytes, size_t(count) * rowBytes, dst);
  }

 private:
  const ColorImage& img_;
};

/// `synthetic:imagery:WxH`: SYNTHETIC imagery (a deterministic pattern of coloured cells and
/// gradients, opaque) of W x H texels over `extent` (west, south, east, north in `crs`): the
/// scale tests' Blue-Marble-size image and city orthophoto. nullptr for another spec; tc::Error
/// for a bad size.
std::unique_ptr<ColorSource> openSyntheticImagery(const std::string& spec, const geo::Crs& crs,
                                                  const std::array<double, 4>& extent);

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

/// Opens any GDAL raster (GeoTIFF, JPEG, PNG, ...) as a colour source, read band by band (a
/// reprojected one through GDAL's warped VRT, never whole in memory); tc::Error "PATH: problem"
/// for a missing file, bad bands, no georeference and no extent, an unsupported CRS.
std::unique_ptr<ColorSource> openColorRaster(const std::string& path, const ColorReadOptions& options);
/// openColorRaster, read whole (at most 2 GiB as RGBA8).
ColorImage readColorRaster(const std::string& path, const ColorReadOptions& options);

}  // namespace tc::layers
