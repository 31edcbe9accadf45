// CPU reference ray caster (app/reference): values on small in-memory stores, and the exact mode
// against a brute-force intersection with every level-0 box. No GPU.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "app/reference/CpuRayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "layers/RasterSource.h"
#include "tests/RefcastSupport.h"

namespace {

using namespace tc::test;

// --- brute force, written apart from the caster: closed slabs, every level-0 box -------------

struct Range {
  double a, b;
};

Range slab(double o, double d, double lo, double hi) {
  if (d == 0) return o >= lo && o <= hi ? Range{-kInf, kInf} : Range{kInf, -kInf};
  const double t1 = (lo - o) / d, t2 = (hi - o) / d;
  return {std::min(t1, t2), std::max(t1, t2)};
}

Range boxHit(glm::dvec3 o, glm::dvec3 d, glm::dvec3 lo, glm::dvec3 hi) {
  const Range x = slab(o.x, d.x, lo.x, hi.x), y = slab(o.y, d.y, lo.y, hi.y), z = slab(o.z, d.z, lo.z, hi.z);
  return {std::max({x.a, y.a, z.a}), std::min({x.b, y.b, z.b})};
}

std::string describe(glm::dvec3 o, glm::dvec3 d) {
  std::ostringstream s;
  s << std::setprecision(17) << "o = (" << o.x << ", " << o.y << ", " << o.z << "), d = (" << d.x << ", " << d.y << ", "
    << d.z << ")";
  return s.str();
}

/// Smallest t at which the ray is inside a level-0 box, within the DSM box; +inf for none.
double bruteForceT(const TestStore& ts, glm::dvec3 o, glm::dvec3 d, double scale) {
  const auto& m = ts.manifest();
  const Range dsm = boxHit(o, d, {0, 0, m.hMinM * scale}, {double(ts.width), double(ts.height), m.hMaxM * scale});
  const double tIn = std::max(dsm.a, 0.0), tOut = dsm.b;
  if (!(tIn < tOut) || !(tOut > 0)) return kInf;
  double best = kInf;
  for (int64_t r = 0; r < ts.height; ++r)
    for (int64_t c = 0; c < ts.width; ++c) {
      const float h = ts.sample(c, r);
      if (std::isnan(h)) continue;
      const Range b =
          boxHit(o, d, {double(c), double(r), m.hMinM * scale}, {double(c + 1), double(r + 1), double(h) * scale});
      const double a = std::max(b.a, tIn), e = std::min(b.b, tOut);
      if (a <= e) best = std::min(best, a);
    }
  return best;
}

// --- 1: flat plane, straight down --------------------------------------------------------------

// A plane at 100 m with one sample at 0 m in a far corner (the DSM box has a thickness; a DSM with
// H_min == H_max is tested in test_extremes).
std::unique_ptr<TestStore> planeStore() {
  return makeStore(64, 64, filled(64, 64, [](int64_t c, int64_t r) { return c == 0 && r == 0 ? 0.f : 100.f; }), 16);
}

TEST(CpuReference, FlatPlaneStraightDownExact) {
  auto ts = planeStore();
  ASSERT_EQ(ts->manifest().levelCount(), 3);
  const Camera cam = lookCam({32.25, 20.75, 1000}, {0, 0, -1}, 65, 65);
  const CastHit hit = castPixel(*ts->pyramid, cam, 32, 32, opts(LodRule::Exact, kNoCap));
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 900.0, 1e-9);
  EXPECT_NEAR(hit.heightM, 100.0, 1e-9);
  EXPECT_NEAR(hit.col, 32.25, 1e-9);
  EXPECT_NEAR(hit.row, 20.75, 1e-9);
  EXPECT_EQ(hit.level, 0);
  // Straight down through the top of one box per level: top, then one child per level.
  EXPECT_EQ(hit.steps, 3);
}

