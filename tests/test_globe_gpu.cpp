// The globe on the GPU (issue 12, shaders/globe.glsl): geometry against formulas, on the real
// ETOPO5 store. From 20,000 km the earth is a disc whose edges lie where the tangents from the
// camera touch the WGS84 ellipsoid (the flat frame shows a rectangle of the grid instead); no
// pixel is NaN; a projected store refuses --earth globe with one line.
#include <gtest/gtest.h>

#include <cmath>

#include <random>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>

#include "app/reference/CurvedCaster.h"
#include "app/reference/GlobeCaster.h"
#include "app/render/CameraGround.h"
#include "app/render/GlobeFrame.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Globe.h"
#include "tests/GlobeSupport.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace tc {
namespace {

constexpr double kPi = 3.14159265358979323846;

class GlobeGpu : public test::GlSuite<::testing::Test> {};

render::Frame renderAt(const clipmap::Store& store, render::EarthModel earth, const geo::CameraPose& pose, double fovDeg,
                       int w, int h) {
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.earth = earth;
  o.width = w;
  o.height = h;
  o.fovDeg = fovDeg;
  render::RayCaster caster(store, o);
  return caster.render(geo::makeCamera(store.manifest().georef(), pose, fovDeg, w, h));
}

bool hitAt(const render::Frame& f, int x, int y) { return !std::isnan(f.hit[4 * (size_t(y) * size_t(f.width) + size_t(x))]); }

// The hit run's half-length (pixels, fractional) along the centre row or column.
double halfExtentPx(const render::Frame& f, bool row) {
  const int n = row ? f.width : f.height;
  int hits = 0;
  for (int i = 0; i < n; ++i) hits += row ? hitAt(f, i, f.height / 2) : hitAt(f, f.width / 2, i);
  return 0.5 * hits;
}

TEST_F(GlobeGpu, TheDiscFrom20000KmHasTheEllipsoidsApparentSize) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const double altM = 2.0e7, fovDeg = 60;
  const int w = 121, h = 121;  // odd: the middle pixel's centre is the image centre
  // Straight down over (0, 0): the disc's half-angles are the tangents to the ellipse through
  // the equator (semi-axis a: asin(a / D)) and through the poles (atan(b / sqrt(D^2 - a^2))).
  const GeographicLib::Geocentric& wgs = GeographicLib::Geocentric::WGS84();
  const double a = wgs.EquatorialRadius(), b = a * (1 - wgs.Flattening()), dist = a + altM;
  const double ewRad = std::asin(a / dist), nsRad = std::atan(b / std::sqrt(dist * dist - a * a));
  const double tanHalf = std::tan(0.5 * fovDeg * kPi / 180);
  const double ewPx = std::tan(ewRad) / tanHalf * 0.5 * w, nsPx = std::tan(nsRad) / tanHalf * 0.5 * h;
  const geo::CameraPose pose{0, 0, altM, 0, -90, 0};
  const render::Frame f = renderAt(store, render::EarthModel::Globe, pose, fovDeg, w, h);
  EXPECT_NEAR(halfExtentPx(f, true), ewPx, 1.0);
  EXPECT_NEAR(halfExtentPx(f, false), nsPx, 1.0);
  EXPECT_TRUE(hitAt(f, w / 2, h / 2));
  EXPECT_FALSE(hitAt(f, 0, 0));  // the corners see space
  EXPECT_FALSE(hitAt(f, w - 1, h - 1));
  // The hit under the centre is (0, 0): ETOPO5's 5' grid, column 2160.5 and row 1080.5, within
  // the level-0 cell.
  const size_t c = 4 * (size_t(h / 2) * size_t(w) + size_t(w / 2));
  const glm::dvec2 zero = store.manifest().georef().geoToGrid({0, 0});
  EXPECT_NEAR(f.hit[c + 0], zero.x, 1.0);
  EXPECT_NEAR(f.hit[c + 1], zero.y, 1.0);
  // The flat frame sees the plate-carree grid instead: far wider than the disc east-west.
  const render::Frame flat = renderAt(store, render::EarthModel::Flat, pose, fovDeg, w, h);
  EXPECT_GT(halfExtentPx(flat, true), ewPx + 5);
}

