// Several stores on one globe (issue 12, render::StoreStack, shaders/holes.glsl), on the real
// stores: SRTM3 (3", Gothenburg) and Olinda (UTM 25S, 90 m) inside ETOPO5 (5'). Each pixel of
// the stack is checked against the two stores cast alone, from the same pose:
//   - where the fine store hits and nothing of the coarse one is nearer, the stack is the fine
//     store's hit, exactly;
//   - where the coarse store's first hit lies outside the fine footprint, the stack holds the
//     nearer of it and the fine hit, exactly (the walk with holes is the same walk there);
//   - no coarse hit of the stack lies inside the fine footprint (beyond a sliver at its edge,
//     where the step between the two surfaces stands as a wall);
//   - where the coarse store alone hits inside the fine footprint and the fine store misses, the
//     stack sees past the footprint (the coarse ground beyond, or sky), never nearer.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "app/render/StoreStack.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "layers/GdalSource.h"
#include "tests/GdalSupport.h"
#include "tests/GlobeSupport.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace tc {
namespace {

class StoreStackGpu : public test::GlSuite<::testing::Test> {};

struct Counts {
  size_t fine = 0, coarse = 0, walls = 0, beyond = 0, throughHole = 0, checkedExact = 0;
};

/// Metres by which ll lies inside the grid of store `fine` (negative outside): from its edges in
/// its own grid (cells times the cell size).
double insideByM(const clipmap::Store& fine, geo::LatLon ll) {
  const geo::Georef g = fine.manifest().georef();
  const glm::dvec2 q = g.geoToGrid(ll);
  const double kx = g.crs().kind == geo::CrsKind::Geographic ? std::cos(ll.latDeg * M_PI / 180) / std::cos(g.referenceLatitudeDeg() * M_PI / 180) : 1.0;
  const double rx = g.metresPerColumn() * kx, ry = g.metresPerRow();
  return std::min({q.x * rx, (double(g.width()) - q.x) * rx, q.y * ry, (double(g.height()) - q.y) * ry});
}

/// The paper's rule, unrefined (the traversal the CPU reference casts, not the --max-error
/// defaults), w x h at 50 degrees.
render::RenderOptions stackOptions(int w, int h, render::EarthModel earth = render::EarthModel::Auto) {
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;
  o.refine = render::RefineMode::None;
  o.earth = earth;
  o.width = w;
  o.height = h;
  o.fovDeg = 50;
  return o;
}

/// Store s alone, with the stack's colour map and box depth (its boxes reach down to the
/// lowest store's ground, so that a ray from the lower coarse ground meets its edge cells).
render::Frame castAlone(const clipmap::Store& s, const clipmap::Store& coarse, const clipmap::Store& fine,
                        const render::RenderOptions& o, const geo::CameraPose& pose) {
  render::RayCaster c(s, o);
  c.setSceneHeights(std::min(coarse.manifest().hMinM, fine.manifest().hMinM),
                    std::max(coarse.manifest().hMaxM, fine.manifest().hMaxM));
  return c.render(geo::makeCamera(s.manifest().georef(), pose, o.fovDeg, o.width, o.height));
}

void checkStack(const clipmap::Store& coarse, const clipmap::Store& fine, const geo::CameraPose& pose,
                render::EarthModel earth, const std::string& what, Counts& n) {
  const render::RenderOptions o = stackOptions(240, 135, earth);
  const render::Frame A = castAlone(fine, coarse, fine, o, pose), B = castAlone(coarse, coarse, fine, o, pose);
  render::StoreStack stack({&coarse, &fine}, o);
  EXPECT_EQ(stack.base(), 0u) << what;
  EXPECT_EQ(stack.finestFirst().front(), 1u) << what;
  std::vector<render::StoreStack::View> used;
  const render::Frame S = stack.render(pose, &used);
  EXPECT_TRUE(used[0].cam && used[1].cam) << what << ": " << used[0].skipped << used[1].skipped;
  const geo::Georef cg = coarse.manifest().georef();
  const double margin = render::footprintOf(coarse).cellMetres / 8;  // an eighth of a coarse cell
  auto insideBy = [&](geo::LatLon ll) { return insideByM(fine, ll); };
  const size_t px = size_t(S.width) * size_t(S.height);
  for (size_t p = 0; p < px; ++p) {
    const bool a = A.info[4 * p + 2] > 0.5f, b = B.info[4 * p + 2] > 0.5f, s = S.store[p] != 255;
    const float ta = A.hit[4 * p + 3], tb = B.hit[4 * p + 3], ts = S.hit[4 * p + 3];
    const int x = int(p % size_t(S.width)), y = int(p / size_t(S.width));
    SCOPED_TRACE(testing::Message() << what << " pixel " << x << "," << y);
    if (s) {
      ASSERT_FALSE(std::isnan(ts));
      ASSERT_LT(S.store[p], 2);
    }
    if (s && S.store[p] == 1) {
      ++n.fine;
      ASSERT_TRUE(a);
      ASSERT_EQ(ts, ta);  // the fine store's own hit
      ASSERT_EQ(S.hit[4 * p], A.hit[4 * p]);
    }
    geo::LatLon bll{0, 0};
    if (b) bll = cg.gridToGeo({double(B.hit[4 * p]), double(B.hit[4 * p + 1])});
    if (s && S.store[p] == 0) {
      ++n.coarse;
      const geo::LatLon sll = cg.gridToGeo({double(S.hit[4 * p]), double(S.hit[4 * p + 1])});
      ASSERT_LE(insideBy(sll), margin) << "a coarse hit inside the fine footprint at " << sll.latDeg << ", "
                                              << sll.lonDeg;
      if (insideBy(sll) > -margin) ++n.walls;
      if (a) {
        ASSERT_LT(ts, ta);  // the coarse ground in front of the fine one
      }
    }
    if (b && insideBy(bll) < -margin) {  // the coarse first hit outside the footprint
      ++n.checkedExact;
      ASSERT_TRUE(s);
      ASSERT_EQ(ts, a ? std::min(ta, tb) : tb);
    }
    if (b && insideBy(bll) > margin && !a) {  // inside, and the fine store sees nothing there
      ASSERT_TRUE(!s || (S.store[p] == 0 && ts > tb));
      n.beyond += s ? 1 : 0;
      n.throughHole += 1;
    }
    if (a && !(b && tb < ta && insideBy(bll) < -margin)) {
      ASSERT_TRUE(s);  // the fine hit, or a coarse wall in front of it
      if (S.store[p] == 0) {
        ASSERT_GT(insideBy(cg.gridToGeo({double(S.hit[4 * p]), double(S.hit[4 * p + 1])})), -margin);
      }
    }
  }
  std::printf("%s: fine %zu, coarse %zu (walls %zu), coarse-alone hits in the footprint where the fine store misses %zu "
              "(seen past: %zu), exact %zu\n",
              what.c_str(), n.fine, n.coarse, n.walls, n.throughHole, n.beyond, n.checkedExact);
}

/// SYNTHETIC: 30 m cells on UTM 25S over the middle of the Olinda store (150 x 120), its heights
/// Olinda's level-0 ones less 20 m; westNodata: its western half nodata.
void buildOlindaInset(const clipmap::Store& c, const std::string& path, bool westNodata) {
  const geo::Georef cg = c.manifest().georef();
  const geo::GeoTransform& ct = cg.transform();
  const int64_t w = 150, h = 120;
  const geo::GeoTransform gt{ct.x0 + 30 * ct.dx, 30.0, ct.y0 + 35 * ct.dy, -30.0};
  std::vector<float> v(size_t(w * h));
  for (int64_t r = 0; r < h; ++r)
    for (int64_t k = 0; k < w; ++k) {
      const glm::dvec2 q = cg.nativeToGrid({gt.x0 + (double(k) + 0.5) * gt.dx, gt.y0 + (double(r) + 0.5) * gt.dy});
      v[size_t(r * w + k)] = westNodata && k < w / 2 ? std::nanf("") : float(c.groundHeight(cg.gridToGeo(q))) - 20.0f;
    }
  test::GridSource src(w, h, cg.crs(), gt, std::move(v));
  clipmap::BuildOptions bo;
  bo.tileSize = 64;
  clipmap::buildStore(src, path, bo);
}

const clipmap::Store& etopo() { return test::testStore("etopo5"); }
const clipmap::Store& srtm() { return test::testStore("srtm3"); }
const clipmap::Store& olinda() { return test::testStore("olinda"); }

TEST_F(StoreStackGpu, SrtmInEtopoFromAbove) {
  Counts n;
  checkStack(etopo(), srtm(), {57.6, 11.2, 40000, 60, -40, 0}, render::EarthModel::Auto, "from above", n);
  EXPECT_GT(n.fine, 3000u);
  EXPECT_GT(n.coarse, 3000u);
  EXPECT_GT(n.checkedExact, 3000u);
}

TEST_F(StoreStackGpu, SrtmInEtopoLookingOutOfTheFootprint) {
  // 3 km up on the footprint's west edge, looking east across it at the coarse ground beyond.
  Counts n;
  checkStack(etopo(), srtm(), {57.7, 11.02, 3000, 90, -4, 0}, render::EarthModel::Auto, "looking out", n);
  EXPECT_GT(n.fine, 1000u);
  EXPECT_GT(n.coarse, 0u);
}

TEST_F(StoreStackGpu, SrtmInEtopoFromTheSeaAcrossIt) {
  // From over the Kattegat west of the store, low, looking east: the rays cross the footprint.
  Counts n;
  checkStack(etopo(), srtm(), {57.5, 10.4, 1500, 80, -2, 0}, render::EarthModel::Auto, "across", n);
  EXPECT_GT(n.fine, 500u);
  EXPECT_GT(n.coarse, 500u);
}

TEST_F(StoreStackGpu, GeographicStoresCastFlatAreRefused) {
  // Each flat geographic frame has its own scale (a degree's metres at its reference latitude):
  // two would not meet. One line says so and what to give instead.
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.earth = render::EarthModel::Flat;
  try {
    render::StoreStack stack({&etopo(), &srtm()}, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--earth auto"), std::string::npos) << e.what();
  }
  o.earth = render::EarthModel::Auto;
  o.refine = render::RefineMode::Bicubic;
  EXPECT_THROW(render::StoreStack({&etopo(), &srtm()}, o), Error);
}

TEST_F(StoreStackGpu, AFinerUtmStoreInAUtmStore) {
  // SYNTHETIC fine store: 30 m cells on UTM 25S over the middle of the Olinda store, its heights
  // Olinda's level-0 ones less 20 m (so the coarse ground stands above it at its edges: walls,
  // and rays that pass over it to the coarse ground beyond). Both in the flat or curved frame of
  // one CRS: the holes are half-planes of the Olinda grid (holes.glsl castFlat).
  const clipmap::Store& c = olinda();
  const geo::Georef cg = c.manifest().georef();
  test::TempDir dir;
  buildOlindaInset(c, dir / "fine", false);
  const clipmap::Store fine = clipmap::Store::open(dir / "fine");
  const geo::LatLon mid = cg.gridToGeo({55, 55});
  struct Case {
    geo::CameraPose pose;
    size_t fine, coarse, seenPast;  // at least
  };
  // From above; from the west, low, across it; from inside it, low, over its lower ground.
  for (const Case& k : {Case{{mid.latDeg, mid.lonDeg, 3000, 30, -60, 0}, 3000, 3000, 0},
                        Case{{mid.latDeg, mid.lonDeg - 0.05, 200, 90, -3, 0}, 200, 3000, 0},
                        Case{{mid.latDeg + 0.01, mid.lonDeg, 40, 180, -1, 0}, 3000, 0, 50}}) {
    Counts n;
    checkStack(c, fine, k.pose, render::EarthModel::Auto, "utm in utm", n);
    if (HasFatalFailure()) return;
    EXPECT_GE(n.fine, k.fine);
    EXPECT_GE(n.coarse, k.coarse);
    EXPECT_GE(n.beyond, k.seenPast);
  }
}

/// A finer store whose western half (columns < half) is nodata, over `coarse`: from `pose`,
/// where the coarse store alone hits a point of that half (a cell or more inside the finer grid
/// and from its data), the stack shows the coarse store's own hit, as it shows it outside the
/// footprint (the finer store's nodata is no hole); where the finer store hits, its hit stands
/// as before. Returns how many pixels showed the coarse ground through the nodata.
size_t checkNodataHalf(const clipmap::Store& coarse, const clipmap::Store& fine, const geo::CameraPose& pose,
                       const std::string& what) {
  const render::RenderOptions o = stackOptions(160, 90);
  const render::Frame A = castAlone(fine, coarse, fine, o, pose), B = castAlone(coarse, coarse, fine, o, pose);
  render::StoreStack stack({&coarse, &fine}, o);
  const render::Frame S = stack.render(pose);
  const geo::Georef cg = coarse.manifest().georef(), fg = fine.manifest().georef();
  const double half = double(fg.width()) / 2;
  size_t through = 0, fineKept = 0;
  for (size_t p = 0; p < size_t(S.width) * size_t(S.height); ++p) {
    SCOPED_TRACE(testing::Message() << what << " pixel " << p % size_t(S.width) << "," << p / size_t(S.width));
    const bool a = A.info[4 * p + 2] > 0.5f, b = B.info[4 * p + 2] > 0.5f, s = S.store[p] != 255;
    const float ta = A.hit[4 * p + 3], tb = B.hit[4 * p + 3], ts = S.hit[4 * p + 3];
    if (b) {
      const glm::dvec2 q = fg.geoToGrid(cg.gridToGeo({double(B.hit[4 * p]), double(B.hit[4 * p + 1])}));
      const bool inNodata = q.x > 1 && q.x < half - 1 && q.y > 1 && q.y < double(fg.height()) - 1;
      if (inNodata && !(a && ta <= tb)) {
        EXPECT_TRUE(s && S.store[p] == 0 && ts == tb) << "the coarse ground through the finer store's nodata";
        ++through;
      }
    }
    if (a && s && S.store[p] == 1) {
      EXPECT_EQ(ts, ta);
      ++fineKept;
    }
  }
  std::printf("%s: coarse ground through the nodata %zu pixels, fine hits %zu\n", what.c_str(), through, fineKept);
  EXPECT_GT(fineKept, 500u) << what;
  return through;
}

TEST_F(StoreStackGpu, AFinerStoresNodataShowsTheCoarserStore) {
  // SYNTHETIC fine stores, their western halves nodata: 30 m UTM 25S inside Olinda (the flat or
  // curved frame's half-planes), and 0.01-degree WGS 84 inside ETOPO5 over the Alps (the globe's
  // meridian planes and latitude cones).
  const clipmap::Store& c = olinda();
  const geo::Georef cg = c.manifest().georef();
  test::TempDir dir;
  buildOlindaInset(c, dir / "utm", true);
  const clipmap::Store utm = clipmap::Store::open(dir / "utm");
  const geo::LatLon mid = cg.gridToGeo({55, 55});
  EXPECT_GT(checkNodataHalf(c, utm, {mid.latDeg, mid.lonDeg, 3000, 30, -60, 0}, "utm in utm"), 1000u);
  {
    const int64_t w = 120, h = 100;
    const geo::GeoTransform gt{7.5, 0.01, 46.8, -0.01};
    std::vector<float> v(size_t(w * h));  // hills around 2,000 m: above and below ETOPO5's Alps
    for (int64_t r = 0; r < h; ++r)
      for (int64_t k = 0; k < w; ++k)
        v[size_t(r * w + k)] = k < w / 2 ? std::nanf("") : float(2000 + 300 * std::sin(double(k) / 7) * std::cos(double(r) / 9));
    test::GridSource src(w, h, geo::Crs{}, gt, std::move(v));
    clipmap::BuildOptions bo;
    bo.tileSize = 32;
    clipmap::buildStore(src, dir / "geo", bo);
  }
  const clipmap::Store alps = clipmap::Store::open(dir / "geo");
  EXPECT_GT(checkNodataHalf(etopo(), alps, {46.3, 8.1, 60000, 0, -75, 0}, "geographic in etopo5 (globe)"), 1000u);
}

TEST_F(StoreStackGpu, UtmStoreInEtopo) {
  // Olinda, UTM 25S, in its own (flat or curved) frame; its hole in ETOPO5 made of great circles.
  Counts n;
  checkStack(etopo(), olinda(), {-8.06, -34.93, 12000, 45, -40, 0}, render::EarthModel::Auto, "olinda", n);
  EXPECT_GT(n.fine, 1000u);
  EXPECT_GT(n.coarse, 1000u);
}

TEST_F(StoreStackGpu, ANationalGridStoreInEtopo) {
  // NZTM (EPSG:2193, through PROJ) at 4.2 km from ETOPO5 itself, around Wellington: placed on
  // the globe by its own CRS, its hole in ETOPO5 the great circles through its corners.
  test::TempDir tmp;
  ASSERT_TRUE(test::warpEtopo5(test::dataDir(), "EPSG:2193", 1700000, 5300000, 1900000, 5500000, 48, 48, tmp / "nz.tif"));
  clipmap::BuildOptions bo;
  bo.tileSize = 32;
  clipmap::buildStore(*layers::openGdalSource(tmp / "nz.tif"), tmp / "nz.tcs", bo);
  const clipmap::Store nz = clipmap::Store::open(tmp / "nz.tcs");
  ASSERT_EQ(nz.manifest().crs.kind, geo::CrsKind::Projected);
  Counts n;
  checkStack(etopo(), nz, {-41.9, 174.6, 90000, 30, -35, 0}, render::EarthModel::Auto, "nztm", n);
  EXPECT_GT(n.fine, 1000u);
  EXPECT_GT(n.coarse, 1000u);
}

TEST_F(StoreStackGpu, AProjectedStoreFarAwayIsNotCast) {
  // From 3,000 km up over the Atlantic the curved frame would misplace Olinda by pixels: the
  // stack leaves it out and says why; the global store shows the ground there.
  const clipmap::Store &coarse = etopo(), &fine = olinda();
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.width = 160;
  o.height = 90;
  render::StoreStack stack({&coarse, &fine}, o);
  const std::vector<render::StoreStack::View> v = stack.views({-20.0, -20.0, 3.0e6, 0, -90, 0});
  EXPECT_TRUE(v[0].cam.has_value());
  EXPECT_FALSE(v[1].cam.has_value());
  EXPECT_NE(v[1].skipped.find("misplace"), std::string::npos) << v[1].skipped;
  // Close by it is cast; the HUD's line says which frame each store has.
  EXPECT_TRUE(stack.views({-8.0, -34.9, 5000, 0, -45, 0})[1].cam.has_value());
  EXPECT_EQ(stack.earthText({-20.0, -20.0, 3.0e6, 0, -90, 0}), "etopo5 globe, olinda not cast");
  const std::string near = stack.earthText({-8.0, -34.9, 5000, 0, -45, 0});
  EXPECT_TRUE(near == "etopo5 globe, olinda flat" || near == "etopo5 globe, olinda curved") << near;
}

TEST(CurvedFrameError, GrowsAsTheCubeOfTheDistance) {
  const double R = 6371000;
  EXPECT_NEAR(render::curvedFrameErrorM(100e3, R), 1e15 / (6 * R * R) + 1e20 / (8 * R * R * R), 1e-9);
  EXPECT_NEAR(render::curvedFrameErrorM(200e3, R) / render::curvedFrameErrorM(100e3, R), 8.0, 0.1);
}

}  // namespace
}  // namespace tc
