#include "layers/SyntheticCity.h"

#include "layers/SyntheticNoise.h"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

namespace tc::layers {

namespace {

using synth::hash3;
using synth::unit;
/// An independent uniform [0,1] from hash h and a salt (shifting h would lose its range).
double u01(uint32_t h, uint32_t salt) { return unit(hash3(int64_t(h), int64_t(salt), 0x51EDu)); }

double smoothNoise(double x, double y, double cell, uint32_t seed) {
  const double fx = x / cell, fy = y / cell;
  const int64_t ix = int64_t(std::floor(fx)), iy = int64_t(std::floor(fy));
  const double tx = fx - double(ix), ty = fy - double(iy);
  const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  auto v = [&](int64_t a, int64_t b) { return unit(hash3(a, b, seed)); };
  const double a = v(ix, iy) + (v(ix + 1, iy) - v(ix, iy)) * sx;
  const double b = v(ix, iy + 1) + (v(ix + 1, iy + 1) - v(ix, iy + 1)) * sx;
  return a + (b - a) * sy;
}

// Block sizes vary per block column/row: streets at irregular but deterministic spacing.
constexpr double kBlockX = 96, kBlockY = 84;  // mean block pitch in metres

}  // namespace

double syntheticCityHeight(double x, double y, uint32_t seed) {
  // Gentle terrain: a few tens of metres over kilometres.
  const double terrain = 35 + 18 * std::sin(x / 1900.0) * std::cos(y / 2600.0) + 22 * smoothNoise(x, y, 1500, seed) +
                         4 * smoothNoise(x, y, 220, seed + 1);
  const int64_t bx = int64_t(std::floor(x / kBlockX)), by = int64_t(std::floor(y / kBlockY));
  const double ox = x - double(bx) * kBlockX, oy = y - double(by) * kBlockY;
  const uint32_t hb = hash3(bx, by, seed + 7);
  const double streetX = 10 + 8 * unit(hash3(bx, 0, seed + 3)), streetY = 10 + 8 * unit(hash3(0, by, seed + 4));
  if (ox < streetX || oy < streetY) {
    // Street trees along the kerbs, every ~11 m.
    const double kx = std::fmod(ox, streetX) - 2.0, ky = std::fmod(oy, streetY) - 2.0;
    const bool alongY = ox < streetX, alongX = oy < streetY;
    if ((hb & 3u) == 0) {
      const double d = alongY ? std::hypot(kx, std::fmod(oy, 11.0) - 5.5) : std::hypot(std::fmod(ox, 11.0) - 5.5, ky);
      if (d < 3.5 && (alongX || alongY)) return terrain + 9 * std::sqrt(1 - (d / 3.5) * (d / 3.5));
    }
    return terrain;
  }
  const double bw = kBlockX - streetX, bh = kBlockY - streetY;
  const double u = ox - streetX, v = oy - streetY;
  if ((hb % 11u) == 0) {
    // A park: lawn and trees on a jittered 9 m lattice.
    const int64_t tx = int64_t(u / 9), ty = int64_t(v / 9);
    const uint32_t ht = hash3(bx * 64 + tx, by * 64 + ty, seed + 9);
    const double cx = (double(tx) + 0.25 + 0.5 * unit(ht)) * 9, cy = (double(ty) + 0.25 + 0.5 * u01(ht, 8)) * 9;
    const double r = 2.5 + 2.5 * u01(ht, 16), d = std::hypot(u - cx, v - cy);
    return terrain + (d < r ? (6 + 10 * u01(ht, 4)) * std::sqrt(1 - (d / r) * (d / r)) : 0.2);
  }
  // Lots: 2-4 across, 2-3 down, each a building with a setback.
  const int nx = 2 + int(hb % 3u), ny = 2 + int((hb >> 4) % 2u);
  const int lx = std::min(nx - 1, int(u / (bw / nx))), ly = std::min(ny - 1, int(v / (bh / ny)));
  const double lw = bw / nx, lh = bh / ny, lu = u - lx * lw, lv = v - ly * lh;
  const uint32_t hl = hash3(bx * 8 + lx, by * 8 + ly, seed + 11);
  const double setback = 1.5 + 3 * unit(hl);
  if (lu < setback || lv < setback || lu > lw - setback || lv > lh - setback) return terrain + 0.1;  // yard
  const double tall = u01(hl, 3);
  const double eaves = 4 + (tall > 0.97 ? 40 + 40 * u01(hl, 11) : 3 * (1 + int(u01(hl, 7) * 5)));
  if (hash3(hl, 20, 3) % 3u == 0 || eaves > 30) return terrain + eaves;  // flat roof
  // Gabled roof along the longer side of the footprint.
  const double fw = lw - 2 * setback, fh = lh - 2 * setback, pu = lu - setback, pv = lv - setback;
  const double ridge = 0.45 * std::min(fw, fh);
  const double across = fw >= fh ? std::abs(pv - fh / 2) : std::abs(pu - fw / 2);
  return terrain + eaves + ridge * (1 - across / (std::min(fw, fh) / 2));
}

namespace {

class CitySource final : public RasterSource {
 public:
  explicit CitySource(const CityParams& p) : p_(p) {
    const geo::Crs crs = geo::Crs::utm(32, true, "SYNTHETIC city on WGS 84 / UTM zone 32N");
    georef_ = geo::Georef(crs, {400000.0, p.cellM, 5720000.0, -p.cellM}, p.width, p.height);
    name_ = "synthetic:city:" + std::to_string(p.width) + "x" + std::to_string(p.height);
    threads_ = p.threads > 0 ? p.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  }
  const geo::Georef& georef() const override { return georef_; }
  const std::string& name() const override { return name_; }
  void readRows(int64_t row0, int64_t count, float* dst) override {
    const int64_t w = width();
    synth::parallelRows(
        count,
        [&](int64_t r) {
          for (int64_t c = 0; c < w; ++c)
            dst[r * w + c] =
                float(syntheticCityHeight((double(c) + 0.5) * p_.cellM, (double(row0 + r) + 0.5) * p_.cellM, p_.seed));
        },
        threads_);
  }

 private:
  CityParams p_;
  geo::Georef georef_;
  std::string name_;
  int threads_ = 1;
};

}  // namespace

std::unique_ptr<RasterSource> makeSyntheticCity(const CityParams& p) { return std::make_unique<CitySource>(p); }

}  // namespace tc::layers
