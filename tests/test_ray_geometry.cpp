// Issue 11 #14-#16, #18: rays across the antimeridian of a global store, cameras west of a
// regional store, the static active area on the centre ray's hit, the store's edge wall with
// and without refinement. GPU frames checked against the CPU reference where one applies.
#include <gtest/gtest.h>

#include <cmath>

#include "app/reference/CpuRayCaster.h"
#include "app/reference/Pinhole.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "tests/GpuSupport.h"
#include "tests/ReferenceCompare.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

class RayGeometry : public test::GlSuite<> {
 protected:
  static clipmap::Store open(const char* name) { return clipmap::Store::open(test::storeDir() + "/" + name); }

  static render::Frame render(const clipmap::Store& s, const render::RenderOptions& ro, const geo::CameraPose& pose,
                              int w, int h) {
    render::RayCaster caster(s, ro);
    return caster.render(geo::makeCamera(s.manifest().georef(), pose, 50, w, h));
  }

  static int hits(const render::Frame& f) {
    int n = 0;
    for (int i = 0; i < f.width * f.height; ++i) n += f.info[4 * size_t(i) + 2] > 0.5f;
    return n;
  }
};

}  // namespace

// #14: straight down at 179.9 E from 500 km the view spans about 180 -+ 2 degrees: every ray
// meets the sea floor, east of the seam too, where the GPU and the reference agree.
TEST_F(RayGeometry, StraightDownAt179Point9EastHasNoSkyAcrossTheSeam) {
  const clipmap::Store s = open("etopo5.tcs");
  const geo::Georef g = s.manifest().georef();
  ASSERT_TRUE(g.wrapsLongitude());
  ASSERT_EQ(g.wrapColumns(), g.width());
  const geo::CameraPose pose{-17, 179.9, 500000, 0, -90, 0};
  constexpr int kW = 64, kH = 48;
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  const render::Frame f = render(s, ro, pose, kW, kH);
  EXPECT_EQ(hits(f), kW * kH) << "sky in a straight-down view";
  int east = 0;  // hits beyond 180 (west longitudes), on the grid's first columns
  for (int i = 0; i < kW * kH; ++i) {
    if (f.info[4 * size_t(i) + 2] < 0.5f) continue;
    const float col = f.hit[4 * size_t(i)];
    EXPECT_TRUE(col >= 0 && col <= float(g.width())) << "hit outside the grid at column " << col;
    east += g.gridToGeo({double(col), double(f.hit[4 * size_t(i) + 1])}).lonDeg < 0;
  }
  EXPECT_GT(east, kW * kH / 4);
  const reference::HeightPyramid pyr(s);
  reference::CastOptions co;
  const test::Agreement a =
      test::compareWithReference(f, pyr, reference::Pinhole::fromPose(g, pose, 50, kW, kH), co, g.width());
  EXPECT_EQ(a.maskAgree, a.rays);
  EXPECT_EQ(a.bothHit, kW * kH);
  EXPECT_GE(a.posFraction(), 0.995) << a.posWithinCell << " of " << a.bothHit;
  EXPECT_GE(a.levelFraction(), 0.99) << a.levelEqual << " of " << a.bothHit;
}

// #15: a geographic grid that does not span 360 degrees keeps longitudes west of it west of it.
TEST_F(RayGeometry, LongitudesWestOfARegionalGridStayWest) {
  const geo::Georef g = open("srtm3.tcs").manifest().georef();
  ASSERT_FALSE(g.wrapsLongitude());
  EXPECT_EQ(g.wrapColumns(), 0);
  const glm::dvec2 west = g.geoToGrid({57.5, 10.9});
  EXPECT_LT(west.x, 0);
  EXPECT_NEAR(west.x, g.geoToGrid({57.5, 11.0}).x - 0.1 * 1200, 1.0);
  // The same place written as 370.9 E or -349.1 E is the same place.
  EXPECT_NEAR(g.geoToGrid({57.5, 370.9}).x, west.x, 1e-6);
  EXPECT_NEAR(g.geoToGrid({57.5, -349.1}).x, west.x, 1e-6);
}

