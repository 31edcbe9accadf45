// Vertical datum (issue 13): heights above the geoid (SRTM, ETOPO, most DEMs) against heights
// above the WGS 84 ellipsoid (GNSS, lidar DSMs). The store records which; stores cast together
// are put on one datum with EGM96 (proj-data's egm96_15.gtx through PROJ). Checked against
// NGA's published EGM96 values and GDAL's own vertical transform (EPSG:4326+5773 -> EPSG:4979),
// and on the GPU: a real DEM made ellipsoidal meets its geoid original without a step.
#include <gtest/gtest.h>

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "app/render/StoreStack.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "geo/Proj.h"
#include "layers/GdalSource.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace tc {
namespace {

/// GDAL's EGM96 geoid height at (lat, lon): an ellipsoidal height from a geoid height of 0.
double gdalUndulation(double lat, double lon) {
  static const std::unique_ptr<OGRCoordinateTransformation> t = [] {
    OGRSpatialReference geoid, ellipsoid;
    geoid.SetFromUserInput("EPSG:4326+5773");
    ellipsoid.SetFromUserInput("EPSG:4979");
    geoid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    ellipsoid.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    return std::unique_ptr<OGRCoordinateTransformation>(OGRCreateCoordinateTransformation(&geoid, &ellipsoid));
  }();
  if (!t) return NAN;
  double x = lon, y = lat, z = 0;
  return t->Transform(1, &x, &y, &z) ? z : NAN;
}

/// The SRTM tile's window [col0, col0 + n) x [row0, row0 + n) in ellipsoidal heights (each
/// sample plus GDAL's EGM96 height there), as a GeoTIFF in EPSG:4979.
void writeEllipsoidalCrop(const std::string& hgt, const std::string& out, int col0, int row0, int n) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> src(GDALDataset::Open(hgt.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(src);
  double gt[6];
  ASSERT_EQ(src->GetGeoTransform(gt), CE_None);
  std::vector<float> v(size_t(n) * size_t(n));
  ASSERT_EQ(src->GetRasterBand(1)->RasterIO(GF_Read, col0, row0, n, n, v.data(), n, n, GDT_Float32, 0, 0), CE_None);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double lon = gt[0] + (col0 + c + 0.5) * gt[1], lat = gt[3] + (row0 + r + 0.5) * gt[5];
      v[size_t(r) * n + c] += float(gdalUndulation(lat, lon));
    }
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  std::unique_ptr<GDALDataset> dst(drv->Create(out.c_str(), n, n, 1, GDT_Float32, nullptr));
  ASSERT_TRUE(dst);
  const double ngt[6] = {gt[0] + col0 * gt[1], gt[1], 0, gt[3] + row0 * gt[5], 0, gt[5]};
  dst->SetGeoTransform(const_cast<double*>(ngt));
  OGRSpatialReference srs;
  srs.SetFromUserInput("EPSG:4979");
  dst->SetSpatialRef(&srs);
  ASSERT_EQ(dst->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, n, n, v.data(), n, n, GDT_Float32, 0, 0), CE_None);
}

class VerticalDatum : public test::GlSuite<::testing::Test> {};

}  // namespace

TEST(VerticalDatumUnit, Egm96AgainstNgasTestValues) {
  // NGA's EGM96 interpolation check points (lat, lon east, N metres). PROJ interpolates the 15'
  // grid bilinearly, NGA's program by spline: within 0.06 m here.
  struct P {
    double lat, lon, n;
  };
  const P pts[] = {{38.6281550, 269.7791550, -31.628}, {-14.6212170, 305.0211140, -2.969},
                   {46.8743190, 102.4487290, -43.575}, {-23.6174460, 133.8747120, 15.871},
                   {38.6254730, 359.9995000, 50.066},  {-0.4667440, 0.0023000, 17.329}};
  for (const P& p : pts) {
    const double lon = p.lon > 180 ? p.lon - 360 : p.lon;
    EXPECT_NEAR(geo::proj::egm96UndulationM(p.lat, lon), p.n, 0.1) << p.lat << "," << p.lon;
    EXPECT_NEAR(geo::proj::egm96UndulationM(p.lat, lon), gdalUndulation(p.lat, lon), 0.01);
  }
}

