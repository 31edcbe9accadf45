#pragma once
// A single-band height raster read in row bands, north row first. Values are metres with the
// z-factor applied; nodata is NaN. Implementations are used from one thread at a time.

#include <cstdint>
#include <string>

#include "geo/Georef.h"

namespace tc::layers {

class RasterSource {
 public:
  virtual ~RasterSource() = default;
  virtual const geo::Georef& georef() const = 0;
  /// Name for messages (usually the path).
  virtual const std::string& name() const = 0;
  /// Reads rows [row0, row0 + count) (row 0 = north edge) into dst, width() floats per row.
  /// Throws tc::Error naming the source on a read failure (e.g. a truncated file).
  virtual void readRows(int64_t row0, int64_t count, float* dst) = 0;
  /// What was done to the file's heights to make them metres ("heights in US survey foot,
  /// x 0.3048006 to metres"); empty when nothing was.
  virtual std::string heightNote() const { return {}; }
  /// What the heights are measured from, as far as the file says (a 3D geographic or projected
  /// CRS such as EPSG:4979: the ellipsoid; else the geoid).
  virtual geo::HeightDatum heightDatum() const { return geo::HeightDatum::Geoid; }

  int64_t width() const { return georef().width(); }
  int64_t height() const { return georef().height(); }
};

}  // namespace tc::layers
