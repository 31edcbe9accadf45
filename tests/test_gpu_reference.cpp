// The GPU ray caster against the independent CPU reference, pixel by pixel, on the real stores
// (ETOPO5, SRTM3, Olinda): hit masks, hit positions within one cell of the hit's level, the hit
// level itself, and in exact mode every hit on a level-0 box face with no box crossed before it.
// The reference places its own camera from the same pose (reference::Pinhole), so the renderer's
// camera model is checked too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "app/reference/CpuRayCaster.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "tests/GpuSupport.h"
#include "tests/RefcastSupport.h"
#include "tests/ReferenceCompare.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

struct Shot {
  std::string what;
  double col, row, altM, headingDeg, pitchDeg, rollDeg = 0, fovDeg = 50, heightScale = 1;
  render::LodMode lod = render::LodMode::Paper;
  double bias = 0;
};

/// Twelve-plus cameras placed from a store's own extent (grid units), so each store gets the
/// same kinds of view: straight down, oblique, grazing near the horizon, inside the DSM's box,
/// far outside it, looking up, across tile corners (level borders follow from the LOD).
std::vector<Shot> shotsFor(const clipmap::Manifest& m) {
  const geo::Georef g = m.georef();
  const double W = double(m.width), H = double(m.height);
  const double spanM = std::max(W * g.metresPerColumn(), H * g.metresPerRow());
  const double top = m.hMaxM, mid = 0.5 * (m.hMinM + m.hMaxM);
  const double tc = std::min(W * 0.5, double(m.tileW)), tr = std::min(H * 0.5, double(m.tileH));
  std::vector<Shot> s = {
      {"straight down", W / 2, H / 2, top + 0.8 * spanM, 0, -90},
      {"oblique from the south", W / 2, H * 0.95, top + 0.15 * spanM, 0, -30},
      {"grazing near the horizon", W * 0.3, H * 0.7, top + 0.002 * spanM, 60, -1.5},
      {"level flight at the box top", W * 0.5, H * 0.9, top + 1, 10, 0},
      {"inside the box", W * 0.4, H * 0.4, mid + 0.4 * (top - mid), 135, -10},
      {"inside the box looking up", W * 0.6, H * 0.3, mid + 0.45 * (top - mid), 250, 25},
      {"far outside, straight down", W / 2, H / 2, top + 20 * spanM, 0, -90, 0, 10},
      {"tile corner, diagonal", tc, tr, top + 0.05 * spanM, 45, -45},
      {"tile corner from above, rolled", tc + 0.5, tr - 0.5, top + 0.03 * spanM, 200, -60, 20},
      {"height scale 5", W * 0.5, H * 0.8, top * 5 + 0.1 * spanM, 20, -25, 0, 50, 5},
      {"pixel LOD rule", W * 0.5, H * 0.95, top + 0.1 * spanM, 350, -20, 0, 60, 1, render::LodMode::Pixel},
      {"paper rule with bias 1", W * 0.2, H * 0.5, top + 0.1 * spanM, 80, -20, 0, 60, 1, render::LodMode::Paper, 1},
      {"narrow field of view, long range", W * 0.1, H * 0.9, top + 0.05 * spanM, 45, -8, 0, 8},
  };
  if (!g.wrapsLongitude())  // a global grid has no outside in longitude
    s.push_back({"far outside to the west", -1.5 * W, H / 2, top + 0.3 * spanM, 90, -12});
  return s;
}

struct Stats {
  int rays = 0, maskAgree = 0, bothHit = 0, posWithinCell = 0, levelEqual = 0, stepsEqual = 0;
};

class GpuVsCpu : public test::GlSuite<::testing::TestWithParam<std::string>> {};

reference::LodRule toRule(render::LodMode m) {
  return m == render::LodMode::Paper   ? reference::LodRule::Paper
         : m == render::LodMode::Pixel ? reference::LodRule::Pixel
                                       : reference::LodRule::Exact;
}

