// Frames: GeographicLib round trips, real stores' georeference (SRTM3 at Gothenburg, Olinda in
// UTM 25S), camera orientation.
#include <gtest/gtest.h>

#include <GeographicLib/UTMUPS.hpp>
#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>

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