TEST_F(GlobeGpu, PolesAndTheAntimeridianGiveNoNanAndSeeTerrain) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  for (const geo::CameraPose& pose : {geo::CameraPose{89.9, 30, 3e5, 180, -30, 0}, geo::CameraPose{-89.9, -60, 3e5, 0, -30, 0},
                                      geo::CameraPose{0, 179.99, 5e5, 90, -20, 0}, geo::CameraPose{10, -179.99, 5e5, 270, -20, 0}}) {
    const render::Frame f = renderAt(store, render::EarthModel::Globe, pose, 50, 64, 48);
    int hits = 0, nan = 0;
    for (size_t i = 0; i < size_t(64 * 48); ++i) {
      const bool hit = f.info[4 * i + 2] == 1.0f;
      hits += hit;
      if (hit)
        for (int k = 0; k < 4; ++k) nan += std::isnan(f.hit[4 * i + size_t(k)]);
    }
    EXPECT_EQ(nan, 0) << pose.latDeg << "," << pose.lonDeg;
    EXPECT_GT(hits, 64 * 48 / 4) << pose.latDeg << "," << pose.lonDeg << ": looking down from 300-500 km sees the ground";
  }
}

// The GPU's camera (geo::Camera turned into ECEF, render::globeFrame) is the reference's
// (geo::makeGlobeCamera), and pixel by pixel the GPU's wedge walk finds what the exact double
// reference (app/reference/GlobeCaster) finds: hit masks >= 99.5 %, positions within a cell of
// the coarser of the two hit levels for >= 99 % of the pixels both hit.
struct Agreement {
  int pixels = 0, mask = 0, both = 0, within = 0, gpuHits = 0, refHits = 0, levelEqual = 0, coarse = 0;
  int heightWithin = 0;  ///< of both: hit heights within heightTolM
};

// stream: the caster streams (2 x 2 active tiles a level, 3 x 3 clip areas) and settles first;
// the reference gets the cache's tile map (l_low per level-0 tile).
Agreement compareWithReference(const clipmap::Store& store, const reference::HeightPyramid& pyr,
                               const geo::CameraPose& pose, reference::LodRule lod, int w, int h,
                               bool stream = false, render::RefineMode refine = render::RefineMode::None,
                               double heightTolM = 1.0) {
  const double fovDeg = 50;
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = refine;  // unrefined unless asked (not the --max-error defaults)
  o.earth = render::EarthModel::Globe;
  o.lod = lod == reference::LodRule::Exact ? render::LodMode::Exact : render::LodMode::Paper;
  if (stream) {
    o.streaming = true;
    o.clip.activeTiles = 2;
    o.clip.clipTiles = 3;
    o.clip.workers = 2;
  }
  render::RayCaster caster(store, o);
  const geo::Camera flat = geo::makeCamera(store.manifest().georef(), pose, fovDeg, w, h);
  if (stream) caster.settle(flat);
  const render::Frame f = caster.render(flat);
  const geo::GlobeCamera cam = geo::makeGlobeCamera(pose, fovDeg, w, h);
  const render::GlobeFrame g = render::globeFrame(store.manifest().georef(), flat);
  EXPECT_LT(glm::length(g.posEcef - cam.posEcef), 1e-6);
  EXPECT_LT(glm::length(g.forwardEcef - cam.forward) + glm::length(g.rightEcef - cam.right) + glm::length(g.upEcef - cam.up),
            1e-9);
  reference::CastOptions co;
  co.lod = lod;
  co.refine = refine == render::RefineMode::Linear ? reference::Refine::Linear
              : refine == render::RefineMode::Auto ? reference::Refine::Auto
                                                   : reference::Refine::None;
  co.maxErrorPx = o.maxErrorPx;
  if (stream) co.lLow = caster.cache()->plan().lLow;
  Agreement a;
  const double wrap = double(store.manifest().georef().wrapColumns());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = size_t(y) * size_t(w) + size_t(x);
      const bool gh = f.info[4 * i + 2] == 1.0f;
      const reference::CastHit r = reference::castGlobePixel(pyr, cam, x, y, co);
      ++a.pixels;
      a.mask += gh == r.hit;
      a.gpuHits += gh;
      a.refHits += r.hit;
      if (!(gh && r.hit)) continue;
      ++a.both;
      a.levelEqual += int(f.info[4 * i]) == r.level;
      a.coarse += r.level > 0;
      const double cell = std::exp2(std::max(double(f.info[4 * i]), double(r.level)));
      double dc = std::abs(double(f.hit[4 * i]) - r.col);
      if (wrap > 0) dc = std::min(dc, std::abs(dc - wrap));
      a.within += dc <= cell && std::abs(double(f.hit[4 * i + 1]) - r.row) <= cell;
      a.heightWithin += std::abs(double(f.hit[4 * i + 2]) - r.heightM) <= heightTolM;
    }
  return a;
}