/// True if grid point (col, row, z scaled) lies on the surface of some level-0 box (within eps)
/// — its top face or a side face — and inside no box by more than eps.
bool onLevelZeroBoxFace(const reference::HeightPyramid& pyr, double col, double row, double z, double S, double epsXY,
                        double epsZ) {
  bool onFace = false;
  for (int64_t cy = int64_t(std::floor(row - epsXY)); cy <= int64_t(std::floor(row + epsXY)); ++cy)
    for (int64_t cx = int64_t(std::floor(col - epsXY)); cx <= int64_t(std::floor(col + epsXY)); ++cx) {
      const float h = pyr.at(0, cx, cy);
      if (std::isnan(h)) continue;
      const double top = double(h) * S;
      if (z > top + epsZ) continue;  // above this box
      const bool strictlyInside = col > double(cx) + epsXY && col < double(cx + 1) - epsXY &&
                                  row > double(cy) + epsXY && row < double(cy + 1) - epsXY;
      if (strictlyInside && z < top - epsZ) return false;  // buried in a box
      onFace = true;
    }
  return onFace;
}

/// Walks the level-0 cells the ray crosses before tHit and returns false if it passes through
/// any box there. The GPU's t carries float error (~1e-7 relative): the last epsT metres before
/// its hit are not held against it, so a side-face hit reported a hair late still counts.
bool clearBeforeHit(const reference::HeightPyramid& pyr, glm::dvec3 o, glm::dvec3 d, double tIn, double tHitGpu,
                    double S, double epsZ) {
  const double tHit = tHitGpu - (1e-6 * tHitGpu + 1e-3);
  const clipmap::Manifest& m = pyr.manifest();
  double t = tIn;
  glm::dvec3 p = o + t * d;
  int64_t cx = std::clamp<int64_t>(int64_t(std::floor(p.x)), 0, m.width - 1);
  int64_t cy = std::clamp<int64_t>(int64_t(std::floor(p.y)), 0, m.height - 1);
  const int sx = d.x > 0 ? 1 : -1, sy = d.y > 0 ? 1 : -1;
  while (t < tHit) {
    const double bx = d.x != 0 ? ((double(cx) + (sx > 0 ? 1 : 0)) - o.x) / d.x : INFINITY;
    const double by = d.y != 0 ? ((double(cy) + (sy > 0 ? 1 : 0)) - o.y) / d.y : INFINITY;
    const double te = std::min({bx, by, tHit});
    const float h = pyr.at(0, cx, cy);
    if (!std::isnan(h) && std::min(o.z + t * d.z, o.z + te * d.z) < double(h) * S - epsZ && te - t > 1e-9) return false;
    t = te;
    if (bx <= by) cx += sx;
    if (by <= bx) cy += sy;
    if (cx < 0 || cy < 0 || cx >= m.width || cy >= m.height) break;
  }
  return true;
}

double boxEntry(const clipmap::Manifest& m, glm::dvec3 o, glm::dvec3 d, double S) {
  double tin = 0, tout = INFINITY;
  const double lo[3] = {0, 0, m.hMinM * S}, hi[3] = {double(m.width), double(m.height), m.hMaxM * S};
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) continue;
    double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    tin = std::max(tin, std::min(a, b));
    tout = std::min(tout, std::max(a, b));
  }
  return tin;
}

