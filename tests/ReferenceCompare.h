#pragma once
// A GPU frame against the CPU reference, pixel by pixel: the counts the GPU tests assert on.

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "app/reference/CpuRayCaster.h"
#include "app/render/RayCaster.h"

namespace tc::test {

struct Agreement {
  int rays = 0;
  int maskAgree = 0;  ///< hit on both or on neither
  int bothHit = 0;
  int posWithinCell = 0;  ///< of bothHit: col and row within one cell of the coarser of the two levels
  int levelEqual = 0;     ///< of bothHit: the GPU's level is the reference's
  int coarse = 0;         ///< of bothHit: the GPU stopped above level 0
  double maskFraction() const { return double(maskAgree) / std::max(rays, 1); }
  double posFraction() const { return double(posWithinCell) / std::max(bothHit, 1); }
  double levelFraction() const { return double(levelEqual) / std::max(bothHit, 1); }
  Agreement& operator+=(const Agreement& o) {
    rays += o.rays, maskAgree += o.maskAgree, bothHit += o.bothHit, posWithinCell += o.posWithinCell;
    levelEqual += o.levelEqual, coarse += o.coarse;
    return *this;
  }
};

/// Casts every pixel of `cam` with the reference and compares it with frame f (rendered from the
/// same pose). wrapColumns > 0: columns that differ by a multiple of it are the same place.
inline Agreement compareWithReference(const render::Frame& f, const reference::HeightPyramid& pyr,
                                      const reference::Pinhole& cam, const reference::CastOptions& co,
                                      int64_t wrapColumns = 0) {
  Agreement a;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const size_t i = size_t(py) * size_t(cam.width) + size_t(px);
      const reference::CastHit c = reference::castPixel(pyr, cam, px, py, co);
      const bool gh = f.info[4 * i + 2] > 0.5f;
      ++a.rays;
      a.maskAgree += gh == c.hit;
      if (!gh || !c.hit) continue;
      ++a.bothHit;
      const int level = int(f.info[4 * i]);
      const double cell = std::ldexp(1.0, std::max(level, c.level));
      double dc = double(f.hit[4 * i]) - c.col;
      if (wrapColumns > 0) dc = std::remainder(dc, double(wrapColumns));
      a.posWithinCell += std::abs(dc) <= cell && std::abs(double(f.hit[4 * i + 1]) - c.row) <= cell;
      a.levelEqual += level == c.level;
      a.coarse += level > 0;
    }
  return a;
}

}  // namespace tc::test