TEST_F(GlobeGpu, MatchesTheCpuReferencePixelByPixel) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const reference::HeightPyramid pyr(store);
  struct View {
    const char* name;
    geo::CameraPose pose;
    reference::LodRule lod;
  };
  const View views[] = {
      {"orbit", {20, 10, 2.0e7, 0, -90, 0}, reference::LodRule::Paper},
      {"oblique 4000 km", {45, -120, 4.0e6, 60, -40, 0}, reference::LodRule::Paper},
      {"north pole", {89.9, 30, 5.0e5, 180, -45, 0}, reference::LodRule::Paper},
      {"south pole", {-89.95, -60, 3.0e5, 10, -60, 0}, reference::LodRule::Exact},
      {"antimeridian", {-17, 179.99, 3.0e5, 90, -30, 0}, reference::LodRule::Paper},
      {"grazing horizon", {27.9, 86.9, 9000, 200, 0.5, 0}, reference::LodRule::Paper},
      {"low, exact", {46.5, 8.0, 6000, 30, -10, 0}, reference::LodRule::Exact},
  };
  for (const View& v : views) {
    const Agreement a = compareWithReference(store, pyr, v.pose, v.lod, 48, 36);
    std::printf("%-16s mask %5.2f %% (GPU %d, reference %d hits of %d), within a cell %5.2f %% of %d\n", v.name,
                100.0 * a.mask / a.pixels, a.gpuHits, a.refHits, a.pixels, a.both ? 100.0 * a.within / a.both : 100.0,
                a.both);
    EXPECT_GE(double(a.mask), 0.995 * a.pixels) << v.name;
    EXPECT_GE(double(a.within), 0.99 * a.both) << v.name;
    EXPECT_GT(a.refHits, 0) << v.name << ": the view must see terrain";
  }
}

// Linear refinement on the globe (globe.glsl's refineLinearGlobe against GlobeCaster's, written
// apart): close views of the real SRTM3 and ETOPO5 stores where cells cover many pixels, linear
// and auto. Masks >= 99.5 %, positions within a cell >= 99 %, and the refined heights (no longer
// the cells' tops) within 1 m for >= 98 % of the pixels both hit (that the refined heights are
// the surface's, not the boxes': test_globe_reference's tilted plane).
TEST_F(GlobeGpu, LinearRefinementMatchesTheCpuReference) {
  struct View {
    const char* store;
    geo::CameraPose pose;
  };
  const View views[] = {
      {"srtm3", {57.6, 11.8, 900, 30, -12, 0}},       // oblique over the skerries
      {"srtm3", {57.9, 11.6, 2500, 200, -40, 0}},     // steeper, the coast
      {"etopo5", {46.3, 8.6, 5200, 40, -8, 0}},       // the Alps, low and grazing
      {"etopo5", {-17.1, 179.95, 1.2e5, 90, -45, 0}}, // across the antimeridian (Fiji)
  };
  for (const View& v : views) {
    const clipmap::Store& store = test::testStore(v.store);
    static std::map<std::string, std::unique_ptr<reference::HeightPyramid>> pyrs;
    auto& pyr = pyrs[v.store];
    if (!pyr) pyr = std::make_unique<reference::HeightPyramid>(store);
    for (const render::RefineMode refine : {render::RefineMode::Linear, render::RefineMode::Auto}) {
      const Agreement a =
          compareWithReference(store, *pyr, v.pose, reference::LodRule::Paper, 48, 36, false, refine);
      std::printf("%-6s %6.2f,%7.2f %-6s mask %6.2f %% (GPU %d, ref %d), within a cell %6.2f %%, heights within 1 m %6.2f %%\n",
                  v.store, v.pose.latDeg, v.pose.lonDeg, refine == render::RefineMode::Linear ? "linear" : "auto",
                  100.0 * a.mask / a.pixels, a.gpuHits, a.refHits, a.both ? 100.0 * a.within / a.both : 100.0,
                  a.both ? 100.0 * a.heightWithin / a.both : 100.0);
      EXPECT_GE(double(a.mask), 0.995 * a.pixels) << v.store;
      EXPECT_GE(double(a.within), 0.99 * a.both) << v.store;
      EXPECT_GE(double(a.heightWithin), 0.98 * a.both) << v.store;
      EXPECT_GT(a.refHits, 100) << v.store << ": the view must see terrain";
    }
  }
}