TEST(CpuReference, FlatPlaneHeightScaleAndPaperLod) {
  auto ts = planeStore();
  const Camera cam = lookCam({32.25, 20.75, 1000}, {0, 0, -1}, 65, 65);
  const CastHit s2 = castPixel(*ts->pyramid, cam, 32, 32, opts(LodRule::Exact, kNoCap, 2.0));
  ASSERT_TRUE(s2.hit);
  EXPECT_NEAR(s2.t, 800.0, 1e-9);  // box top at 200 scaled units
  EXPECT_NEAR(s2.heightM, 100.0, 1e-9);
  // Far away, the paper's rule stops at the top level (every box top is at 100 m here).
  const CastHit paper = castPixel(*ts->pyramid, cam, 32, 32, opts(LodRule::Paper));
  ASSERT_TRUE(paper.hit);
  EXPECT_NEAR(paper.t, 900.0, 1e-9);
  EXPECT_EQ(paper.level, 2);
  EXPECT_EQ(paper.steps, 1);
}

TEST(CpuReference, FlatPlaneThroughMakeCamera) {
  auto ts = planeStore();
  const tc::geo::Georef g = ts->manifest().georef();
  const tc::geo::LatLon ll = g.gridToGeo({32.25, 20.75});
  const Camera cam = tc::geo::makeCamera(g, {ll.latDeg, ll.lonDeg, 1000, 0, -90, 0}, 45, 65, 65);
  EXPECT_NEAR(cam.posGrid.x, 32.25, 1e-6);
  EXPECT_NEAR(cam.posGrid.y, 20.75, 1e-6);
  const CastHit hit = castPixel(*ts->pyramid, cam, 32, 32, opts(LodRule::Exact));
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 900.0, 1e-6);
  EXPECT_NEAR(hit.col, 32.25, 1e-6);
  EXPECT_NEAR(hit.row, 20.75, 1e-6);
  EXPECT_EQ(hit.level, 0);
}

// --- 2: one tall column ------------------------------------------------------------------------

std::unique_ptr<TestStore> columnStore() {
  return makeStore(32, 32, filled(32, 32, [](int64_t c, int64_t r) { return c == 16 && r == 16 ? 500.f : 0.f; }), 16);
}

TEST(CpuReference, TallColumnFromTheSide) {
  auto ts = columnStore();
  // Level ray due east along row 16.5 at 250 m: it meets the column's west face at x = 16.
  const Camera cam = lookCam({-20, 16.5, 250}, {1, 0, 0}, 65, 65);
  const CastHit hit = castPixel(*ts->pyramid, cam, 32, 32, opts(LodRule::Exact, kNoCap));
  ASSERT_TRUE(hit.hit);
  EXPECT_NEAR(hit.t, 36.0, 1e-12);
  EXPECT_NEAR(hit.col, 16.0, 1e-12);
  EXPECT_NEAR(hit.row, 16.5, 1e-12);
  EXPECT_NEAR(hit.heightM, 250.0, 1e-12);
  EXPECT_EQ(hit.level, 0);
  // Just above the column the level ray crosses everything (the ground is at 0).
  const Camera above = lookCam({-20, 16.5, 500.001}, {1, 0, 0}, 65, 65);
  EXPECT_FALSE(castPixel(*ts->pyramid, above, 32, 32, opts(LodRule::Exact, kNoCap)).hit);
}

TEST(CpuReference, TallColumnImageHitsLieOnBoxFaces) {
  auto ts = columnStore();
  const Camera cam = lookAt({-30, -25, 300}, {16.5, 16.5, 150}, 48, 48, 30);
  int onColumn = 0, onGround = 0;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const CastHit h = castPixel(*ts->pyramid, cam, px, py, opts(LodRule::Exact, kNoCap));
      if (!h.hit) continue;
      EXPECT_EQ(h.level, 0);
      const double e = 1e-9;
      const bool inColumn = h.col >= 16 - e && h.col <= 17 + e && h.row >= 16 - e && h.row <= 17 + e &&
                            h.heightM <= 500 + e && h.heightM >= -e;
      if (inColumn) {
        const double face = std::min({std::abs(h.col - 16), std::abs(h.col - 17), std::abs(h.row - 16),
                                      std::abs(h.row - 17), std::abs(h.heightM - 500)});
        EXPECT_LT(face, 1e-9) << "pixel " << px << "," << py << " inside the column box";
        ++onColumn;
      } else {
        EXPECT_NEAR(h.heightM, 0.0, 1e-9) << "pixel " << px << "," << py;
        ++onGround;
      }
    }
  EXPECT_GT(onColumn, 20);
  EXPECT_GT(onGround, 20);
}

