#include "clipmap/SyntheticGlobal.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "clipmap/Store.h"
#include "geo/Error.h"
#include "layers/SyntheticNoise.h"

namespace tc::clipmap {

namespace {

using layers::synth::hash3;

/// Value noise in [-0.5, 0.5] on a lattice of `cell` samples (wrapping in x at `period`).
double noise(int64_t x, int64_t y, int64_t cell, int64_t period, uint32_t seed) {
  const int64_t cx = x / cell, cy = y / cell, pc = std::max<int64_t>(1, period / cell);
  const double fx = double(x % cell) / double(cell), fy = double(y % cell) / double(cell);
  auto v = [&](int64_t a, int64_t b) { return double(hash3(a % pc, b, seed)) / 4294967295.0 - 0.5; };
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = v(cx, cy) + (v(cx + 1, cy) - v(cx, cy)) * sx;
  const double b = v(cx, cy + 1) + (v(cx + 1, cy + 1) - v(cx, cy + 1)) * sx;
  return a + (b - a) * sy;
}

class GlobalSource final : public layers::RasterSource {
 public:
  GlobalSource(const std::string& spec, const std::string& storePath, int64_t w, int64_t h, uint32_t seed)
      : name_(spec), seed_(seed) {
    const Store base = Store::open(storePath);
    const Manifest& m = base.manifest();
    if (m.crs.kind != geo::CrsKind::Geographic || !m.georef().wrapsLongitude())
      throw fileError(storePath, "synthetic:global needs a global EPSG:4326 store (ETOPO5)");
    baseGeo_ = m.georef();
    bw_ = m.width;
    bh_ = m.height;
    base_.resize(size_t(bw_ * bh_));
    std::vector<float> tile(size_t(m.tileW) * size_t(m.tileH));
    for (int ty = 0; ty < m.levels[0].tilesY; ++ty)
      for (int tx = 0; tx < m.levels[0].tilesX; ++tx) {
        if (base.readTile(0, tx, ty, tile.data()) != TileStatus::Ok)
          throw fileError(storePath, "damaged tile 0/" + std::to_string(tx) + "/" + std::to_string(ty));
        for (int r = 0; r < m.tileH; ++r)
          for (int c = 0; c < m.tileW; ++c) {
            const int64_t x = int64_t(tx) * m.tileW + c, y = int64_t(ty) * m.tileH + r;
            if (x < bw_ && y < bh_) base_[size_t(y * bw_ + x)] = tile[size_t(r * m.tileW + c)];
          }
      }
    geo::Crs crs;
    crs.name = "SYNTHETIC global (ETOPO5 + fractal detail), WGS 84";
    georef_ = geo::Georef(crs, {-180.0, 360.0 / double(w), 90.0, -180.0 / double(h)}, w, h);
    ratio_ = std::max<int64_t>(1, w / bw_);
  }
  const geo::Georef& georef() const override { return georef_; }
  const std::string& name() const override { return name_; }

  void readRows(int64_t row0, int64_t count, float* dst) override {
    const int64_t w = width();
    layers::synth::parallelRows(count, [&](int64_t r) {
      const double lat = 90.0 - (double(row0 + r) + 0.5) * 180.0 / double(height());
      for (int64_t c = 0; c < w; ++c) {
        const double lon = -180.0 + (double(c) + 0.5) * 360.0 / double(w);
        const double b = baseAt(lat, lon);
        // Detail at 1/2 .. 1/16 of an ETOPO5 cell: zero mean over a cell, so ETOPO5's shape stays.
        double d = 0, amp = 1;
        for (int64_t cell = std::max<int64_t>(2, ratio_ / 2); cell >= 2; cell /= 2, amp *= 0.55)
          d += amp * noise(c, row0 + r, cell, w, seed_ + uint32_t(cell));
        const double relief = b > 0 ? 120 + 0.10 * b : 60;
        dst[r * w + c] = float(b + relief * d);
      }
    });
  }

 private:
  double baseAt(double lat, double lon) const {
    const glm::dvec2 g = baseGeo_.geoToGrid({lat, lon});
    const double x = g.x - 0.5, y = std::clamp(g.y - 0.5, 0.0, double(bh_ - 1));
    const int64_t x0 = int64_t(std::floor(x)), y0 = std::min<int64_t>(int64_t(std::floor(y)), bh_ - 2);
    const double fx = x - double(x0), fy = y - double(y0);
    auto at = [&](int64_t xx, int64_t yy) { return double(base_[size_t(yy * bw_ + ((xx % bw_) + bw_) % bw_)]); };
    const double a = at(x0, y0) + (at(x0 + 1, y0) - at(x0, y0)) * fx;
    const double b = at(x0, y0 + 1) + (at(x0 + 1, y0 + 1) - at(x0, y0 + 1)) * fx;
    return a + (b - a) * fy;
  }

  std::string name_;
  uint32_t seed_;
  geo::Georef baseGeo_, georef_;
  int64_t bw_ = 0, bh_ = 0, ratio_ = 1;
  std::vector<float> base_;
};

}  // namespace

std::unique_ptr<layers::RasterSource> openSyntheticGlobal(const std::string& spec) {
  const std::string prefix = "synthetic:global:";
  if (spec.rfind(prefix, 0) != 0) throw fileError(spec, "not a synthetic:global spec");
  std::string rest = spec.substr(prefix.size()), path = rest;
  long long w = 86400, h = 43200;
  unsigned seed = 1;
  if (const auto colon = rest.find(':'); colon != std::string::npos) {
    path = rest.substr(0, colon);
    char tail = 0;
    const int n = std::sscanf(rest.c_str() + colon + 1, "%lldx%lld:%u%c", &w, &h, &seed, &tail);
    if ((n != 2 && n != 3) || w < 360 || h < 180)
      throw fileError(spec, "malformed; expected synthetic:global:ETOPO5_STORE[:WxH[:SEED]]");
  }
  return std::make_unique<GlobalSource>(spec, path, w, h, seed);
}

}  // namespace tc::clipmap