TEST_F(GlobeGpu, ARegionalStoreMatchesTheReferenceFromAboveAndFromOutside) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const reference::HeightPyramid pyr(store);
  const geo::CameraPose poses[] = {{57.5, 11.5, 20000, 20, -60, 0},   // above the grid
                                   {57.5, 10.6, 1500, 90, -3, 0},     // west of it, looking in
                                   {58.3, 11.4, 8000, 170, -15, 0}};  // north of it
  for (const geo::CameraPose& pose : poses) {
    const Agreement a = compareWithReference(store, pyr, pose, reference::LodRule::Paper, 48, 36);
    std::printf("srtm3 %.1f,%.1f  mask %5.2f %% (GPU %d, reference %d hits), within a cell %5.2f %%\n", pose.latDeg,
                pose.lonDeg, 100.0 * a.mask / a.pixels, a.gpuHits, a.refHits, a.both ? 100.0 * a.within / a.both : 100.0);
    EXPECT_GE(double(a.mask), 0.995 * a.pixels);
    EXPECT_GE(double(a.within), 0.99 * a.both);
    EXPECT_GT(a.refHits, 0);
  }
}

// Streaming on the globe: with 2 x 2 active tiles a level much of a wide view can only be served
// above level 0; settled, the GPU stops at the levels the reference finds for the cache's tile
// map, and the masks and positions agree as for a resident store.
TEST_F(GlobeGpu, StreamingMatchesTheReferenceWithTheCachesTileMap) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const reference::HeightPyramid pyr(store);
  for (const geo::CameraPose& pose : {geo::CameraPose{40, 20, 1.5e6, 90, -35, 0}, geo::CameraPose{-30, 179.5, 8e5, 270, -25, 0},
                                      geo::CameraPose{85, 40, 6e5, 0, -30, 0}}) {
    const Agreement a = compareWithReference(store, pyr, pose, reference::LodRule::Paper, 96, 64, true);
    std::printf("streaming %6.1f,%6.1f  mask %5.2f %%, within a cell %5.2f %% of %d, reference's level %5.2f %%, "
                "%d above level 0\n",
                pose.latDeg, pose.lonDeg, 100.0 * a.mask / a.pixels, a.both ? 100.0 * a.within / a.both : 100.0, a.both,
                a.both ? 100.0 * a.levelEqual / a.both : 100.0, a.coarse);
    EXPECT_GE(double(a.mask), 0.995 * a.pixels);
    EXPECT_GE(double(a.within), 0.99 * a.both);
    EXPECT_GE(double(a.levelEqual), 0.99 * a.both);
    EXPECT_GT(a.both, a.pixels / 4);
    EXPECT_GT(a.coarse, 100) << "the tile map must matter here";
  }
}