TEST(CpuReference, ZeroDirectionOnBorderBelongsToCellAhead) {
  // A zero direction component (either sign of zero) counts as positive: a ray exactly on a
  // border lies in the cell on the + side of it.
  auto ts = columnStore();  // column at cell (16, 16)
  const CastOptions o = opts(LodRule::Exact, kNoCap);
  // Looking east, local d.y = +0 becomes grid d.y = -0: row 16.0 is in row 16, row 17.0 in 17.
  const CastHit h16 = castPixel(*ts->pyramid, lookCam({-20, 16.0, 250}, {1, 0, 0}, 65, 65), 32, 32, o);
  ASSERT_TRUE(h16.hit);
  EXPECT_EQ(h16.t, 36.0);
  EXPECT_FALSE(castPixel(*ts->pyramid, lookCam({-20, 17.0, 250}, {1, 0, 0}, 65, 65), 32, 32, o).hit);
  EXPECT_TRUE(castPixel(*ts->pyramid, lookCam({-20, 16.999999, 250}, {1, 0, 0}, 65, 65), 32, 32, o).hit);
  // Looking north (grid d = (0, -1, 0)): column 16.0 is in column 16, 17.0 in 17.
  const CastHit n16 = castPixel(*ts->pyramid, lookCam({16.0, 50, 250}, {0, 1, 0}, 65, 65), 32, 32, o);
  ASSERT_TRUE(n16.hit);
  EXPECT_EQ(n16.t, 33.0);
  EXPECT_EQ(n16.row, 17.0);
  EXPECT_FALSE(castPixel(*ts->pyramid, lookCam({17.0, 50, 250}, {0, 1, 0}, 65, 65), 32, 32, o).hit);
}

TEST(CpuReference, CornerTouchIsNotAHit) {
  // A diagonal ray through the grid corners (k, k) enters cell (16, 16) at its corner and only
  // touches (16, 15) and (15, 16) there: the cell-entering rule visits (15, 15) then (16, 16).
  struct Case {
    int64_t col, row;
    bool hit;
  };
  for (const Case k : {Case{16, 16, true}, Case{16, 15, false}, Case{15, 16, false}}) {
    auto ts = makeStore(
        32, 32, filled(32, 32, [&](int64_t c, int64_t r) { return c == k.col && r == k.row ? 500.f : 0.f; }), 16);
    // Local (1, -1, 0) is grid (1, 1, 0) exactly.
    const Camera cam = lookCam({-4, -4, 250}, {1, -1, 0}, 65, 65);
    const CastHit h = castPixel(*ts->pyramid, cam, 32, 32, opts(LodRule::Exact, kNoCap));
    EXPECT_EQ(h.hit, k.hit) << k.col << "," << k.row;
    if (k.hit) {
      EXPECT_NEAR(h.col, 16.0, 1e-12);
      EXPECT_NEAR(h.row, 16.0, 1e-12);
    }
  }
}

// --- 3: exact mode == brute force --------------------------------------------------------------

struct GridCase {
  int64_t w, h;
  int tile;
  double scale;
};

