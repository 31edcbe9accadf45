// Grids the other way round: a south-up GeoTIFF (rows from the south, positive pixel height)
// builds the same store and renders the same image as its north-up original; a global grid seen
// across the antimeridian (180 E = 180 W, ETOPO5's west and east edges).
#include <gtest/gtest.h>

#include <cpl_conv.h>
#include <gdal.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "app/reference/CpuRayCaster.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "tests/GpuSupport.h"
#include "tests/ImageSupport.h"
#include "tests/ReferenceCompare.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

/// Writes `src` (one band) as a south-up GeoTIFF: its rows in reverse order and the geotransform
/// that puts them where they were (origin at the south edge, positive pixel height).
void writeSouthUp(const std::string& src, const std::string& dst) {
  GDALAllRegister();
  GDALDatasetH in = GDALOpen(src.c_str(), GA_ReadOnly);
  ASSERT_NE(in, nullptr) << src;
  const int w = GDALGetRasterXSize(in), h = GDALGetRasterYSize(in);
  double gt[6];
  ASSERT_EQ(GDALGetGeoTransform(in, gt), CE_None);
  ASSERT_LT(gt[5], 0);  // the source is north-up
  GDALRasterBandH band = GDALGetRasterBand(in, 1);
  std::vector<float> rows(size_t(w) * size_t(h)), flipped(rows.size());
  ASSERT_EQ(GDALRasterIO(band, GF_Read, 0, 0, w, h, rows.data(), w, h, GDT_Float32, 0, 0), CE_None);
  for (int r = 0; r < h; ++r)
    std::memcpy(&flipped[size_t(r) * size_t(w)], &rows[size_t(h - 1 - r) * size_t(w)], size_t(w) * 4);
  GDALDatasetH out = GDALCreate(GDALGetDriverByName("GTiff"), dst.c_str(), w, h, 1, GDT_Float32, nullptr);
  ASSERT_NE(out, nullptr) << dst;
  const double south[6] = {gt[0], gt[1], 0, gt[3] + gt[5] * h, 0, -gt[5]};
  GDALSetGeoTransform(out, const_cast<double*>(south));
  GDALSetProjection(out, GDALGetProjectionRef(in));
  GDALRasterBandH ob = GDALGetRasterBand(out, 1);
  int hasNodata = 0;
  const double nodata = GDALGetRasterNoDataValue(band, &hasNodata);
  if (hasNodata) GDALSetRasterNoDataValue(ob, nodata);
  ASSERT_EQ(GDALRasterIO(ob, GF_Write, 0, 0, w, h, flipped.data(), w, h, GDT_Float32, 0, 0), CE_None);
  GDALClose(out);
  GDALClose(in);
  // What was written reads back south-up.
  GDALDatasetH back = GDALOpen(dst.c_str(), GA_ReadOnly);
  double bt[6];
  ASSERT_EQ(GDALGetGeoTransform(back, bt), CE_None);
  EXPECT_GT(bt[5], 0);
  GDALClose(back);
}

int maxDifference(const test::Rgba8& a, const test::Rgba8& b) {
  int mx = 0;
  for (size_t i = 0; i < a.px.size(); ++i) mx = std::max(mx, std::abs(int(a.px[i]) - int(b.px[i])));
  return mx;
}

}  // namespace

