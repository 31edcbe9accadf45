// Frames: GeographicLib round trips, real stores' georeference (SRTM3 at Gothenburg, Olinda in
// UTM 25S), camera orientation, known points onto their pixels (the renderer's camera and the CPU
// reference's own).
#include <gtest/gtest.h>

#include <GeographicLib/UTMUPS.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>

#include "app/reference/Pinhole.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

geo::Georef utmGeoref() {
  geo::Crs crs;
  crs.kind = geo::CrsKind::Utm;
  crs.zone = 25;
  crs.north = false;
  return geo::Georef(crs, {288776.25, 89.994, 9120760.75, -89.994}, 111, 111);
}

float levelZeroSample(const clipmap::Store& st, int64_t col, int64_t row) {
  const clipmap::Manifest& m = st.manifest();
  std::vector<float> tile(size_t(m.tileW) * size_t(m.tileH));
  EXPECT_EQ(st.readTile(0, int(col / m.tileW), int(row / m.tileH), tile.data()), clipmap::TileStatus::Ok);
  return tile[size_t((row % m.tileH) * m.tileW + col % m.tileW)];
}

}  // namespace

TEST(Frames, GeographicGridRoundTripAndWrap) {
  geo::Crs crs;  // EPSG:4326, an ETOPO5-like 0..360 grid
  const geo::Georef g(crs, {-1.0 / 24, 1.0 / 12, 90 + 1.0 / 24, -1.0 / 12}, 4320, 2161);
  EXPECT_TRUE(g.wrapsLongitude());
  for (double lat : {-89.9, -45.0, 0.0, 12.345, 89.9})
    for (double lon : {-179.99, -90.0, 0.0, 33.3, 179.99}) {
      const glm::dvec2 cr = g.geoToGrid({lat, lon});
      EXPECT_GE(cr.x, 0);
      EXPECT_LT(cr.x, 4320);
      const geo::LatLon back = g.gridToGeo(cr);
      EXPECT_NEAR(back.latDeg, lat, 1e-9);
      EXPECT_NEAR(std::remainder(back.lonDeg - lon, 360.0), 0, 1e-9);
    }
  // The equator's circumference across, the mean meridian down (paper table 1).
  EXPECT_NEAR(g.metresPerColumn() * 4320, 40075016.686, 1e-3);
  EXPECT_NEAR(g.metresPerRow() * 2160, 20003931.46, 0.1);
}

TEST(Frames, UtmRoundTripAgainstGeographicLib) {
  const geo::Georef g = utmGeoref();
  // The upper-left corner, independently through GeographicLib.
  double lat = 0, lon = 0;
  GeographicLib::UTMUPS::Reverse(25, false, 288776.25, 9120760.75, lat, lon);
  const geo::LatLon ll = g.gridToGeo({0, 0});
  EXPECT_NEAR(ll.latDeg, lat, 1e-12);
  EXPECT_NEAR(ll.lonDeg, lon, 1e-12);
  EXPECT_NEAR(lat, -7.9498, 1e-3);
  EXPECT_NEAR(lon, -34.9166, 1e-3);
  for (double c : {0.5, 17.25, 55.5, 110.9})
    for (double r : {0.5, 40.0, 99.75}) {
      const glm::dvec2 back = g.geoToGrid(g.gridToGeo({c, r}));
      EXPECT_NEAR(back.x, c, 1e-6);
      EXPECT_NEAR(back.y, r, 1e-6);
    }
  // Grid north is east of true north west of the central meridian (-33 deg) in the south: the
  // convergence is not zero and GeographicLib's own value.
  double x, y, gamma, k;
  int zone;
  bool north;
  GeographicLib::UTMUPS::Forward(-8.0, -34.87, zone, north, x, y, gamma, k, 25);
  EXPECT_NEAR(g.gridConvergenceDeg({-8.0, -34.87}), gamma, 1e-12);
  EXPECT_GT(std::abs(gamma), 0.2);
}

TEST(Frames, GothenburgLandsInItsSrtm3Cell) {
  const clipmap::Store st = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const geo::Georef g = st.manifest().georef();
  // SRTM3 nodes are every 3"; node (1164, 360) is 11.97 E, 57.70 N, pixel-is-area centre.
  const glm::dvec2 cr = g.geoToGrid({57.7, 11.97});
  EXPECT_NEAR(cr.x, 1164.5, 1e-6);
  EXPECT_NEAR(cr.y, 360.5, 1e-6);
  // The store's sample there is the .hgt file's, read here byte by byte (big-endian int16).
  std::ifstream f(test::dataDir() + "/N57E011.hgt", std::ios::binary);
  ASSERT_TRUE(f) << "run scripts/fetch_data.sh";
  f.seekg((360 * 1201 + 1164) * 2);
  unsigned char b[2];
  f.read(reinterpret_cast<char*>(b), 2);
  const int16_t raw = int16_t(b[0] << 8 | b[1]);
  EXPECT_EQ(levelZeroSample(st, 1164, 360), float(raw));
  EXPECT_EQ(raw, 22);
}