// Precision (issue 12): a camera 1 m above the ground at 20 places of ETOPO5 (random, and the
// extremes +-89.9 deg, +-179.99 deg) steps forward 1 cm a frame for 100 frames, along its
// heading (GeographicLib's geodesic, in double). Looking 30 degrees down it sees the top of the
// cell under it 2 m ahead: the centre ray's distance stays that of a camera 1 m above a shell,
// frame after frame, with no jitter (0.1 px is 2.7 mm at 2 m for 48 rows over 50 degrees), and
// no pixel is NaN.
TEST_F(GlobeGpu, OneMetreAboveTheGroundTheCentreHitDoesNotJitter) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const geo::Georef g = store.manifest().georef();
  const int w = 33, h = 25;  // odd: the middle pixel's centre is the image centre
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.earth = render::EarthModel::Globe;
  o.width = w;
  o.height = h;
  render::RayCaster caster(store, o);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> lat(-85, 85), lon(-180, 180), heading(0, 360);
  std::vector<std::pair<double, double>> places = {{89.9, 10}, {-89.9, -100}, {12, 179.99}, {-40, -179.99}};
  while (places.size() < 20) places.emplace_back(lat(rng), lon(rng));
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  const double pixelAngle = 50.0 / h * kPi / 180;
  double worstJitterPx = 0;
  for (const auto& [lat0, lon0] : places) {
    const double hdg = heading(rng);
    const glm::dvec2 cr = g.geoToGrid({lat0, lon0});
    const double topM = double(store.cellHeight(0, int64_t(std::floor(cr.x)), int64_t(std::floor(cr.y))));
    std::vector<double> t;
    for (int k = 0; k < 100; ++k) {
      double la = 0, lo = 0;
      geod.Direct(lat0, lon0, hdg, 0.01 * k, la, lo);
      const render::Frame f = caster.render(geo::makeCamera(g, {la, lo, topM + 1.0, hdg, -30, 0}, 50, w, h));
      int nan = 0;
      for (size_t i = 0; i < size_t(w * h); ++i)
        if (f.info[4 * i + 2] == 1.0f)
          for (int c = 0; c < 4; ++c) nan += std::isnan(f.hit[4 * i + size_t(c)]);
      ASSERT_EQ(nan, 0) << lat0 << "," << lon0 << " frame " << k;
      const size_t c = size_t(h / 2) * size_t(w) + size_t(w / 2);
      ASSERT_EQ(f.info[4 * c + 2], 1.0f) << lat0 << "," << lon0 << " frame " << k << ": the centre ray must hit";
      t.push_back(double(f.hit[4 * c + 3]));
    }
    // Along a flat cell top the distance is constant; across a cell border it steps once (the
    // box model): jitter is what the second difference shows away from such a step.
    for (size_t k = 1; k + 1 < t.size(); ++k) {
      const double second = std::abs(t[k + 1] - 2 * t[k] + t[k - 1]);
      if (second > 0.5) continue;  // a step onto another cell (metres, not millimetres)
      // A distance error dt at the 30-degree ray moves the hit by dt along it: sin(30) dt across
      // the line of sight, seen from 2 m.
      worstJitterPx = std::max(worstJitterPx, 0.5 * second / (t[k] * pixelAngle));
    }
    EXPECT_NEAR(t[50], 2.0, 0.05) << lat0 << "," << lon0 << ": 1 m up looking 30 degrees down, 2 m to the ground";
  }
  std::printf("worst centre jitter over 20 places x 100 frames of 1 cm: %.5f px\n", worstJitterPx);
  EXPECT_LT(worstJitterPx, 0.1);
}

TEST_F(GlobeGpu, GotoAcrossTheAntimeridianAndAtThePolesLandsOnTheCentre) {
  // render::gotoPose (what `render --goto` and the viewer's goto call) with the default earth
  // (auto: the globe on ETOPO5). The place projects within 0.5 px of the centre, and the GPU's
  // centre ray hits that very place: at the goto's range (the flat frame put a goto to -90 35 km
  // off, and one at 179.9 E looked at sky).
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const geo::Georef g = store.manifest().georef();
  const int w = 129, h = 129;
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.width = w;
  o.height = h;
  o.fovDeg = 50;
  render::RayCaster caster(store, o);
  ASSERT_EQ(caster.options().earth, render::EarthModel::Globe);
  struct Case {
    double lat, lon, heading, pitch, range;
  };
  const Case cases[] = {{0.04, 179.9, 90, -45, 2000},   {0.04, 179.96, 270, -45, 2000}, {10.03, -179.96, 90, -30, 5000},
                        {-40.01, 180, 0, -60, 3000},    {90, 0, 0, -90, 2000},         {-90, 0, 0, -90, 2000},
                        {-90, 0, 30, -45, 2000},        {89.96, 45, 180, -45, 2000},    {-89.96, -120, 0, -45, 2000},
                        {27.99, 86.93, 0, -45, 60000}};
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << c.lat << "," << c.lon << " heading " << c.heading << " pitch " << c.pitch);
    const geo::CameraPose pose = render::gotoPose(store, {c.lat, c.lon}, c.range, c.heading, c.pitch, o, "goto");
    const glm::dvec3 place = store.placeOnGround({c.lat, c.lon}, 1, "goto");
    const geo::GlobeCamera gc = geo::makeGlobeCamera(pose, o.fovDeg, w, h);
    glm::dvec2 s;
    ASSERT_TRUE(gc.project(geo::ecefFromGeodetic(c.lat, c.lon, place.z), s));
    EXPECT_LT(std::abs(s.x - 0.5) * w, 0.5);
    EXPECT_LT(std::abs(s.y - 0.5) * h, 0.5);
    const render::Frame f = caster.render(geo::makeCamera(g, pose, o.fovDeg, w, h));
    const size_t i = size_t(h / 2) * size_t(w) + size_t(w / 2);
    ASSERT_EQ(f.info[4 * i + 2], 1.0f) << "the centre ray must hit";
    EXPECT_NEAR(double(f.hit[4 * i + 3]), c.range, 0.05) << "the centre ray hits the place itself";
    EXPECT_NEAR(double(f.hit[4 * i + 2]), place.z, 1e-3);
    if (std::abs(c.lat) < 90) {  // at a pole every column is the same point
      const glm::dvec2 want = g.geoToGrid({c.lat, c.lon});
      EXPECT_NEAR(std::remainder(double(f.hit[4 * i]) - want.x, double(g.width())), 0.0, 2e-3);
      EXPECT_NEAR(double(f.hit[4 * i + 1]), want.y, 2e-3);
    }
  }
}