void bruteForceCompare(const GridCase& gc, uint32_t seed, bool checkCounts = true) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  // 10% nodata, 10% at exactly 0 m = H_min (boxes of no thickness: their top is the DSM box
  // bottom, met only at t_out), the rest 0..20 m.
  auto data = filled(gc.w, gc.h, [&](int64_t, int64_t) {
    const double k = u01(rng);
    return k < 0.1 ? kNaN : k < 0.2 ? 0.f : float(20 * u01(rng));
  });
  auto ts = makeStore(gc.w, gc.h, data, gc.tile);
  const double W = double(gc.w), H = double(gc.h), S = gc.scale;
  const auto& m = ts->manifest();
  ASSERT_GE(m.levelCount(), 2);
  std::vector<std::pair<int64_t, int64_t>> valid;
  for (int64_t r = 0; r < gc.h; ++r)
    for (int64_t c = 0; c < gc.w; ++c)
      if (!std::isnan(ts->sample(c, r))) valid.emplace_back(c, r);
  // The tallest tenth: grazing rays over them often leave the DSM without a hit.
  std::vector<std::pair<int64_t, int64_t>> tall = valid;
  std::sort(tall.begin(), tall.end(), [&](const auto& a, const auto& b) {
    return ts->sample(a.first, a.second) > ts->sample(b.first, b.second);
  });
  tall.resize(tall.size() / 10);

  int hits = 0, misses = 0, grazingHits = 0, grazingMisses = 0, hMinHits = 0;
  const CastOptions o = opts(LodRule::Exact, kNoCap, S);
  for (int i = 0; i < 600; ++i) {
    // Anisotropic local frames on odd rays: the grid direction then differs from the local one.
    const double rx = i % 2 ? 1.0 : 2.0, ry = i % 2 ? 1.0 : 0.5;
    glm::dvec3 pos, dirLocal;
    const bool grazing = i >= 300;
    if (!grazing) {
      pos = {-10 + (W + 20) * u01(rng), -10 + (H + 20) * u01(rng), -5 + 35 * S * u01(rng)};
      dirLocal = {u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.7};
    } else {
      // Nearly level rays through a point just above, on, or just below a box top.
      const auto& pool = i % 3 == 0 ? tall : valid;
      const auto [c, r] = pool[size_t(rng() % pool.size())];
      const double offsets[] = {1e-7, -1e-7, 1e-4, -1e-4, 0.0, 0.01};
      const glm::dvec3 target{double(c) + u01(rng), double(r) + u01(rng),
                              double(ts->sample(c, r)) * S + offsets[rng() % 6]};
      const double az = 2 * std::numbers::pi * u01(rng);
      const double elev = std::pow(10.0, -6 + 4 * u01(rng)) * (u01(rng) < 0.8 ? -1 : 1);
      dirLocal = {std::cos(az) * std::cos(elev), std::sin(az) * std::cos(elev), std::sin(elev)};
      const glm::dvec3 dGrid{dirLocal.x / rx, -dirLocal.y / ry, dirLocal.z};
      pos = target - (5 + 40 * u01(rng)) * dGrid;
    }
    const Camera cam = lookCam(pos, dirLocal, 1, 1, 45, rx, ry);
    const glm::dvec3 d = cam.localToGridDir(cam.rayLocal(0.5, 0.5));
    const double want = bruteForceT(*ts, pos, d, S);
    const CastHit got = castPixel(*ts->pyramid, cam, 0, 0, o);
    ASSERT_EQ(got.hit, want < kInf) << "ray " << i << " seed " << seed << " want t " << want << " got t " << got.t
                                    << ": " << describe(pos, d);
    if (!got.hit) {
      ++misses;
      if (grazing) ++grazingMisses;
      continue;
    }
    if (std::abs(got.heightM) < 1e-9) ++hMinHits;
    ++hits;
    if (grazing) ++grazingHits;
    EXPECT_NEAR(got.t, want, 1e-9) << "ray " << i << " seed " << seed << ": " << describe(pos, d);
    EXPECT_EQ(got.level, 0);
    // The hit point lies on the ray, inside a valid level-0 box.
    const glm::dvec3 p = pos + got.t * d;
    EXPECT_NEAR(got.col, p.x, 1e-9);
    EXPECT_NEAR(got.row, p.y, 1e-9);
    EXPECT_NEAR(got.heightM * S, p.z, 1e-9);
    bool inValidBox = false;
    for (int64_t r = int64_t(std::floor(p.y - 1e-9)); r <= int64_t(std::floor(p.y + 1e-9)); ++r)
      for (int64_t c = int64_t(std::floor(p.x - 1e-9)); c <= int64_t(std::floor(p.x + 1e-9)); ++c)
        if (c >= 0 && r >= 0 && c < gc.w && r < gc.h && !std::isnan(ts->sample(c, r)) &&
            p.z <= double(ts->sample(c, r)) * S + 1e-9)
          inValidBox = true;
    EXPECT_TRUE(inValidBox) << "ray " << i;
  }
  if (!checkCounts) return;
  EXPECT_GT(hits, 100) << "too few rays hit to mean anything";
  EXPECT_GT(grazingHits, 50);
  EXPECT_GT(grazingMisses, 5);
  EXPECT_GT(misses, 50);
  EXPECT_GT(hMinHits, 3);
}

