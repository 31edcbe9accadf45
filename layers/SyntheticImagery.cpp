// SYNTHETIC imagery for the colour layers' scale tests (issue 13): a Blue-Marble-size world image
// and a 0.1 m city orthophoto, which no real dataset here provides.
#include <algorithm>
#include <cstdio>
#include <cstring>

#include "geo/Error.h"
#include "layers/ColorImage.h"

namespace tc::layers {

namespace {

/// Coloured cells of 61 texels (a hash of the cell picks the hue) over a diagonal gradient, and
/// a one-texel grid line every 1024 texels: any misplaced tile or level shows.
class SyntheticImagery final : public ColorSource {
 public:
  void readRows(int64_t row0, int64_t count, uint8_t* dst) override {
    for (int64_t r = 0; r < count; ++r) {
      const int64_t y = row0 + r;
      uint8_t* o = dst + size_t(r) * size_t(width) * 4;
      for (int64_t x = 0; x < width; ++x, o += 4) {
        uint32_t h = uint32_t(x / 61) * 0x9E3779B1u ^ uint32_t(y / 61) * 0x85EBCA77u;
        h ^= h >> 15;
        h *= 0x2C1B3C6Du;
        h ^= h >> 12;
        const bool line = x % 1024 == 0 || y % 1024 == 0;
        const uint8_t g = uint8_t((x + y) * 255 / (width + height));
        o[0] = line ? 255 : uint8_t((h & 0xff) / 2 + g / 2);
        o[1] = line ? 255 : uint8_t(((h >> 8) & 0xff) / 2 + g / 4);
        o[2] = line ? 255 : uint8_t(((h >> 16) & 0xff) / 2 + (255 - g) / 2);
        o[3] = 255;
      }
    }
  }
};

}  // namespace

std::unique_ptr<ColorSource> openSyntheticImagery(const std::string& spec, const geo::Crs& crs,
                                                  const std::array<double, 4>& extent) {
  const std::string prefix = "synthetic:imagery:";
  if (spec.rfind(prefix, 0) != 0) return nullptr;
  long long w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(spec.c_str() + prefix.size(), "%lldx%lld%c", &w, &h, &tail) != 2 || w < 1 || h < 1 ||
      w > (1ll << 31) - 1 || h > (1ll << 31) - 1)
    throw Error("'" + printable(spec) + "': give synthetic:imagery:WxH (texels, each 1 .. 2^31 - 1)");
  auto s = std::make_unique<SyntheticImagery>();
  s->source = spec + " (SYNTHETIC)";
  s->width = w;
  s->height = h;
  s->crs = crs;
  auto [west, south, east, north] = extent;
  if (crs.kind == geo::CrsKind::Geographic) {  // a global store's half cells beyond the poles
    south = std::max(south, -90.0);
    north = std::min(north, 90.0);
  }
  s->transform = {west, (east - west) / double(w), north, -(north - south) / double(h)};
  try {
    (void)geo::Georef(s->crs, s->transform, s->width, s->height);
  } catch (const std::exception& e) {
    throw Error("'" + printable(spec) + "': " + e.what());
  }
  return s;
}

}  // namespace tc::layers