TEST(Frames, OlindaPointLandsInItsUtmCell) {
  const clipmap::Store st = clipmap::Store::open(test::storeDir() + "/olinda.tcs");
  const geo::Georef g = st.manifest().georef();
  EXPECT_EQ(g.crs().kind, geo::CrsKind::Utm);
  EXPECT_EQ(g.crs().zone, 25);
  EXPECT_FALSE(g.crs().north);
  // Centre of pixel (55, 55) in UTM, to lat/lon independently, back to the grid.
  const double x = 288776.25 + 55.5 * 89.994, y = 9120760.75 - 55.5 * 89.994;
  double lat = 0, lon = 0;
  GeographicLib::UTMUPS::Reverse(25, false, x, y, lat, lon);
  const glm::dvec2 cr = g.geoToGrid({lat, lon});
  EXPECT_NEAR(cr.x, 55.5, 1e-3);
  EXPECT_NEAR(cr.y, 55.5, 1e-3);
  EXPECT_EQ(levelZeroSample(st, 55, 55), 33.0f);  // gdallocationinfo olinda_dem_utm25s.tif 55 55
}

TEST(Frames, CameraOrientation) {
  const geo::Georef g = utmGeoref();
  const geo::LatLon c = g.gridToGeo({55, 55});
  const double gamma = g.gridConvergenceDeg(c);
  // Heading = grid north corrected by the convergence: looks exactly up the grid.
  geo::Camera cam = geo::makeCamera(g, {c.latDeg, c.lonDeg, 500, gamma, 0, 0}, 60, 200, 100);
  EXPECT_NEAR(cam.forward.x, 0, 1e-12);
  EXPECT_NEAR(cam.forward.y, 1, 1e-12);
  EXPECT_NEAR(cam.right.x, 1, 1e-12);
  EXPECT_NEAR(cam.up.z, 1, 1e-12);
  EXPECT_NEAR(cam.posGrid.x, 55, 1e-6);
  EXPECT_NEAR(cam.posGrid.z, 500, 1e-12);
  // Straight down with north up in the image; pitch -90.
  cam = geo::makeCamera(g, {c.latDeg, c.lonDeg, 500, gamma, -90, 0}, 60, 200, 100);
  EXPECT_NEAR(cam.forward.z, -1, 1e-12);
  EXPECT_NEAR(cam.up.y, 1, 1e-12);
  // Heading 90 + roll 30: forward east, right tilted down.
  cam = geo::makeCamera(g, {c.latDeg, c.lonDeg, 500, 90 + gamma, 0, 30}, 60, 200, 100);
  EXPECT_NEAR(cam.forward.x, 1, 1e-12);
  EXPECT_NEAR(cam.right.z, -0.5, 1e-12);
  // The centre ray is forward; a corner ray is inside the frustum.
  const glm::dvec3 d = cam.rayLocal(100, 50);
  EXPECT_NEAR(glm::dot(d, cam.forward), 1, 1e-12);
  glm::dvec2 s;
  ASSERT_TRUE(cam.projectGrid(cam.posGrid + cam.localToGridDir(cam.rayLocal(0.5, 0.5)) * 100.0, s));
  EXPECT_NEAR(s.x, 0.5 / 200, 1e-9);
  EXPECT_NEAR(s.y, 1 - 0.5 / 100, 1e-9);
}