TEST(Orientation, SouthUpGeoTiffBuildsAndRendersAsItsNorthUpSource) {
  test::TempDir tmp;
  const std::string north = test::dataDir() + "/olinda_dem_utm25s.tif";
  writeSouthUp(north, tmp / "south.tif");
  if (HasFailure()) return;
  for (const std::string name : {"north", "south"}) {
    const std::string src = name == "north" ? north : tmp / "south.tif";
    const test::CmdResult r =
        test::runTerracast("build '" + src + "' -o " + name + ".tcs --tile-size 32 --quiet", tmp.path());
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  const clipmap::Store a = clipmap::Store::open(tmp / "north.tcs"), b = clipmap::Store::open(tmp / "south.tcs");
  const clipmap::Manifest &ma = a.manifest(), &mb = b.manifest();
  ASSERT_EQ(ma.width, mb.width);
  ASSERT_EQ(ma.height, mb.height);
  ASSERT_EQ(ma.levelCount(), mb.levelCount());
  EXPECT_DOUBLE_EQ(ma.transform.x0, mb.transform.x0);
  EXPECT_DOUBLE_EQ(ma.transform.y0, mb.transform.y0);
  EXPECT_DOUBLE_EQ(ma.transform.dx, mb.transform.dx);
  EXPECT_DOUBLE_EQ(ma.transform.dy, mb.transform.dy);
  EXPECT_EQ(ma.hMinM, mb.hMinM);
  EXPECT_EQ(ma.hMaxM, mb.hMaxM);
  // Every tile of every level holds the same samples, north row first.
  std::vector<float> ta(size_t(ma.tileW) * size_t(ma.tileH)), tb(ta.size());
  int tiles = 0, same = 0;
  for (int l = 0; l < ma.levelCount(); ++l)
    for (int ty = 0; ty < ma.levels[size_t(l)].tilesY; ++ty)
      for (int tx = 0; tx < ma.levels[size_t(l)].tilesX; ++tx) {
        ASSERT_EQ(a.readTile(l, tx, ty, ta.data()), clipmap::TileStatus::Ok);
        ASSERT_EQ(b.readTile(l, tx, ty, tb.data()), clipmap::TileStatus::Ok);
        ++tiles;
        same += std::memcmp(ta.data(), tb.data(), ma.tileBytes()) == 0;
      }
  EXPECT_EQ(same, tiles);
  // Point samples against the source file itself: (55, 55) is 33 m (gdallocationinfo), and the
  // north-west corner sample is the first row's.
  EXPECT_EQ(b.cellHeight(0, 55, 55), 33.0f);
  EXPECT_EQ(b.cellHeight(0, 3, 0), a.cellHeight(0, 3, 0));
  // Rendered from the same camera: the same picture, pixel for pixel.
  for (const std::string name : {"north", "south"}) {
    const test::CmdResult r = test::runTerracast(
        "render " + name + ".tcs --camera -8.02,-34.90,800,45,-20 --height-scale 5 --size 96x64 -o " + name + ".png",
        tmp.path());
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  const test::Rgba8 pa = test::readRgba8(tmp / "north.png"), pb = test::readRgba8(tmp / "south.png");
  ASSERT_EQ(pa.px.size(), pb.px.size());
  EXPECT_EQ(maxDifference(pa, pb), 0);
}

namespace {

// Near Fiji, 250 km up, 25 degrees down: the ground in view runs from ~300 km to the horizon, and
// 180 degrees lies ~640 km east of 174 E (west of 174 W): the far part of the view is across it.
class Antimeridian : public test::GlSuite<> {
 protected:
  struct View {
    const char* what;
    geo::CameraPose pose;
  };
  static constexpr View kViews[] = {{"east from 174 E", {-17, 174, 250000, 90, -25, 0}},
                                    {"west from 174 W", {-17, -174, 250000, 270, -25, 0}}};
  static constexpr int kW = 96, kH = 64;

  Antimeridian() : store_(clipmap::Store::open(test::storeDir() + "/etopo5.tcs")), g_(store_.manifest().georef()) {}
  /// The GPU frame (height scale 20) and the reference's camera for a view.
  std::pair<render::Frame, reference::Pinhole> render(const View& v) {
    render::RenderOptions ro;
    ro.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
    ro.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
    ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    ro.heightScale = 20;
    render::RayCaster caster(store_, ro);
    return {caster.render(geo::makeCamera(g_, v.pose, 50, kW, kH)),
            reference::Pinhole::fromPose(g_, v.pose, 50, kW, kH)};
  }

  const clipmap::Store store_;
  const geo::Georef g_;
};

}  // namespace

// GPU and CPU reference agree pixel by pixel on views across the antimeridian.
TEST_F(Antimeridian, GpuAgreesWithTheReferenceAcrossIt) {
  ASSERT_TRUE(g_.wrapsLongitude());
  const reference::HeightPyramid pyr(store_);
  reference::CastOptions co;
  co.heightScale = 20;
  for (const View& v : kViews) {
    SCOPED_TRACE(v.what);
    const auto [f, ref] = render(v);
    const test::Agreement a = test::compareWithReference(f, pyr, ref, co, g_.width());
    EXPECT_GE(a.maskFraction(), 0.995) << a.maskAgree << " of " << a.rays;
    EXPECT_GT(a.bothHit, a.rays / 4);
    EXPECT_GE(a.posFraction(), 0.995) << a.posWithinCell << " of " << a.bothHit;
  }
}

// Rays go on across the seam of a grid that wraps in longitude (traversal.glsl, the reference's
// run()): terrain on both sides of 180 degrees and no sky below the horizon (issue 11 #14).
TEST_F(Antimeridian, TerrainOnBothSidesAndNoSkySeam) {
  for (const View& v : kViews) {
    SCOPED_TRACE(v.what);
    const auto [f, ref] = render(v);
    int down = 0, ground = 0, east = 0, west = 0;
    for (int py = 0; py < kH; ++py)
      for (int px = 0; px < kW; ++px) {
        const size_t i = size_t(py * kW + px);
        // A ray more than 3 degrees below the horizon meets the sea floor within ~5000 km.
        if (ref.rayGrid(px + 0.5, py + 0.5).z > -std::sin(3 * 3.14159265358979323846 / 180)) continue;
        ++down;
        if (f.info[4 * i + 2] < 0.5f) continue;
        ++ground;
        const double lon = g_.gridToGeo({double(f.hit[4 * i]), double(f.hit[4 * i + 1])}).lonDeg;
        east += lon > 170;
        west += lon < -170;
      }
    EXPECT_GT(down, kW * kH / 2);
    EXPECT_EQ(ground, down) << "sky below the horizon: a seam at the antimeridian";
    EXPECT_GT(east, down / 10) << "little terrain between 170 E and 180";
    EXPECT_GT(west, down / 10) << "little terrain between 180 and 170 W";
  }
}
