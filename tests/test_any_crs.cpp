// Any CRS PROJ knows (issue 13). Small rasters in EPSG:3857, 2193, 2154, 27700, 28992, 2263 (US
// survey feet) and 32633, each warped by GDAL from the real ETOPO5 over the CRS's own country,
// are built in their native grids and rendered. Their placement is checked against GDAL's own
// transform (OGRCoordinateTransformation, not terracast's PROJ calls): grid points to
// longitude/latitude and back, and a goto to a place GDAL names lands its centre ray on that
// place's cell within half a cell, the place within 0.5 px of the screen centre.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include <GeographicLib/Geodesic.hpp>
#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

#include "app/render/CameraGround.h"
#include "app/render/RayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "layers/GdalSource.h"
#include "tests/GdalSupport.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace tc {
namespace {

struct CrsCase {
  int epsg;
  double xmin, ymin, xmax, ymax;  ///< the raster's extent, native units
  geo::CrsKind kind;
  const char* where;
};

// Each over its own country; 48 x 48 samples warped bilinearly from ETOPO5 (5 arc-minutes).
const CrsCase kCases[] = {
    {3857, 1000000, 5500000, 1600000, 6100000, geo::CrsKind::Projected, "Alps (Web Mercator)"},
    {2193, 1700000, 5300000, 1900000, 5500000, geo::CrsKind::Projected, "Wellington (NZTM)"},
    {2154, 600000, 6300000, 1000000, 6700000, geo::CrsKind::Projected, "Massif Central (Lambert-93)"},
    {27700, 200000, 100000, 600000, 500000, geo::CrsKind::Projected, "Wales (British National Grid, OSGB36)"},
    {28992, 0, 300000, 300000, 600000, geo::CrsKind::Projected, "the Netherlands (RD New, Bessel)"},
    {2263, 900000, 100000, 1300000, 500000, geo::CrsKind::Projected, "Long Island (State Plane, US survey feet)"},
    {32633, 300000, 5100000, 700000, 5500000, geo::CrsKind::Utm, "Austria (UTM 33N)"},
};

std::string warpEtopo5(const CrsCase& c, const std::string& dst) {
  EXPECT_TRUE(test::warpEtopo5(test::dataDir(), "EPSG:" + std::to_string(c.epsg), c.xmin, c.ymin, c.xmax, c.ymax, 48, 48, dst));
  return dst;
}

/// GDAL's own native -> WGS 84 (longitude, latitude) for the case's CRS.
struct GdalTransform {
  explicit GdalTransform(int epsg) {
    src.importFromEPSG(epsg);
    dst.importFromEPSG(4326);
    src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    dst.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    ct.reset(OGRCreateCoordinateTransformation(&src, &dst));
  }
  geo::LatLon toGeo(glm::dvec2 xy) const {
    double x = xy.x, y = xy.y;
    EXPECT_TRUE(ct->Transform(1, &x, &y));
    return {y, x};
  }
  OGRSpatialReference src, dst;
  std::unique_ptr<OGRCoordinateTransformation> ct;
};

double metresBetween(geo::LatLon a, geo::LatLon b) {
  double s = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latDeg, a.lonDeg, b.latDeg, b.lonDeg, s);
  return s;
}

void PrintTo(const CrsCase& c, std::ostream* os) { *os << "EPSG:" << c.epsg << " over " << c.where; }

class AnyCrs : public test::GlSuite<::testing::TestWithParam<CrsCase>> {};