TEST_F(GlobeGpu, TheOverviewOfAGlobalStoreIsTheWholeGlobe) {
  // No camera given: ETOPO5 (global) shows the whole disc with sky around it, its width within
  // 1 px of the ellipsoid's, centred on 20 N 0 E.
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.width = 160;
  o.height = 90;
  const geo::CameraPose pose = render::overviewPose(store, o);
  EXPECT_NEAR(pose.latDeg, 20, 1e-9);
  EXPECT_NEAR(pose.lonDeg, 0, 1e-9);
  EXPECT_EQ(pose.pitchDeg, -90);
  const double a = geo::wgs84EquatorialRadiusM(), dist = a + pose.altM;
  const double halfFov = 0.5 * o.fovDeg * kPi / 180;
  EXPECT_NEAR(std::asin(a / dist), 0.9 * halfFov, 0.01 * halfFov) << "the disc fills 90 % of the height";
  render::RayCaster caster(store, o);
  const render::Frame f = caster.render(geo::makeCamera(store.manifest().georef(), pose, o.fovDeg, o.width, o.height));
  for (int x : {0, o.width - 1})
    for (int y : {0, o.height - 1}) EXPECT_FALSE(hitAt(f, x, y)) << "a corner shows sky";
  EXPECT_TRUE(hitAt(f, o.width / 2, o.height / 2));
  // Rows: the disc's vertical extent is the polar-ish ellipse's; at least 85 % of the height.
  EXPECT_GT(2 * halfExtentPx(f, false), 0.85 * o.height);
  EXPECT_LT(2 * halfExtentPx(f, false), 0.95 * o.height);
}

TEST_F(GlobeGpu, TheCurvedFrameMatchesTheExactSphereReferenceOnOlinda) {
  // The curved flat frame (traversal.glsl's parabola, --earth globe on a UTM store: curved for
  // every frame) against app/reference/CurvedCaster (exact sphere, written independently), on
  // the real Olinda store at the exact LOD (the reference's rule), and the flat reference for
  // scale: where the curvature matters the flat answer is further off.
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/olinda.tcs");
  const geo::Georef g = store.manifest().georef();
  const reference::HeightPyramid pyr(store);
  struct View {
    const char* name;
    geo::CameraPose pose;
    double scale;
  };
  const View views[] = {{"2500 m, pitch -20", {-8.07, -34.87, 2500, 10, -20, 0}, 1},
                        {"grazing, 120 m", {-8.06, -34.88, 120, 20, -0.6, 0}, 1},
                        {"grazing x5", {-8.06, -34.88, 300, 30, -1.5, 0}, 5},
                        {"down, 14 km", {-7.995, -34.871, 14000, 0, -90, 0}, 1}};
  const int w = 160, h = 120;
  for (const View& v : views) {
    SCOPED_TRACE(v.name);
    render::RenderOptions o;
    o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
    o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
    o.earth = render::EarthModel::Globe;
    o.lod = render::LodMode::Exact;
    o.heightScale = v.scale;
    o.width = w;
    o.height = h;
    render::RayCaster caster(store, o);
    const geo::Camera cam = geo::makeCamera(g, v.pose, o.fovDeg, w, h);
    ASSERT_EQ(caster.frameModel(cam), render::FrameModel::Curved);
    const render::Frame f = caster.render(cam);
    const reference::Pinhole pin = reference::Pinhole::fromPose(g, v.pose, o.fovDeg, w, h);
    reference::CastOptions co;
    co.lod = reference::LodRule::Exact;
    co.heightScale = v.scale;
    int maskSame = 0, both = 0, cellSame = 0, near = 0, flatMaskSame = 0, flatCellSame = 0, flatBoth = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const size_t i = size_t(y) * size_t(w) + size_t(x);
        const bool gpu = f.info[4 * i + 2] == 1.0f;
        const reference::CastHit c = reference::castCurvedPixel(pyr, pin, x, y, co);
        const reference::CastHit fl = reference::castPixel(pyr, pin, x, y, co);
        maskSame += gpu == c.hit;
        flatMaskSame += fl.hit == c.hit;
        auto sameCell = [&](const reference::CastHit& a, double col, double row) {
          return std::floor(a.col) == std::floor(col) && std::floor(a.row) == std::floor(row);
        };
        if (gpu && c.hit) {
          ++both;
          cellSame += sameCell(c, double(f.hit[4 * i]), double(f.hit[4 * i + 1]));
          near += std::hypot(c.col - double(f.hit[4 * i]), c.row - double(f.hit[4 * i + 1])) <= 1.0;
        }
        if (fl.hit && c.hit) {
          ++flatBoth;
          flatCellSame += sameCell(c, fl.col, fl.row);
        }
      }
    const double n = double(w * h);
    std::printf("%-18s curved GPU vs exact sphere: mask %.2f %%, within a cell %.2f %%, same cell %.2f %% of %d | "
                "flat reference: mask %.2f %%, same cell %.2f %%\n",
                v.name, 100 * maskSame / n, 100.0 * near / std::max(both, 1), 100.0 * cellSame / std::max(both, 1), both,
                100 * flatMaskSame / n, 100.0 * flatCellSame / std::max(flatBoth, 1));
    EXPECT_GE(maskSame / n, 0.995);
    EXPECT_GE(double(near) / std::max(both, 1), 0.99);
    EXPECT_GT(both, 500);
  }
}

