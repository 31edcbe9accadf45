#pragma once
// Shared by the globe and the curved-earth reference tests: the WGS84 radii of curvature from
// their formulas (apart from geo/), small stores built from in-memory grids (SYNTHETIC, not real
// data), and searches for the pixel where a cast changes its answer.

#include <GeographicLib/Constants.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "app/reference/CpuRayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Georef.h"
#include "layers/RasterSource.h"
#include "tests/TestSupport.h"

namespace tc::test {

/// A real test store (storeDir()/NAME.tcs: etopo5, srtm3, olinda), opened once per program.
inline const clipmap::Store& testStore(const std::string& name) {
  static std::map<std::string, std::unique_ptr<clipmap::Store>> open;
  std::unique_ptr<clipmap::Store>& s = open[name];
  if (!s) s = std::make_unique<clipmap::Store>(clipmap::Store::open(storeDir() + "/" + name + ".tcs"));
  return *s;
}

// --- formulas, written apart from geo/Globe ------------------------------------------------------

inline constexpr double kDegRad = std::numbers::pi / 180.0;
inline double wgs84E2() {
  const double f = GeographicLib::Constants::WGS84_f();
  return f * (2 - f);
}
/// The prime vertical radius N and the meridional radius M (m) at a geodetic latitude.
inline double primeVertical(double latDeg) {
  return GeographicLib::Constants::WGS84_a() / std::sqrt(1 - wgs84E2() * std::pow(std::sin(latDeg * kDegRad), 2));
}
inline double meridional(double latDeg) {
  return GeographicLib::Constants::WGS84_a() * (1 - wgs84E2()) /
         std::pow(1 - wgs84E2() * std::pow(std::sin(latDeg * kDegRad), 2), 1.5);
}
/// Euler: the radius of curvature of the normal section in azimuth alpha (degrees from north).
inline double eulerRadius(double latDeg, double azimuthDeg) {
  const double c = std::cos(azimuthDeg * kDegRad), s = std::sin(azimuthDeg * kDegRad);
  return 1 / (c * c / meridional(latDeg) + s * s / primeVertical(latDeg));
}

// --- synthetic stores ----------------------------------------------------------------------------

/// A height grid in memory on a geotransform in crs, north row first.
class GridSource final : public layers::RasterSource {
 public:
  GridSource(int64_t w, int64_t h, geo::Crs crs, geo::GeoTransform gt, std::vector<float> data)
      : data_(std::move(data)), name_("synthetic grid"), georef_(std::move(crs), gt, w, h) {}
  const geo::Georef& georef() const override { return georef_; }
  const std::string& name() const override { return name_; }
  void readRows(int64_t row0, int64_t count, float* dst) override {
    std::copy_n(data_.data() + row0 * width(), count * width(), dst);
  }

 private:
  std::vector<float> data_;
  std::string name_;
  geo::Georef georef_;
};

/// SYNTHETIC: builds a store of f(col, row) on gt in crs in a temporary directory and loads its
/// pyramid.
inline std::unique_ptr<reference::HeightPyramid> syntheticStore(int64_t w, int64_t h, geo::Crs crs,
                                                                geo::GeoTransform gt, int tileSize,
                                                                const std::function<float(int64_t, int64_t)>& f) {
  std::vector<float> v(size_t(w * h));
  for (int64_t r = 0; r < h; ++r)
    for (int64_t c = 0; c < w; ++c) v[size_t(r * w + c)] = f(c, r);
  GridSource src(w, h, std::move(crs), gt, std::move(v));
  const TempDir dir;
  clipmap::BuildOptions bo;
  bo.tileSize = tileSize;
  clipmap::buildStore(src, dir / "store", bo);
  const clipmap::Store store = clipmap::Store::open(dir / "store");
  return std::make_unique<reference::HeightPyramid>(store);  // a copy of everything: the directory may go
}

/// SYNTHETIC: the same on a WGS84 geographic geotransform.
inline std::unique_ptr<reference::HeightPyramid> syntheticGeographicStore(
    int64_t w, int64_t h, geo::GeoTransform gt, int tileSize, const std::function<float(int64_t, int64_t)>& f) {
  return syntheticStore(w, h, geo::Crs{}, gt, tileSize, f);
}

/// The last integer k in [lo, hi) with pred(k), given pred(lo) and !pred(hi) and one change
/// between them.
inline int lastTrue(int lo, int hi, const std::function<bool(int)>& pred) {
  while (hi - lo > 1) {
    const int mid = lo + (hi - lo) / 2;
    (pred(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace tc::test