TEST_P(AnyCrs, BuildsInItsNativeGridAndPlacesAsGdalDoes) {
  const CrsCase& c = GetParam();
  SCOPED_TRACE(::testing::Message() << "EPSG:" << c.epsg << " over " << c.where);
  test::TempDir tmp;
  const std::string tif = warpEtopo5(c, tmp / "dem.tif");
  const std::unique_ptr<layers::RasterSource> src = layers::openGdalSource(tif);
  const geo::Georef& g = src->georef();
  ASSERT_EQ(g.crs().kind, c.kind) << g.crs().describe();
  EXPECT_EQ(g.crs().epsg, c.epsg);
  clipmap::BuildOptions bo;
  bo.tileSize = 32;  // several tiles and two levels
  clipmap::buildStore(*src, tmp / "dem.tcs", bo);
  const clipmap::Store store = clipmap::Store::open(tmp / "dem.tcs");
  const geo::Georef sg = store.manifest().georef();  // as read back from the manifest
  ASSERT_TRUE(sg.crs().sameAs(g.crs()));

  // Grid points to WGS 84 as GDAL transforms them, and back to the grid.
  const GdalTransform gdal(c.epsg);
  const double cellM = std::sqrt(sg.metresPerColumn() * sg.metresPerRow());
  double worstM = 0, worstBackCells = 0;
  for (double u : {0.0, 0.25, 0.5, 0.75, 1.0})
    for (double v : {0.0, 0.3, 0.6, 1.0}) {
      const glm::dvec2 q{u * double(sg.width()), v * double(sg.height())};
      const geo::LatLon ours = sg.gridToGeo(q), theirs = gdal.toGeo(sg.gridToNative(q));
      worstM = std::max(worstM, metresBetween(ours, theirs));
      const glm::dvec2 back = sg.geoToGrid(theirs);
      worstBackCells = std::max({worstBackCells, std::abs(back.x - q.x), std::abs(back.y - q.y)});
    }
  std::printf("EPSG:%d: cell %.1f m on the ground, grid -> WGS 84 within %.3g m of GDAL, back within %.3g cells\n",
              c.epsg, cellM, worstM, worstBackCells);
  EXPECT_LT(worstM, 0.01 * cellM);
  EXPECT_LT(worstBackCells, 0.01);
  // The frame is true to the ground at the centre: a cell's metres are the geodesic's.
  const glm::dvec2 mid{0.5 * double(sg.width()), 0.5 * double(sg.height())};
  EXPECT_NEAR(metresBetween(gdal.toGeo(sg.gridToNative(mid)), gdal.toGeo(sg.gridToNative(mid + glm::dvec2(1, 0)))),
              sg.metresPerColumn(), 1e-3 * sg.metresPerColumn());

  // A goto to places GDAL names: the centre ray hits the place's own cell.
  render::RenderOptions o;
  o.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  o.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  o.width = 129;
  o.height = 129;
  o.fovDeg = 50;
  render::RayCaster caster(store, o);
  const double pixelRad = 2 * std::tan(0.5 * o.fovDeg * 3.14159265358979 / 180) / o.height;
  for (const glm::dvec2 target : {glm::dvec2(14.3, 30.7), glm::dvec2(30.5, 12.25), glm::dvec2(24.0, 24.0)}) {
    SCOPED_TRACE(::testing::Message() << "goto grid " << target.x << ", " << target.y);
    const geo::LatLon place = gdal.toGeo(sg.gridToNative(target));
    const double range = 6 * cellM;
    const geo::CameraPose pose = render::gotoPose(store, place, range, 30, -55, o, "goto");
    const render::Frame f = caster.render(geo::makeCamera(sg, pose, o.fovDeg, o.width, o.height));
    const size_t i = size_t(o.height / 2) * size_t(o.width) + size_t(o.width / 2);
    ASSERT_EQ(f.info[4 * i + 2], 1.0f) << "the centre ray must hit";
    const glm::dvec2 hit{f.hit[4 * i], f.hit[4 * i + 1]};
    EXPECT_LT(std::abs(hit.x - target.x), 0.5);
    EXPECT_LT(std::abs(hit.y - target.y), 0.5);
    // In pixels: the hit's ground offset over the footprint of a pixel there (range x angle).
    const double offM = metresBetween(sg.gridToGeo(hit), place);
    EXPECT_LT(offM / (double(f.hit[4 * i + 3]) * pixelRad), 0.5) << offM << " m off";
    EXPECT_NEAR(double(f.hit[4 * i + 3]), range, 0.02 * range) << "the centre ray hits at the goto's range";
    // The heading is true (grid north corrected by the CRS's convergence there): the ground
    // under the camera sees the hit at a geodesic azimuth of 30 degrees.
    double s12 = 0, azi1 = 0, azi2 = 0;
    GeographicLib::Geodesic::WGS84().Inverse(pose.latDeg, pose.lonDeg, place.latDeg, place.lonDeg, s12, azi1, azi2);
    EXPECT_NEAR(azi1, 30, 0.2) << "convergence " << sg.gridConvergenceDeg(place) << " deg";
  }
}

TEST(HeightUnits, FeetOfAVerticalCrsOrOfTheBandAreMetresInTheStore) {
  // The Long Island raster (heights in metres, band unit "m") said to be in NAVD88 height
  // (ftUS) by a compound CRS, and with its band unit set to "ft": every height is converted.
  test::TempDir tmp;
  const std::string tif = warpEtopo5(kCases[5], tmp / "ny.tif");
  std::vector<float> metres(48), ftUs(48), ft(48), given(48);
  layers::openGdalSource(tif)->readRows(20, 1, metres.data());
  layers::GdalSourceOptions o;
  o.assignCrs = "EPSG:2263+6360";
  const auto compound = layers::openGdalSource(tif, o);
  EXPECT_EQ(compound->georef().crs().epsg, 2263) << "the horizontal part";
  EXPECT_NE(compound->heightNote().find("US survey foot"), std::string::npos) << compound->heightNote();
  compound->readRows(20, 1, ftUs.data());
  ASSERT_TRUE(test::gdalTranslate(tif, tmp / "ft.tif", {"-q", "-a_srs", "EPSG:2263"}));
  GDALDatasetH ds = GDALOpen((tmp / "ft.tif").c_str(), GA_Update);
  ASSERT_NE(ds, nullptr);
  GDALSetRasterUnitType(GDALGetRasterBand(ds, 1), "ft");
  GDALClose(ds);
  layers::openGdalSource(tmp / "ft.tif")->readRows(20, 1, ft.data());
  o.zFactor = 2;  // --z-factor overrides what the file says
  layers::openGdalSource(tif, o)->readRows(20, 1, given.data());
  for (int i = 0; i < 48; ++i) {
    EXPECT_FLOAT_EQ(ftUs[size_t(i)], float(double(metres[size_t(i)]) * 1200.0 / 3937.0));
    EXPECT_FLOAT_EQ(ft[size_t(i)], float(double(metres[size_t(i)]) * 0.3048));
    EXPECT_FLOAT_EQ(given[size_t(i)], 2 * metres[size_t(i)]);
  }
  // A unit terracast does not know is an error that says what to give.
  ds = GDALOpen((tmp / "ft.tif").c_str(), GA_Update);
  GDALSetRasterUnitType(GDALGetRasterBand(ds, 1), "furlong");
  GDALClose(ds);
  try {
    layers::openGdalSource(tmp / "ft.tif");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("heights in 'furlong', a unit terracast does not know; give --z-factor"),
              std::string::npos)
        << e.what();
  }
}