TEST_F(GlobeGpu, InTheCurvedFrameTheSeaHorizonIsAtTheDepressionAngle) {
  // SYNTHETIC: a flat sea (height 0) on UTM 32N, 2048 x 2048 cells of 200 m (410 km across, 49.6 N).
  // From h above it, looking north with the view's centre aimed at the geometric horizon
  // (depression acos(R / (R + h)), R the meridional radius there), the first sea row is the
  // image's middle within 0.5 px; the flat frame puts it at the store's edge instead.
  test::TempDir dir;
  const int64_t n = 2048;
  const geo::GeoTransform gt{400000 - 204800, 200, 5500000 + 204800, -200};
  test::GridSource src(n, n, geo::Crs::utm(32, true, "UTM 32N"), gt, std::vector<float>(size_t(n * n), 0.0f));
  clipmap::BuildOptions bo;
  bo.tileSize = 256;
  clipmap::buildStore(src, dir / "sea", bo);
  const clipmap::Store store = clipmap::Store::open(dir / "sea");
  const geo::Georef g = store.manifest().georef();
  const geo::LatLon centre = g.gridToGeo({double(n) / 2, double(n) / 2});
  const double R = geo::meridionalRadiusM(centre.latDeg);
  const int w = 9, h = 1001;  // 0.002 degrees a pixel
  const double fov = 2.0;
  for (double alt : {300.0, 1000.0, 3000.0}) {
    SCOPED_TRACE(::testing::Message() << alt << " m");
    const double dep = std::acos(R / (R + alt)) * 180 / kPi;
    const geo::CameraPose pose{centre.latDeg, centre.lonDeg, alt, 0, -dep, 0};
    int rowCurved = -1, rowFlat = -1;
    for (render::EarthModel e : {render::EarthModel::Auto, render::EarthModel::Flat}) {
      render::RenderOptions o;
      o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
      o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
      o.earth = e;
      o.lod = render::LodMode::Exact;
      o.width = w;
      o.height = h;
      o.fovDeg = fov;
      render::RayCaster caster(store, o);
      const geo::Camera cam = geo::makeCamera(g, pose, fov, w, h);
      EXPECT_EQ(caster.frameModel(cam), e == render::EarthModel::Auto ? render::FrameModel::Curved : render::FrameModel::Flat);
      const render::Frame f = caster.render(cam);
      int first = -1;
      for (int y = 0; y < h && first < 0; ++y)
        if (hitAt(f, w / 2, y)) first = y;
      (e == render::EarthModel::Auto ? rowCurved : rowFlat) = first;
    }
    // The middle row's centre is the view's centre: rows above it look above the horizon.
    const double pixelDeg = fov / h;
    std::printf("SYNTHETIC sea, %.0f m: horizon depression %.4f deg; curved first sea row %d (middle %d), flat %d\n",
                alt, dep, rowCurved, h / 2, rowFlat);
    EXPECT_LE(std::abs(rowCurved - h / 2), 1) << "within a pixel of the middle row";
    EXPECT_LT(rowFlat, h / 2 - int(0.5 * dep / pixelDeg)) << "flat: the horizon is the store's edge, far higher";
  }
}