// #15: a camera 3 km west of the SRTM3 cell looking east sees its terrain, as the reference does.
TEST_F(RayGeometry, CameraWestOfARegionalStoreSeesIt) {
  const clipmap::Store s = open("srtm3.tcs");
  const geo::Georef g = s.manifest().georef();
  const geo::CameraPose pose{57.5, 10.95, 600, 90, -12, 0};
  constexpr int kW = 64, kH = 48;
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.lod = render::LodMode::Exact;
  const render::Frame f = render(s, ro, pose, kW, kH);
  EXPECT_GT(hits(f), kW * kH / 8);
  const reference::HeightPyramid pyr(s);
  reference::CastOptions co;
  co.lod = reference::LodRule::Exact;
  const test::Agreement a = test::compareWithReference(f, pyr, reference::Pinhole::fromPose(g, pose, 50, kW, kH), co);
  EXPECT_GT(a.bothHit, kW * kH / 8);
  EXPECT_GE(a.maskFraction(), 0.995) << a.maskAgree << " of " << a.rays;
  EXPECT_GE(a.posFraction(), 0.995) << a.posWithinCell << " of " << a.bothHit;
}

// #16: a static render's active area sits on the centre ray's first hit. From 3 km looking east
// and down 20 degrees over SRTM3 at height x20, the centre ray crosses the store's mid height
// (1570 m scaled) at column ~480, in level-0 tile 0, and meets the ground at column ~550, in
// tile 1: with one level-0 tile resident, the rays around the view centre must still find level
// 0 there under the exact rule (with the mid-height centre they all stopped at level 1).
TEST_F(RayGeometry, StaticActiveAreaIsOnTheCentreRaysHit) {
  const clipmap::Store s = open("srtm3.tcs");
  const geo::CameraPose pose{57.5, 11.333, 3000, 90, -20, 0};
  constexpr int kW = 96, kH = 64;
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.lod = render::LodMode::Exact;
  ro.heightScale = 20;
  ro.activeTiles = 1;
  const render::Frame f = render(s, ro, pose, kW, kH);
  const size_t mid = size_t(kH / 2 * kW + kW / 2);
  ASSERT_GT(f.info[4 * mid + 2], 0.5f);
  EXPECT_GT(f.hit[4 * mid], 512.0f) << "the centre ray should meet the ground in tile 1";
  int centre = 0, level0 = 0;
  for (int py = kH / 2 - kH / 8; py < kH / 2 + kH / 8; ++py)
    for (int px = kW / 2 - kW / 8; px < kW / 2 + kW / 8; ++px) {
      const size_t i = size_t(py * kW + px);
      if (f.info[4 * i + 2] < 0.5f) continue;
      ++centre;
      level0 += f.info[4 * i] == 0.0f;
    }
  ASSERT_EQ(centre, (kW / 4) * (kH / 4));
  EXPECT_GE(level0, centre * 9 / 10) << level0 << " of " << centre << " hits near the view centre from level 0";
}

// #18: the wall where the store ends (its east face, seen from east of it) is shaded alike with
// and without refinement: a hit the refinement leaves on the box takes the box's top colour.
TEST_F(RayGeometry, EdgeWallIsShadedAlikeWithAndWithoutRefinement) {
  const clipmap::Store s = open("srtm3.tcs");
  const double W = double(s.manifest().width);
  const geo::CameraPose pose{57.5, 12.01, 200, 270, -5, 0};
  constexpr int kW = 96, kH = 64;
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.lod = render::LodMode::Exact;
  ro.heightScale = 20;
  const render::Frame none = render(s, ro, pose, kW, kH);
  for (render::RefineMode mode : {render::RefineMode::Linear, render::RefineMode::Bicubic}) {
    SCOPED_TRACE(int(mode));
    ro.refine = mode;
    const render::Frame refined = render(s, ro, pose, kW, kH);
    int wall = 0, alike = 0;
    for (int i = 0; i < kW * kH; ++i) {
      const size_t k = size_t(i);
      const bool onWall = none.info[4 * k + 2] > 0.5f && refined.info[4 * k + 2] > 0.5f &&
                          double(none.hit[4 * k]) >= W - 1e-3 && double(refined.hit[4 * k]) >= W - 1e-3;
      if (!onWall) continue;
      ++wall;
      bool same = true;
      for (int c = 0; c < 3; ++c) same = same && std::abs(int(none.rgba[4 * k + c]) - int(refined.rgba[4 * k + c])) <= 1;
      alike += same;
    }
    EXPECT_GT(wall, kW * kH / 10) << "too few rays on the edge wall";
    EXPECT_EQ(alike, wall) << "wall pixels shaded differently with refinement";
  }
}