TEST_P(GpuVsCpu, HitMasksPositionsAndExactFaces) {
  const std::string name = GetParam();
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  const reference::HeightPyramid pyr(store);
  const int w = 80, h = 60;
  Stats paper, exact;
  int exactHits = 0, onFace = 0, clear = 0;
  const auto shots = shotsFor(m);
  ASSERT_GE(shots.size(), 12u);
  render::RayCaster caster(store, {});
  for (const Shot& shot : shots)
    for (const bool exactMode : {false, true}) {
      const geo::LatLon ll = g.gridToGeo({shot.col, shot.row});
      const double heading = shot.headingDeg + g.gridConvergenceDeg(ll);  // grid-relative shots
      const geo::CameraPose pose{ll.latDeg, ll.lonDeg, shot.altM, heading, shot.pitchDeg, shot.rollDeg};
      const geo::Camera cam = geo::makeCamera(g, pose, shot.fovDeg, w, h);
      const reference::Pinhole refCam = reference::Pinhole::fromPose(g, pose, shot.fovDeg, w, h);
      render::RenderOptions ro;
      ro.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
      ro.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
      ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
      ro.lod = exactMode ? render::LodMode::Exact : shot.lod;
      ro.lodBias = shot.bias;
      ro.heightScale = shot.heightScale;
      caster.setOptions(ro);
      const render::Frame f = caster.render(cam);
      reference::CastOptions co;
      co.lod = toRule(ro.lod);
      co.lodBias = ro.lodBias;
      co.heightScale = ro.heightScale;
      Stats& st = exactMode ? exact : paper;
      Stats local;
      for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
          const size_t i = size_t(py * w + px);
          const reference::CastHit c = reference::castPixel(pyr, refCam, px, py, co);
          const bool gh = f.info[4 * i + 2] > 0.5f;
          ++local.rays;
          local.maskAgree += gh == c.hit ? 1 : 0;
          // Same traversal (descend, climb, cap) => the same number of boxes visited.
          local.stepsEqual += int(f.info[4 * i + 1]) == c.steps ? 1 : 0;
          if (int(f.info[4 * i + 1]) != c.steps && std::getenv("TC_DEBUG") && (px % 20 == 0) && (py % 20 == 0))
            std::printf("    steps differ: %s px %d py %d gpu %d (hit %d) cpu %d (hit %d)\n", shot.what.c_str(), px, py,
                        int(f.info[4 * i + 1]), int(gh), c.steps, int(c.hit));
          if (!gh || !c.hit) continue;
          ++local.bothHit;
          const int lvl = std::max(int(f.info[4 * i]), c.level);
          const double cell = std::ldexp(1.0, lvl);
          const double dc = std::abs(double(f.hit[4 * i]) - c.col), dr = std::abs(double(f.hit[4 * i + 1]) - c.row);
          local.posWithinCell += (dc <= cell && dr <= cell) ? 1 : 0;
          local.levelEqual += int(f.info[4 * i]) == c.level ? 1 : 0;
          if (exactMode) {
            ++exactHits;
            const glm::dvec3 d = refCam.rayGrid(px + 0.5, py + 0.5);
            const double tg = double(f.hit[4 * i + 3]);
            const double S = ro.heightScale;
            const double zg = double(f.hit[4 * i + 2]) * S;
            // Float tolerances: GPU positions carry ~1e-6 relative error of the distance.
            const double epsZ = 1e-5 * tg + 0.05 * S;
            const double epsXY = 1e-3 + 2e-6 * tg * std::max(std::abs(d.x), std::abs(d.y));
            onFace += onLevelZeroBoxFace(pyr, f.hit[4 * i], f.hit[4 * i + 1], zg, S, epsXY, epsZ) ? 1 : 0;
            const bool ok = clearBeforeHit(pyr, refCam.eyeGrid, d, boxEntry(m, refCam.eyeGrid, d, S), tg, S, epsZ);
            clear += ok ? 1 : 0;
            if (!ok && std::getenv("TC_DEBUG"))
              std::printf("    not clear: %s px %d py %d t_gpu %.9g t_cpu %.9g z %.6g col %.6f row %.6f\n",
                          shot.what.c_str(), px, py, tg, c.t, zg, f.hit[4 * i], f.hit[4 * i + 1]);
          }
        }
      st.rays += local.rays;
      st.maskAgree += local.maskAgree;
      st.bothHit += local.bothHit;
      st.posWithinCell += local.posWithinCell;
      st.levelEqual += local.levelEqual;
      st.stepsEqual += local.stepsEqual;
      std::printf(
          "  %-8s %-36s %-5s hits %4d/%d mask %.4f pos %.4f level %.4f steps %.4f\n", name.c_str(), shot.what.c_str(),
          exactMode ? "exact" : render::toString(shot.lod), local.bothHit, local.rays,
          double(local.maskAgree) / local.rays, local.bothHit ? double(local.posWithinCell) / local.bothHit : 1.0,
          local.bothHit ? double(local.levelEqual) / local.bothHit : 1.0, double(local.stepsEqual) / local.rays);
    }
  for (const Stats* st : {&paper, &exact}) {
    EXPECT_GE(double(st->maskAgree) / st->rays, 0.995);
    EXPECT_GT(st->bothHit, st->rays / 4);  // the shots must actually see terrain
    EXPECT_GE(double(st->posWithinCell) / st->bothHit, 0.995);
    EXPECT_GE(double(st->stepsEqual) / st->rays, 0.99);
    // The level written to the info image is the level of the box that was hit (l_min's rule).
    EXPECT_GE(double(st->levelEqual) / st->bothHit, 0.99) << st->levelEqual << " of " << st->bothHit;
  }
  EXPECT_GT(exactHits, 1000);
  EXPECT_GE(double(onFace) / exactHits, 0.999) << onFace << " of " << exactHits;
  EXPECT_GE(double(clear) / exactHits, 0.999) << clear << " of " << exactHits;
}

