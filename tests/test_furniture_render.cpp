// Map furniture on real renders (issue 16): `render --furniture all` changes the image only where
// the furniture stands, and its scale bar's metres per pixel, measured from the frame's own hits,
// is the pinhole's 2 D tan(fov/2) / H at the centre of a view straight down on SRTM3's sea (flat
// at 0 m), from 2 km to 200 km up; a placemark behind the Himalaya is hidden, and seen from the
// other side, as the exact line of sight says. The CPU backend casts (no GL needed).
#include <gtest/gtest.h>

#include <GeographicLib/UTMUPS.hpp>
#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <string>
#include <vector>

#include "app/measure/LineOfSight.h"
#include "app/render/CpuCaster.h"
#include "app/render/FrameFurniture.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

std::vector<unsigned char> readRgb(const std::string& path, int& w, int& h) {
  OIIO::ImageBuf b(path);
  EXPECT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::UINT8)) << path << ": " << b.geterror();
  w = b.spec().width;
  h = b.spec().height;
  std::vector<unsigned char> px(size_t(w) * size_t(h) * 3);
  b.get_pixels(OIIO::ROI(0, w, 0, h, 0, 1, 0, 3), OIIO::TypeDesc::UINT8, px.data());
  return px;
}

}  // namespace

TEST(FurnitureRender, OnlyTheFurnituresPixelsChange) {
  test::TempDir tmp;
  const std::string base = "render '" + test::storeDir() +
                           "/srtm3.tcs' --backend cpu --goto '57.70, 11.97' --range 8000 --heading 30 --pitch -40 "
                           "--size 640x360 --quiet -o ";
  ASSERT_EQ(test::runTerracast(base + "plain.png", tmp.path()).rc, 0);
  ASSERT_EQ(test::runTerracast(base + "all.png --furniture all --coords mgrs", tmp.path()).rc, 0);
  ASSERT_EQ(test::runTerracast(base + "legend.png --furniture legend", tmp.path()).rc, 0);
  int w = 0, h = 0;
  const std::vector<unsigned char> plain = readRgb(tmp / "plain.png", w, h), all = readRgb(tmp / "all.png", w, h),
                                   legend = readRgb(tmp / "legend.png", w, h);
  ASSERT_EQ(w, 640);
  // Which quarter-columns / rows differ: the middle of the image never; the read-out and scale
  // bar bottom left, the north arrow and legend top right.
  auto differs = [&](const std::vector<unsigned char>& a, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        for (int k = 0; k < 3; ++k)
          n += a[(size_t(y) * 640 + size_t(x)) * 3 + size_t(k)] != plain[(size_t(y) * 640 + size_t(x)) * 3 + size_t(k)];
    return n;
  };
  EXPECT_EQ(differs(all, 160, 90, 480, 270), 0);
  EXPECT_GT(differs(all, 0, 300, 160, 360), 1000);   // read-out and scale bar
  EXPECT_GT(differs(all, 560, 0, 640, 60), 1000);    // north arrow
  EXPECT_GT(differs(all, 560, 60, 640, 200), 1000);  // legend
  EXPECT_EQ(differs(legend, 0, 300, 160, 360), 0);   // only what was asked for
  EXPECT_GT(differs(legend, 560, 60, 640, 200), 1000);
  // A bad part is one line naming the option, before anything is cast.
  const test::CmdResult bad = test::runTerracast(base + "x.png --furniture legend,compass", tmp.path());
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("--furniture: 'legend,compass' is not none, all, or a comma list of legend, scale, north, "
                         "readout ('compass' is not one of them)"),
            std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "x.png"));
  // A misspelt part: the nearest name suggested.
  const test::CmdResult typo = test::runTerracast(base + "x.png --furniture legend,scle", tmp.path());
  EXPECT_EQ(typo.rc, 1);
  EXPECT_NE(typo.err.find("('scle' is not one of them); did you mean scale?"), std::string::npos) << typo.err;
}