TEST(VerticalDatumUnit, TheStoreRecordsWhatTheHeightsAreAbove) {
  test::TempDir tmp;
  const std::string crop = tmp / "crop4979.tif";
  writeEllipsoidalCrop(test::dataDir() + "/N57E011.hgt", crop, 800, 200, 64);
  {
    const std::unique_ptr<layers::RasterSource> src = layers::openGdalSource(crop, {});
    EXPECT_EQ(src->heightDatum(), geo::HeightDatum::Ellipsoid);  // a 3D CRS
    clipmap::buildStore(*src, tmp / "e.tcs");
    EXPECT_EQ(clipmap::Store::open(tmp / "e.tcs").manifest().datum, geo::HeightDatum::Ellipsoid);
    clipmap::BuildOptions bo;
    bo.heightDatum = geo::HeightDatum::Geoid;  // --vertical geoid
    clipmap::buildStore(*src, tmp / "g.tcs", bo);
    EXPECT_EQ(clipmap::Store::open(tmp / "g.tcs").manifest().datum, geo::HeightDatum::Geoid);
  }
  const std::unique_ptr<layers::RasterSource> hgt = layers::openGdalSource(test::dataDir() + "/N57E011.hgt", {});
  EXPECT_EQ(hgt->heightDatum(), geo::HeightDatum::Geoid);
  // A store without the record (before issue 13) reads as geoid; a bad value is refused.
  clipmap::Manifest m = clipmap::Store::open(test::storeDir() + "/srtm3.tcs").manifest();
  std::string text = m.serialize();
  EXPECT_NE(text.find("vertical-datum geoid\n"), std::string::npos);
  const size_t at = text.find("vertical-datum geoid\n");
  EXPECT_EQ(clipmap::Manifest::parse("old", std::string(text).erase(at, 21)).datum, geo::HeightDatum::Geoid);
  EXPECT_THROW(clipmap::Manifest::parse("bad", std::string(text).replace(at, 20, "vertical-datum navd8")), Error);
}

TEST_F(VerticalDatum, AnEllipsoidalDsmMeetsAGeoidDemWithoutAStep) {
  // Gothenburg's hills in SRTM3 (EGM96 heights) and the same samples over 0.17 x 0.17 degrees
  // made ellipsoidal (+36 m here): cast together, the ellipsoidal store is moved down onto the
  // geoid, so where it wins a pixel its hit is the SRTM tile's own to the geoid's spread.
  test::TempDir tmp;
  const std::string crop = tmp / "crop4979.tif";
  writeEllipsoidalCrop(test::dataDir() + "/N57E011.hgt", crop, 800, 200, 200);
  {
    const std::unique_ptr<layers::RasterSource> src = layers::openGdalSource(crop, {});
    clipmap::BuildOptions bo;
    bo.tileSize = 64;
    clipmap::buildStore(*src, tmp / "city.tcs", bo);
  }
  const clipmap::Store srtm = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const clipmap::Store city = clipmap::Store::open(tmp / "city.tcs");
  render::RenderOptions o;
  o.lod = render::LodMode::Exact;  // level 0 in both stores: the same samples, whatever their tiles
  o.width = 200;
  o.height = 150;
  render::StoreStack stack({&srtm, &city}, o);
  const render::StoreStack::VerticalShift& v = stack.verticalShift(1);
  ASSERT_TRUE(v.applied);
  const double nCentre = gdalUndulation(57.75, 11.75);
  EXPECT_GT(nCentre, 30);
  EXPECT_NEAR(v.metres, -nCentre, 0.05);
  EXPECT_LT(v.spreadM, 0.5);
  EXPECT_FALSE(stack.verticalShift(0).applied);
  EXPECT_NE(stack.describeShift(1).find("placed on the geoid"), std::string::npos) << stack.describeShift(1);

  for (const geo::CameraPose& pose : {geo::CameraPose{57.70, 11.75, 5000, 0, -45, 0},   // over the south edge
                                      geo::CameraPose{57.75, 11.60, 4000, 90, -35, 0}}) {  // from the west
    const render::Frame S = stack.render(pose);
    render::RayCaster alone(srtm, o);
    const render::Frame A = alone.render(geo::makeCamera(srtm.manifest().georef(), pose, o.fovDeg, o.width, o.height));
    std::vector<double> d;
    for (size_t p = 0; p < size_t(S.width * S.height); ++p)
      if (S.store[p] == 1 && !std::isnan(A.hit[4 * p + 2])) d.push_back(std::abs(double(S.hit[4 * p + 2]) - A.hit[4 * p + 2]));
    ASSERT_GT(d.size(), 2000u) << "the city store wins too few pixels";
    std::sort(d.begin(), d.end());
    std::printf("%zu city pixels: |stack - SRTM alone| median %.3f m, 95th %.3f m, max %.3f m (shift %.2f m)\n", d.size(),
                d[d.size() / 2], d[d.size() * 95 / 100], d.back(), v.metres);
    // Unshifted, every one of these would be about 36 m off (a step at the store's edge).
    EXPECT_LT(d[d.size() / 2], 0.5) << "median";
    EXPECT_LT(d[d.size() * 95 / 100], 2.0) << "95th percentile";  // silhouettes: a neighbouring sample
  }
}

}  // namespace tc