TEST(CpuReference, ExactModeMatchesBruteForce40x30) { bruteForceCompare({40, 30, 16, 1.0}, 1); }
TEST(CpuReference, ExactModeMatchesBruteForceOddSizeScaled) { bruteForceCompare({37, 23, 16, 1.5}, 2); }
TEST(CpuReference, ExactModeMatchesBruteForceWideTopLevel) {
  // 64 x 32 with 32-texel tiles: two levels, the top one 32 x 16 cells (walked by the DDA).
  bruteForceCompare({64, 32, 32, 1.0}, 3);
}

// --- 5: nodata ---------------------------------------------------------------------------------

TEST(CpuReference, NodataIsNeverHit) {
  // 10 m everywhere but an 8 x 8 hole at cols/rows 8..15 and a 20 m sample far away.
  auto ts = makeStore(32, 32,
                      filled(32, 32,
                             [](int64_t c, int64_t r) {
                               if (c >= 8 && c < 16 && r >= 8 && r < 16) return kNaN;
                               return c == 30 && r == 30 ? 20.f : 10.f;
                             }),
                      16);
  const HeightPyramid& pyr = *ts->pyramid;
  EXPECT_TRUE(std::isnan(pyr.at(1, 5, 5)));  // all four children nodata
  EXPECT_EQ(pyr.at(1, 3, 3), 10.f);
  for (LodRule rule : {LodRule::Exact, LodRule::Paper, LodRule::Pixel}) {
    const Camera down = lookCam({11.5, 11.5, 100}, {0, 0, -1}, 65, 65);
    EXPECT_FALSE(castPixel(pyr, down, 32, 32, opts(rule, kNoCap)).hit);
    const Camera beside = lookCam({5.5, 11.5, 100}, {0, 0, -1}, 65, 65);
    const CastHit b = castPixel(pyr, beside, 32, 32, opts(rule, kNoCap));
    ASSERT_TRUE(b.hit);
    EXPECT_NEAR(b.heightM, 10.0, 1e-9);
  }
  // A view into the hole: every exact hit is in a valid box.
  const Camera cam = lookAt({-5, 30, 40}, {12, 12, 5}, 48, 48, 40);
  int hits = 0, misses = 0;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const CastHit h = castPixel(pyr, cam, px, py, opts(LodRule::Exact, kNoCap));
      if (!h.hit) {
        ++misses;
        continue;
      }
      ++hits;
      bool valid = false;
      for (double dx : {-1e-9, 1e-9})
        for (double dy : {-1e-9, 1e-9}) {
          const float v = pyr.at(0, int64_t(std::floor(h.col + dx)), int64_t(std::floor(h.row + dy)));
          if (!std::isnan(v) && h.heightM <= double(v) + 1e-9) valid = true;
        }
      EXPECT_TRUE(valid) << px << "," << py << " hit at " << h.col << "," << h.row;
    }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 10);  // rays that fall into the hole
}

// --- 6: step cap -------------------------------------------------------------------------------

TEST(CpuReference, StepCapTurnsGrazingRayIntoMiss) {
  // Row 0 is flat at 0, but every 2x2 block holds a 1 m sample (odd col, odd row): every box
  // above level 0 along row 0 reaches 1 m, the level-0 boxes of row 0 only 0 m.
  auto ts = makeStore(256, 16, filled(256, 16, [](int64_t c, int64_t r) { return c % 2 && r % 2 ? 1.f : 0.f; }), 16);
  ASSERT_EQ(ts->manifest().levelCount(), 5);
  // From (-1, 0.5, 0.6) east, descending to the ground at col 250.
  const double e = std::atan(0.6 / 251.0);
  const Camera cam = lookCam({-1, 0.5, 0.6}, {std::cos(e), 0, -std::sin(e)}, 1, 1);
  const CastHit full = castPixel(*ts->pyramid, cam, 0, 0, opts(LodRule::Exact, kNoCap));
  ASSERT_TRUE(full.hit);
  EXPECT_NEAR(full.col, 250.0, 1e-9);
  EXPECT_NEAR(full.t, 0.6 / std::sin(e), 1e-9);
  EXPECT_EQ(full.level, 0);
  EXPECT_GT(full.steps, 400);
  // The default cap (2 * 16) discards it; a cap of exactly its steps keeps it, one less does not.
  EXPECT_FALSE(castPixel(*ts->pyramid, cam, 0, 0, opts(LodRule::Exact)).hit);
  const CastHit atCap = castPixel(*ts->pyramid, cam, 0, 0, opts(LodRule::Exact, full.steps));
  EXPECT_TRUE(atCap.hit);
  EXPECT_EQ(atCap.t, full.t);
  EXPECT_FALSE(castPixel(*ts->pyramid, cam, 0, 0, opts(LodRule::Exact, full.steps - 1)).hit);
}