TEST_F(GlobeGpu, ACurvedFrameOverAStoreOfOneHeightHitsItsNearCrossing) {
  // SYNTHETIC: a sea of height 0 everywhere (H_min = H_max, a box of no thickness; a UTM tile of
  // the Kattegat is one), 512 x 512 cells of 100 m on UTM 33N. Looking down at 45 degrees from
  // 1000 m in the curved frame, the centre ray meets the sea after about 1414 m (the drop over
  // 1 km is 8 cm); the far crossing, where the parabola comes back up, is not the hit.
  test::TempDir dir;
  const int64_t n = 512;
  const geo::GeoTransform gt{300000, 100, 6350000, -100};
  test::GridSource src(n, n, geo::Crs::utm(33, true, "UTM 33N"), gt, std::vector<float>(size_t(n * n), 0.0f));
  clipmap::BuildOptions bo;
  bo.tileSize = 128;
  clipmap::buildStore(src, dir / "sea", bo);
  const clipmap::Store store = clipmap::Store::open(dir / "sea");
  const geo::Georef g = store.manifest().georef();
  const geo::LatLon centre = g.gridToGeo({256, 256});
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.earth = render::EarthModel::Globe;  // curved always
  o.width = 33;
  o.height = 33;
  render::RayCaster caster(store, o);
  const geo::CameraPose pose{centre.latDeg, centre.lonDeg, 1000, 0, -45, 0};
  const render::Frame f = caster.render(geo::makeCamera(g, pose, o.fovDeg, o.width, o.height));
  size_t hits = 0;
  for (size_t i = 0; i < f.info.size(); i += 4) hits += f.info[i + 2] > 0.5f;
  EXPECT_EQ(hits, size_t(o.width * o.height));  // every ray looks down onto the sea
  EXPECT_NEAR(f.hit[4 * (16 * 33 + 16) + 3], 1000 * std::sqrt(2.0), 1.0);
}

TEST_F(GlobeGpu, AGotoInTheCurvedFrameLandsOnThePlace) {
  // Olinda (UTM), --earth globe (curved): a goto from 30 km at pitch -10 aims where the place
  // appears (its drop s^2/2R = 68 m lower); the centre ray hits the place's cell at the range.
  // Aimed with the flat geometry it would land ~390 m (4 cells) beyond.
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/olinda.tcs");
  const geo::Georef g = store.manifest().georef();
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.earth = render::EarthModel::Globe;
  o.lod = render::LodMode::Exact;
  o.width = 65;
  o.height = 65;
  render::RayCaster caster(store, o);
  for (double heading : {0.0, 90.0, 225.0}) {
    SCOPED_TRACE(heading);
    const geo::LatLon place{-8.0084, -34.875};
    const geo::CameraPose pose = render::gotoPose(store, place, 30000, heading, -10, o, "goto");
    const geo::Camera cam = geo::makeCamera(g, pose, o.fovDeg, o.width, o.height);
    ASSERT_EQ(caster.frameModel(cam), render::FrameModel::Curved);
    const render::Frame f = caster.render(cam);
    const size_t i = size_t(32) * 65 + 32;
    ASSERT_EQ(f.info[4 * i + 2], 1.0f);
    const glm::dvec2 want = g.geoToGrid(place);
    EXPECT_LT(std::hypot(double(f.hit[4 * i]) - want.x, double(f.hit[4 * i + 1]) - want.y), 0.05);
    EXPECT_NEAR(double(f.hit[4 * i + 3]), 30000, 1.0);
  }
}

TEST_F(GlobeGpu, OnAProjectedStoreTheGlobeIsTheCurvedFrame) {
  // --earth globe on a UTM store: no ECEF wedges (its cells are not lat/lon), the store's frame
  // curved as the ellipsoid for every frame.
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/olinda.tcs");
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.earth = render::EarthModel::Globe;
  o.width = 32;
  o.height = 24;
  render::RayCaster caster(store, o);
  const geo::Camera cam = geo::makeCamera(store.manifest().georef(), {-8.0084, -34.875, 300, 0, -90, 0}, 50, 32, 24);
  EXPECT_EQ(caster.frameModel(cam), render::FrameModel::Curved);
  EXPECT_FALSE(render::castOnGlobe(o, store.manifest().georef()));
  const render::Frame f = caster.render(cam);
  EXPECT_TRUE(hitAt(f, 16, 12));
}

}  // namespace
}  // namespace tc