TEST(Reproject, CrsAtBuildWarpsTheHeightsBilinearlyAtGdalsPositions) {
  // --crs EPSG:3035 on the real SRTM3 tile: the source is GDAL's warped VRT, read band by band.
  // Each of its samples is checked against the bilinear interpolation of the tile at the place
  // GDAL's own transform (OGRCoordinateTransformation, EPSG:3035 -> WGS 84) puts it.
  const std::string hgt = test::dataDir() + "/N57E011.hgt";
  layers::GdalSourceOptions o;
  o.targetCrs = "EPSG:3035";
  const auto warped = layers::openGdalSource(hgt, o);
  const geo::Georef& g = warped->georef();
  ASSERT_EQ(g.crs().epsg, 3035);
  ASSERT_EQ(g.crs().kind, geo::CrsKind::Projected);
  const auto tile = layers::openGdalSource(hgt);
  const int64_t n = tile->width();  // 1201 x 1201, 11..12 E, 57..58 N, pixel-is-area corners
  std::vector<float> src(static_cast<size_t>(n * n));
  tile->readRows(0, n, src.data());
  const geo::GeoTransform st = tile->georef().transform();
  const GdalTransform gdal(3035);
  const int64_t w = warped->width();
  std::vector<float> row(static_cast<size_t>(w));
  int64_t compared = 0, nodata = 0;
  double worst = 0, sumAbs = 0;
  for (int64_t r = 3; r < warped->height(); r += 61) {
    warped->readRows(r, 1, row.data());
    for (int64_t c = 0; c < w; c += 7) {
      const geo::LatLon ll = gdal.toGeo(g.gridToNative({double(c) + 0.5, double(r) + 0.5}));
      const double px = (ll.lonDeg - st.x0) / st.dx - 0.5, py = (ll.latDeg - st.y0) / st.dy - 0.5;
      const bool inside = px >= 1 && py >= 1 && px <= double(n) - 2 && py <= double(n) - 2;  // a whole kernel
      const float v = row[static_cast<size_t>(c)];
      if (!inside) {
        nodata += std::isnan(v);
        continue;
      }
      const int64_t x0 = int64_t(std::floor(px)), y0 = int64_t(std::floor(py));
      const double fx = px - double(x0), fy = py - double(y0);
      auto at = [&](int64_t x, int64_t y) { return double(src[static_cast<size_t>(y * n + x)]); };
      const double want = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) +
                          fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
      ASSERT_FALSE(std::isnan(v)) << r << "," << c << " lies inside the tile";
      // The warper's bilinear widens its kernel where it shrinks (74 m samples from 50 m
      // columns): the value lies within the 4 x 4 source samples around the place.
      double lo = 1e30, hi = -1e30;
      for (int64_t y = y0 - 1; y <= y0 + 2; ++y)
        for (int64_t x = x0 - 1; x <= x0 + 2; ++x) {
          lo = std::min(lo, at(x, y));
          hi = std::max(hi, at(x, y));
        }
      EXPECT_GE(double(v), lo - 1e-3) << r << "," << c;
      EXPECT_LE(double(v), hi + 1e-3) << r << "," << c;
      worst = std::max(worst, std::abs(double(v) - want));
      sumAbs += std::abs(double(v) - want);
      ++compared;
    }
  }
  const double mean = sumAbs / double(std::max<int64_t>(compared, 1));
  std::printf("--crs EPSG:3035: %lld samples, each within the source samples around GDAL's position, %.3g m from "
              "their bilinear value on average (worst %.3g m); %lld outside the tile are nodata\n",
              (long long)compared, mean, worst, (long long)nodata);
  EXPECT_GT(compared, 1000);
  EXPECT_GT(nodata, 10) << "the tile's corners, tilted in LAEA, leave samples without data";
  EXPECT_LT(mean, 0.1) << "metres";
}

INSTANTIATE_TEST_SUITE_P(NationalGrids, AnyCrs, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<CrsCase>& i) { return "EPSG" + std::to_string(i.param.epsg); });

}  // namespace
}  // namespace tc
