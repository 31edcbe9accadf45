#pragma once
// Shared by the globe reference tests: small geographic stores built from in-memory grids
// (SYNTHETIC, not real data), the real ETOPO5 store's pyramid, and searches for the pixel where
// a cast changes its answer.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/reference/CpuRayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Georef.h"
#include "layers/RasterSource.h"
#include "tests/TestSupport.h"

namespace tc::test {

/// A height grid in memory on a WGS84 geographic geotransform, north row first.
class GeographicSource final : public layers::RasterSource {
 public:
  GeographicSource(int64_t w, int64_t h, geo::GeoTransform gt, std::vector<float> data)
      : data_(std::move(data)), name_("synthetic geographic grid"), georef_(geo::Crs{}, gt, w, h) {}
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

/// SYNTHETIC: builds a store of f(col, row) on gt in a temporary directory and loads its pyramid.
inline std::unique_ptr<reference::HeightPyramid> syntheticGeographicStore(
    int64_t w, int64_t h, geo::GeoTransform gt, int tileSize, const std::function<float(int64_t, int64_t)>& f) {
  std::vector<float> v(size_t(w * h));
  for (int64_t r = 0; r < h; ++r)
    for (int64_t c = 0; c < w; ++c) v[size_t(r * w + c)] = f(c, r);
  GeographicSource src(w, h, gt, std::move(v));
  const TempDir dir;
  clipmap::BuildOptions bo;
  bo.tileSize = tileSize;
  clipmap::buildStore(src, dir / "store", bo);
  const clipmap::Store store = clipmap::Store::open(dir / "store");
  return std::make_unique<reference::HeightPyramid>(store);  // a copy of everything: the directory may go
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
