#include "layers/SyntheticSource.h"

#include <cmath>
#include <cstdio>

#include "geo/Error.h"
#include "layers/SyntheticCity.h"
#include "layers/SyntheticNoise.h"

namespace tc::layers {

namespace {

/// Bilinear value noise at lattice spacing `cell`, in [0, 1].
double valueNoise(int64_t col, int64_t row, int64_t cell, uint32_t seed) {
  const int64_t cx = col / cell, cy = row / cell;
  const double fx = double(col % cell) / double(cell), fy = double(row % cell) / double(cell);
  auto v = [&](int64_t x, int64_t y) { return double(synth::hash3(x, y, seed)) / 4294967295.0; };
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = v(cx, cy) + (v(cx + 1, cy) - v(cx, cy)) * sx;
  const double b = v(cx, cy + 1) + (v(cx + 1, cy + 1) - v(cx, cy + 1)) * sx;
  return a + (b - a) * sy;
}

class FractalSource final : public RasterSource {
 public:
  FractalSource(std::string spec, int64_t w, int64_t h, uint32_t seed) : spec_(std::move(spec)), seed_(seed) {
    const geo::Crs crs = geo::Crs::utm(32, true, "SYNTHETIC on WGS 84 / UTM zone 32N");
    georef_ = geo::Georef(crs, {400000.0, 1.0, 5200000.0, -1.0}, w, h);
  }
  const geo::Georef& georef() const override { return georef_; }
  const std::string& name() const override { return spec_; }
  void readRows(int64_t row0, int64_t count, float* dst) override {
    const int64_t w = width();
    for (int64_t r = 0; r < count; ++r)
      for (int64_t c = 0; c < w; ++c) {
        double z = 0, amp = 1600;
        for (int64_t cell = 4096; cell >= 16; cell /= 4, amp *= 0.3)
          z += amp * valueNoise(c, row0 + r, cell, seed_ + uint32_t(cell));
        dst[r * w + c] = float(z);
      }
  }

 private:
  std::string spec_;
  uint32_t seed_;
  geo::Georef georef_;
};

}  // namespace

bool isSyntheticSpec(const std::string& spec) { return spec.rfind("synthetic:", 0) == 0; }

std::unique_ptr<RasterSource> openSyntheticSource(const std::string& spec) {
  if (spec.rfind("synthetic:city", 0) == 0) {
    // synthetic:city[:WxH[:CELL_M[:SEED]]], default the paper's City 2 at 0.25 m.
    CityParams p;
    long long w = 0, h = 0;
    double cell = 0.25;
    unsigned seed = 1;
    char tail = 0;
    const int n = std::sscanf(spec.c_str(), "synthetic:city:%lldx%lld:%lf:%u%c", &w, &h, &cell, &seed, &tail);
    if (spec != "synthetic:city" && (n < 2 || n > 4 || w <= 0 || h <= 0 || !(cell >= 0.05 && cell <= 10)))
      throw fileError(spec, "malformed synthetic source; expected synthetic:city[:WxH[:CELL_M[:SEED]]]");
    if (n >= 2) {
      p.width = w;
      p.height = h;
    }
    p.cellM = cell;
    p.seed = seed;
    return makeSyntheticCity(p);
  }
  long long w = 0, h = 0;
  unsigned seed = 1;
  char tail = 0;
  const int n = std::sscanf(spec.c_str(), "synthetic:fractal:%lldx%lld:%u%c", &w, &h, &seed, &tail);
  if ((n != 2 && n != 3) || w <= 0 || h <= 0 || w > (1ll << 31) || h > (1ll << 31))
    throw fileError(spec, "malformed synthetic source; expected synthetic:fractal:WxH[:SEED]");
  return std::make_unique<FractalSource>(spec, w, h, seed);
}

}  // namespace tc::layers