INSTANTIATE_TEST_SUITE_P(RealStores, GpuVsCpu, ::testing::Values("etopo5", "srtm3", "olinda"));

// §3.4 takes the largest of a cell box's three projected faces. With the real stores' cells (90 m
// and more) the 1 m side faces never win; on a city-scale grid (0.25 m cells, 1 m of height is four
// cells) seen obliquely they do: the GPU must still stop at the reference's levels.
TEST(GpuVsCpuCityScale, SideFacesSetTheLevelWhereCellsAreSmall) {
  const render::EglContext ctx;
  const auto ts =
      test::makeStore(512, 512,
                      test::filled(512, 512,
                                   [](int64_t c, int64_t r) {
                                     return float(4 + 3 * std::sin(double(c) / 29.0) * std::cos(double(r) / 37.0) +
                                                  double((c / 8 + r / 8) % 3));
                                   }),
                      64, 0.25);
  const geo::Georef g = ts->manifest().georef();
  int both = 0, equal = 0, coarse = 0;
  for (const render::LodMode lod : {render::LodMode::Paper, render::LodMode::Pixel}) {
    render::RenderOptions ro;
    ro.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
    ro.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
    ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    ro.lod = lod;
    render::RayCaster caster(*ts->store, ro);
    reference::CastOptions co;
    co.lod = toRule(lod);
    for (const double pitch : {-12.0, -30.0}) {
      const geo::LatLon ll = g.gridToGeo({256, 500});
      const geo::CameraPose pose{ll.latDeg, ll.lonDeg, 20, g.gridConvergenceDeg(ll) + 10, pitch, 0};
      const render::Frame f = caster.render(geo::makeCamera(g, pose, 50, 96, 64));
      const test::Agreement a =
          test::compareWithReference(f, *ts->pyramid, reference::Pinhole::fromPose(g, pose, 50, 96, 64), co);
      EXPECT_GE(a.maskFraction(), 0.995);
      both += a.bothHit;
      equal += a.levelEqual;
      coarse += a.coarse;
    }
  }
  EXPECT_GT(both, 4 * 96 * 64 / 3);
  EXPECT_GT(coarse, both / 5);  // the views do span levels
  EXPECT_GE(double(equal) / both, 0.99) << equal << " of " << both;
}

// Only a 2x2 active area per level resident: the shader reads tiles only through the texture
// array (toroidal slots) and the tile map, and must stop at l_low where finer tiles are absent.
// The CPU reference gets the same tile map.
TEST(GpuVsCpuResidency, ActiveAreaMatchesReferenceWithTheSameTileMap) {
  const render::EglContext ctx;
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  const reference::HeightPyramid pyr(store);
  render::RenderOptions ro;
  ro.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  ro.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.activeTiles = 2;
  render::RayCaster caster(store, ro);
  test::Agreement all, exact;
  for (const geo::CameraPose pose :
       {geo::CameraPose{46, 10, 400000, 0, -35, 0}, geo::CameraPose{-30, 140, 1500000, 300, -50, 0},
        geo::CameraPose{35, 90, 50000, 90, -15, 0}})
    for (const render::LodMode lod : {render::LodMode::Exact, render::LodMode::Paper}) {
      ro.lod = lod;
      caster.setOptions(ro);
      const render::Frame f = caster.render(geo::makeCamera(g, pose, 50, 96, 64));
      const clipmap::ResidencyPlan& plan = caster.plan();
      ASSERT_FALSE(plan.allResident);
      ASSERT_EQ(plan.slotCount, 4 + 4 + 4 + 2 + 1);  // 2x2 on levels 0-2, 2x1 (all of it) on 3, the top tile
      reference::CastOptions co;
      co.lod = toRule(lod);
      co.lLow = plan.lLow;
      const test::Agreement a =
          test::compareWithReference(f, pyr, reference::Pinhole::fromPose(g, pose, 50, 96, 64), co);
      all += a;
      if (lod == render::LodMode::Exact) exact += a;
    }
  EXPECT_GE(all.maskFraction(), 0.995);
  EXPECT_GT(all.bothHit, all.rays / 3);
  EXPECT_GE(all.posFraction(), 0.995);
  EXPECT_GE(all.levelFraction(), 0.99);
  EXPECT_GT(exact.coarse, all.bothHit / 100);  // even exact mode had to stop above level 0 outside the area
}

}  // namespace
