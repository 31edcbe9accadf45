// The globe on the GPU (issue 12, shaders/globe.glsl): geometry against formulas, on the real
// ETOPO5 store. From 20,000 km the earth is a disc whose edges lie where the tangents from the
// camera touch the WGS84 ellipsoid (the flat frame shows a rectangle of the grid instead); no
// pixel is NaN; a projected store refuses --earth globe with one line.
#include <gtest/gtest.h>

#include <cmath>

#include <GeographicLib/Geocentric.hpp>

#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace tc {
namespace {

constexpr double kPi = 3.14159265358979323846;

class GlobeGpu : public test::GlSuite<::testing::Test> {};

render::Frame renderAt(const clipmap::Store& store, render::EarthModel earth, const geo::CameraPose& pose, double fovDeg,
                       int w, int h) {
  render::RenderOptions o;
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
  const int w = 120, h = 120;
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
  // The hit under the centre is (0, 0): ETOPO5's 5' grid, column 2160 and row 1080 at the middle.
  const size_t c = 4 * (size_t(h / 2) * size_t(w) + size_t(w / 2));
  EXPECT_NEAR(f.hit[c + 0], 0.5 * double(store.manifest().width), 2.0);
  EXPECT_NEAR(f.hit[c + 1], 0.5 * double(store.manifest().height), 2.0);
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

TEST_F(GlobeGpu, AProjectedStoreRefusesTheGlobe) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/olinda.tcs");
  render::RenderOptions o;
  o.earth = render::EarthModel::Globe;
  try {
    render::RayCaster caster(store, o);
    FAIL() << "a UTM store cast on the globe";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("geographic store"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tc