TEST(FurnitureRender, ScaleBarMatchesThePinholeStraightDown) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  render::RenderOptions ro;
  ro.width = 400;
  ro.height = 300;
  ro.furniture = draw::kAllFurniture;
  render::CpuCaster caster(store, ro);
  for (double alt : {2000.0, 20000.0, 200000.0}) {
    // The Kattegat west of Gothenburg: sea, 0 m, in SRTM3's tile.
    geo::CameraPose pose{57.55, 11.35, alt, 0, -90, 0};
    render::Frame f = caster.render(geo::makeCamera(store.manifest().georef(), pose, ro.fovDeg, ro.width, ro.height));
    const size_t c = size_t(150) * 400 + 200;
    ASSERT_TRUE(std::isfinite(f.hit[4 * c + 2])) << alt;
    const double ground = double(f.hit[4 * c + 2]);
    ASSERT_NEAR(ground, 0.0, 1.0) << "not the sea";
    layers::Colormap cm;
    const draw::FurnitureScene sc = render::furnitureScene(f, {&store}, pose, ro, std::nullopt, cm);
    const draw::FurnitureLayout l = draw::layoutFurniture(sc, draw::kAllFurniture, draw::Notation::Decimal);
    const double pinhole = 2 * (alt - ground) * std::tan(ro.fovDeg / 2 * M_PI / 180) / ro.height;
    // The ellipsoid curves away from the pinhole's plane by (16 px * mpp)^2 / 2R: under 1e-4 here.
    EXPECT_NEAR(l.metresPerPixel / pinhole, 1.0, alt < 100000 ? 2e-3 : 5e-3) << alt;
    EXPECT_NEAR(l.scaleBarPx * l.metresPerPixel, l.scaleBarM, 1e-6 * l.scaleBarM);
    ASSERT_TRUE(sc.cameraAboveGroundM.has_value());
    EXPECT_NEAR(*sc.cameraAboveGroundM, alt, 1.0);
    EXPECT_NE(l.readout.find("heading 000°"), std::string::npos) << l.readout;
    // "centre 57.549xxx°N 11.35xxxx°E": the ground under the centre pixel, half a pixel from the nadir.
    double lat = 0, lon = 0;
    ASSERT_EQ(std::sscanf(l.readout.c_str(), "centre %lf°N %lf°E", &lat, &lon), 2) << l.readout;
    EXPECT_NEAR(lat, 57.55, 2 * l.metresPerPixel / 111000) << l.readout;
    EXPECT_NEAR(lon, 11.35, 2 * l.metresPerPixel / 59000) << l.readout;
  }
}

TEST(FurnitureRender, PlacemarkBehindTheHimalayaIsHiddenAndSeenFromTheOtherSide) {
  // A place on the Tibetan plateau (28.3 N) seen over ETOPO5 from the south, low (the Himalaya's
  // front in between), from the north, and from high above the south: hidden, seen, seen — each
  // as the exact line of sight from the camera to the place over level 0 says (tc::measure).
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const measure::GroundModel ground(store);
  render::RenderOptions ro;
  ro.width = 480;
  ro.height = 270;
  ro.placemarks = draw::parsePlacemarks("28.3,86.925,Tibet");
  render::CpuCaster caster(store, ro);
  const struct {
    geo::CameraPose pose;
    bool seen;
  } cases[] = {{{27.5, 86.925, 5050, 0, -1, 0}, false},
               {{28.8, 86.925, 8400, 180, -3, 0}, true},
               {{27.3, 86.925, 40000, 0, -25, 0}, true}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.pose.latDeg);
    render::Frame f = caster.render(geo::makeCamera(store.manifest().georef(), c.pose, ro.fovDeg, ro.width, ro.height));
    layers::Colormap cm;
    const draw::FurnitureScene sc = render::furnitureScene(f, {&store}, c.pose, ro, std::nullopt, cm);
    const draw::FurnitureLayout l = draw::layoutFurniture(sc, 0, draw::Notation::Decimal);
    ASSERT_EQ(l.placemarks.size(), 1u);
    EXPECT_TRUE(l.placemarks[0].onImage);
    EXPECT_EQ(l.placemarks[0].seen, c.seen);
    EXPECT_EQ(l.placemarks[0].labelled, c.seen);
    // The exact sight line, the camera's height above its ground kept (the store is above the
    // geoid: GroundModel's heights are ellipsoidal, the renderer's the store's own).
    const geo::LatLon cam{c.pose.latDeg, c.pose.lonDeg}, place{28.3, 86.925};
    const measure::SightResult los = measure::lineOfSight(
        ground, {cam, ground.heightAt(cam) + c.pose.altM - store.groundHeight(cam)}, {place, ground.heightAt(place)});
    EXPECT_EQ(los.visible, c.seen);
    // Drawn: the marker's red centre where the layout put it, or nothing of it.
    render::drawFurniture(f, {&store}, c.pose, ro);
    const size_t i = size_t(l.placemarks[0].y) * size_t(ro.width) + size_t(l.placemarks[0].x);
    const bool red = f.rgba[4 * i] == 200 && f.rgba[4 * i + 1] == 30 && f.rgba[4 * i + 2] == 30;
    EXPECT_EQ(red, c.seen);
  }
}