// Known points onto known pixels, the expected pixel from GeographicLib's convergence and plain
// trigonometry (no camera code): the renderer's camera (geo::makeCamera) and the CPU reference's
// own (reference::Pinhole) must both put them there. A scaled field of view, a heading not
// corrected for the convergence or a flipped roll moves them by pixels.
TEST(Frames, KnownPointsLandOnTheirPixels) {
  constexpr double kRad = std::numbers::pi / 180.0;
  const geo::Georef global(geo::Crs{}, {-180, 1.0 / 12, 90, -1.0 / 12}, 4320, 2160);
  // UTM 33N at 60 N, 10 E: five degrees west of the central meridian, a convergence of ~ -4.3 deg.
  const geo::Georef utm(geo::Crs::utm(33, true, "UTM 33N"), {150000, 10, 7000000, -10}, 20000, 20000);
  const int w = 640, h = 360;
  const double fov = 40, tanY = std::tan(fov / 2 * kRad), tanX = tanY * w / h;
  for (const geo::Georef* g : {&global, &utm}) {
    const glm::dvec2 eye = g == &global ? g->geoToGrid({30, 100}) : g->geoToGrid({60, 10});
    const geo::LatLon ll = g->gridToGeo(eye);
    double gamma = 0;  // bearing of grid north from true north
    if (g == &utm) {
      double x, y, k;
      int zone;
      bool northp;
      GeographicLib::UTMUPS::Forward(ll.latDeg, ll.lonDeg, zone, northp, x, y, gamma, k, 33);
      ASSERT_LT(gamma, -4);
    }
    const double alt = 3000, z0 = 200, depth = alt - z0;
    struct Case {
      double heading, pitch, roll;
      glm::dvec2 offM;  // target's horizontal offset from the eye in the local frame (east, north)
    };
    const Case cases[] = {
        {0, -90, 0, {300, 200}}, {37, -90, 0, {-250, 400}}, {200, -90, 20, {120, -330}}, {75, -30, 0, {0, 0}}};
    for (const Case& c : cases) {
      SCOPED_TRACE(std::to_string(c.heading) + " " + std::to_string(c.pitch) + " " + std::to_string(c.roll));
      const geo::CameraPose pose{ll.latDeg, ll.lonDeg, alt, c.heading, c.pitch, c.roll};
      const double b = (c.heading - gamma) * kRad;  // the heading as a bearing on the grid
      glm::dvec2 want;                              // pixel, y down from the top edge
      glm::dvec3 target;
      if (c.pitch == -90) {
        // Straight down: the heading is up in the image, then the roll turns the image.
        const glm::dvec2 upG{std::sin(b), std::cos(b)}, rightG{std::cos(b), -std::sin(b)};
        const double sx = glm::dot(c.offM, rightG) / depth / tanX, sy = glm::dot(c.offM, upG) / depth / tanY;
        const double cr = std::cos(c.roll * kRad), sr = std::sin(c.roll * kRad);
        const double rx = (cr * sx * tanX - sr * sy * tanY) / tanX, ry = (sr * sx * tanX + cr * sy * tanY) / tanY;
        want = {(0.5 + 0.5 * rx) * w, (0.5 - 0.5 * ry) * h};
        target = {eye.x + c.offM.x / g->metresPerColumn(), eye.y - c.offM.y / g->metresPerRow(), z0};
      } else {
        // Along the heading, 40 degrees below the horizon: 10 degrees below the centre.
        const double dist = depth / std::tan(40 * kRad);
        target = {eye.x + dist * std::sin(b) / g->metresPerColumn(), eye.y - dist * std::cos(b) / g->metresPerRow(),
                  z0};
        want = {0.5 * w, (0.5 + 0.5 * std::tan(10 * kRad) / tanY) * h};
      }
      glm::dvec2 s;
      ASSERT_TRUE(geo::makeCamera(*g, pose, fov, w, h).projectGrid(target, s));
      EXPECT_NEAR(s.x * w, want.x, 0.01) << "geo::Camera";
      EXPECT_NEAR((1 - s.y) * h, want.y, 0.01) << "geo::Camera";
      ASSERT_TRUE(reference::Pinhole::fromPose(*g, pose, fov, w, h).project(target, s));
      EXPECT_NEAR(s.x * w, want.x, 0.01) << "reference::Pinhole";
      EXPECT_NEAR((1 - s.y) * h, want.y, 0.01) << "reference::Pinhole";
      // And the reference's ray through that pixel passes through the target.
      const reference::Pinhole ph = reference::Pinhole::fromPose(*g, pose, fov, w, h);
      const glm::dvec3 d = ph.rayGrid(want.x, want.y);
      const double t = (target.z - ph.eyeGrid.z) / d.z;
      EXPECT_NEAR((ph.eyeGrid.x + t * d.x - target.x) * g->metresPerColumn(), 0, 0.05);
      EXPECT_NEAR((ph.eyeGrid.y + t * d.y - target.y) * g->metresPerRow(), 0, 0.05);
    }
  }
}

TEST(Frames, CameraPoseParsing) {
  const geo::CameraPose p = geo::parseCameraPose("57.7,11.97,1500,45,-30");
  EXPECT_EQ(p.latDeg, 57.7);
  EXPECT_EQ(p.rollDeg, 0);
  EXPECT_EQ(geo::parseCameraPose("1,2,3,4,5,6").rollDeg, 6);
  EXPECT_THROW(geo::parseCameraPose("1,2,3"), std::invalid_argument);
  EXPECT_THROW(geo::parseCameraPose("91,0,0,0,0"), std::invalid_argument);
  EXPECT_THROW(geo::parseCameraPose("1,2,x,4,5"), std::invalid_argument);
  EXPECT_THROW(geo::parseCameraPose("1,2,3,4,-91"), std::invalid_argument);
}