// --- the pyramid ------------------------------------------------------------------------------

TEST(CpuReference, PyramidHoldsMaxOfLevelZero) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  const int64_t w = 40, h = 30;
  auto ts = makeStore(
      w, h, filled(w, h, [&](int64_t, int64_t) { return u01(rng) < 0.2 ? kNaN : float(100 * u01(rng)); }), 16);
  const auto& m = ts->manifest();
  const HeightPyramid& pyr = *ts->pyramid;
  for (int l = 0; l < m.levelCount(); ++l) {
    const int64_t s = int64_t(1) << l;
    ASSERT_EQ(m.levels[size_t(l)].width, (w + s - 1) / s);
    for (int64_t cy = 0; cy < m.levels[size_t(l)].height; ++cy)
      for (int64_t cx = 0; cx < m.levels[size_t(l)].width; ++cx) {
        float mx = kNaN;
        for (int64_t r = cy * s; r < std::min(h, (cy + 1) * s); ++r)
          for (int64_t c = cx * s; c < std::min(w, (cx + 1) * s); ++c) mx = std::fmax(mx, ts->sample(c, r));
        const float got = pyr.at(l, cx, cy);
        if (std::isnan(mx)) {
          EXPECT_TRUE(std::isnan(got)) << l << "/" << cx << "/" << cy;
        } else {
          EXPECT_EQ(got, mx) << l << "/" << cx << "/" << cy;
        }
      }
    EXPECT_TRUE(std::isnan(pyr.at(l, -1, 0)));
    EXPECT_TRUE(std::isnan(pyr.at(l, m.levels[size_t(l)].width, 0)));
    EXPECT_TRUE(std::isnan(pyr.at(l, 0, m.levels[size_t(l)].height)));
  }
  EXPECT_TRUE(std::isnan(pyr.at(m.levelCount(), 0, 0)));
}

TEST(CpuReference, DamagedTileThrowsNamingIt) {
  auto ts = makeStore(40, 30, filled(40, 30, [](int64_t c, int64_t r) { return float(c + r); }), 16, 1,
                      /*loadPyramid=*/false);
  const auto& m = ts->manifest();
  {
    // Flip a byte inside tile (1, 0) of level 0.
    const std::string f = ts->path + "/" + tc::clipmap::levelFileName(0);
    std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(std::streamoff(m.tileBytes() + 100));
    io.put('\x5a');
  }
  try {
    HeightPyramid pyr(*ts->store);
    FAIL() << "no exception";
  } catch (const tc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("tile 0/1/0: checksum mismatch"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(ts->path, 0), 0u) << e.what();
  }
}

TEST(CpuReference, MissesOutsideAndBehind) {
  auto ts = columnStore();
  // Looking away from the DSM, and from inside-out past it.
  const Camera away = lookCam({-20, 16.5, 250}, {-1, 0, 0}, 65, 65);
  const CastHit a = castPixel(*ts->pyramid, away, 32, 32, opts(LodRule::Exact));
  EXPECT_FALSE(a.hit);
  EXPECT_EQ(a.steps, 0);
  // Zero direction component with the origin outside that slab: a miss.
  const Camera beside = lookCam({-20, 40, 250}, {1, 0, 0}, 65, 65);
  EXPECT_FALSE(castPixel(*ts->pyramid, beside, 32, 32, opts(LodRule::Exact)).hit);
  // Looking straight up from inside the DSM box: nothing above.
  const Camera up = lookCam({5.5, 5.5, 100}, {0, 0, 1}, 65, 65);
  EXPECT_FALSE(castPixel(*ts->pyramid, up, 32, 32, opts(LodRule::Exact, kNoCap)).hit);
}

}  // namespace