TEST(FurnitureRender, PlacemarksFromAVectorFileInAnyCrs) {
  // Two named points in WGS 84 and one in UTM 32N (GeoJSON's old "crs" member, as GDAL writes
  // it): read into WGS 84 with their names, drawn exactly as the same places given by --placemark.
  test::TempDir tmp;
  {
    std::ofstream f(tmp / "places.geojson");
    f << R"({"type":"FeatureCollection","features":[
      {"type":"Feature","properties":{"name":"Gothenburg","pop":600000},"geometry":{"type":"Point","coordinates":[11.9746,57.7089]}},
      {"type":"Feature","properties":{"NAME":"Styrsö"},"geometry":{"type":"Point","coordinates":[11.79,57.615]}},
      {"type":"Feature","properties":{"name":"a line"},"geometry":{"type":"LineString","coordinates":[[11,57],[12,58]]}}]})";
    // The Älvsborg Bridge in UTM 32N (GeographicLib's forward projection).
    int zone = 0;
    bool north = false;
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(57.6886, 11.9005, zone, north, x, y, 32);
    std::ofstream u(tmp / "utm.geojson");
    u << std::setprecision(12)
      << R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"EPSG:32632"}},"features":[
      {"type":"Feature","properties":{"label":"Bridge"},"geometry":{"type":"Point","coordinates":[)"
      << x << "," << y << "]}}]}";
    std::ofstream l(tmp / "lines.geojson");
    l << R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[11,57],[12,58]]}}]})";
  }
  render::RenderOptions o;
  o.placemarks = draw::parsePlacemarks("57.7,11.97,first");
  o.placemarksFile = tmp / "places.geojson";
  const std::vector<draw::Placemark> p = render::placemarksOf(o);
  ASSERT_EQ(p.size(), 3u);  // the CLI's first, then the file's points (the line skipped)
  EXPECT_EQ(p[0].text, "first");
  EXPECT_EQ(p[1].text, "Gothenburg");
  EXPECT_DOUBLE_EQ(p[1].latDeg, 57.7089);
  EXPECT_DOUBLE_EQ(p[1].lonDeg, 11.9746);
  EXPECT_EQ(p[2].text, "Styrsö");
  o.placemarks.clear();
  o.placemarksFile = tmp / "utm.geojson";
  const std::vector<draw::Placemark> u = render::placemarksOf(o);
  ASSERT_EQ(u.size(), 1u);
  EXPECT_EQ(u[0].text, "Bridge");           // the first text field where none is called name
  EXPECT_NEAR(u[0].latDeg, 57.6886, 1e-7);  // PROJ's transverse Mercator against GeographicLib's
  EXPECT_NEAR(u[0].lonDeg, 11.9005, 1e-7);
  o.placemarksFile = tmp / "lines.geojson";
  try {
    render::placemarksOf(o);
    FAIL() << "a file of lines has no placemarks";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "--placemarks: " + tmp / "lines.geojson" +
                  ": no points in it (placemarks are points; lines and polygons: build --vector)");
  }
  // The file's places render as the same places typed.
  const std::string base = "render '" + test::storeDir() +
                           "/srtm3.tcs' --backend cpu --camera 57.55,11.70,6000,30,-30 --size 320x180 --quiet -o ";
  ASSERT_EQ(test::runTerracast(base + "file.png --placemarks places.geojson", tmp.path()).rc, 0);
  ASSERT_EQ(test::runTerracast(base + "typed.png --placemark '57.7089,11.9746,Gothenburg' --placemark "
                                      "'57.615,11.79,Styrsö'",
                               tmp.path())
                .rc,
            0);
  ASSERT_EQ(test::runTerracast(base + "none.png", tmp.path()).rc, 0);
  int w = 0, h = 0;
  const auto file = readRgb(tmp / "file.png", w, h), typed = readRgb(tmp / "typed.png", w, h),
             none = readRgb(tmp / "none.png", w, h);
  EXPECT_EQ(file, typed);
  EXPECT_NE(file, none);
  // A file OGR cannot open: one line naming it, nothing written.
  const test::CmdResult bad = test::runTerracast(base + "bad.png --placemarks nope.geojson", tmp.path());
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("--placemarks: nope.geojson: OGR cannot open it as vector data"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(std::filesystem::exists(tmp / "bad.png"));
}
