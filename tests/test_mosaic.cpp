// Mosaics (issue 13): `terracast build DIR|FILE... -o STORE` builds one store from the tiles of
// one grid through a GDAL VRT. The real SRTM3 tile N57E011 split into 4 GeoTIFFs (gdal's own
// translate, quadrants of 600 and 601 samples) builds a store whose tiles are byte-identical to
// the single file's and renders pixel-identical; a missing tile is nodata; tiles that do not
// share one grid are one-line errors naming the tile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gdal.h>
#include <gdal_utils.h>

#include "app/render/RayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"
#include "geo/Error.h"
#include "layers/GdalSource.h"
#include "tests/GdalSupport.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;

namespace tc {
namespace {

class Mosaic : public test::GlSuite<::testing::Test> {};

const std::string kHgt = test::dataDir() + "/N57E011.hgt";

/// gdal_translate SRC DST with the given arguments.
void translate(const std::string& src, const std::string& dst, std::vector<std::string> args) {
  ASSERT_TRUE(test::gdalTranslate(src, dst, std::move(args)));
}

void quadrant(const std::string& dir, const std::string& name, int x, int y, int w, int h,
              std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"-q", "-srcwin", std::to_string(x), std::to_string(y), std::to_string(w), std::to_string(h)};
  args.insert(args.end(), extra.begin(), extra.end());
  translate(kHgt, dir + "/" + name, args);
}

void splitInFour(const std::string& dir) {
  fs::create_directories(dir);
  quadrant(dir, "nw.tif", 0, 0, 600, 600);
  quadrant(dir, "ne.tif", 600, 0, 601, 600);
  quadrant(dir, "sw.tif", 0, 600, 600, 601);
  quadrant(dir, "se.tif", 600, 600, 601, 601);
}

std::string readAll(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

clipmap::Store build(layers::RasterSource& src, const std::string& dir) {
  clipmap::BuildOptions bo;
  bo.tileSize = 256;
  clipmap::buildStore(src, dir, bo);
  return clipmap::Store::open(dir);
}

TEST_F(Mosaic, FourTilesBuildAndRenderAsTheWholeFile) {
  test::TempDir tmp;
  splitInFour(tmp / "tiles");
  std::ofstream(tmp / "tiles/README.txt") << "not a raster: skipped\n";
  const std::unique_ptr<layers::RasterSource> whole = layers::openGdalSource(kHgt);
  const std::unique_ptr<layers::RasterSource> mosaic = layers::openGdalMosaic({tmp / "tiles"});
  EXPECT_NE(mosaic->name().find("a mosaic of 4 rasters"), std::string::npos) << mosaic->name();
  ASSERT_EQ(mosaic->width(), whole->width());
  ASSERT_EQ(mosaic->height(), whole->height());
  const clipmap::Store a = build(*whole, tmp / "whole.tcs"), b = build(*mosaic, tmp / "mosaic.tcs");
  // Every file of the two stores but the manifest (whose source line names the inputs) is the same.
  int files = 0;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(tmp / "whole.tcs")) {
    if (!e.is_regular_file() || e.path().filename() == "manifest.txt") continue;
    const fs::path rel = fs::relative(e.path(), tmp / "whole.tcs");
    ASSERT_TRUE(fs::exists(fs::path(tmp / "mosaic.tcs") / rel)) << rel;
    EXPECT_EQ(readAll(e.path()), readAll(fs::path(tmp / "mosaic.tcs") / rel)) << rel;
    ++files;
  }
  EXPECT_GE(files, 3);  // the levels' tile files
  // And the pictures: on the globe, down and oblique across the tiles' seams.
  render::RenderOptions o;
  o.width = 200;
  o.height = 120;
  for (const geo::CameraPose& pose : {geo::CameraPose{57.5, 11.5, 60000, 0, -90, 0}, geo::CameraPose{57.3, 11.3, 3000, 45, -20, 0}}) {
    render::RayCaster ca(a, o), cb(b, o);
    const render::Frame fa = ca.render(geo::makeCamera(a.manifest().georef(), pose, o.fovDeg, o.width, o.height));
    const render::Frame fb = cb.render(geo::makeCamera(b.manifest().georef(), pose, o.fovDeg, o.width, o.height));
    EXPECT_EQ(fa.rgba, fb.rgba);
    size_t hits = 0;
    for (size_t i = 0; i < fa.info.size(); i += 4) hits += fa.info[i + 2] > 0.5f;
    EXPECT_GT(hits, size_t(o.width * o.height / 3));
  }
}

TEST(MosaicInputs, AMissingTileIsNodataAndAFileListOrGlobWorks) {
  test::TempDir tmp;
  splitInFour(tmp / "tiles");
  // Two diagonal tiles: the grid is their union, the other two quadrants nodata.
  const std::unique_ptr<layers::RasterSource> m = layers::openGdalMosaic({tmp / "tiles/nw.tif", tmp / "tiles/se.tif"});
  ASSERT_EQ(m->width(), 1201);
  ASSERT_EQ(m->height(), 1201);
  std::vector<float> row(1201);
  m->readRows(100, 1, row.data());
  EXPECT_FALSE(std::isnan(row[100]));  // nw
  EXPECT_TRUE(std::isnan(row[900]));   // ne: no tile
  m->readRows(900, 1, row.data());
  EXPECT_TRUE(std::isnan(row[100]));   // sw: no tile
  EXPECT_FALSE(std::isnan(row[900]));  // se
  // A quoted glob is expanded in name order.
  const std::vector<std::string> g = layers::expandRasterInputs({tmp / "tiles/*.tif"});
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(fs::path(g[0]).filename(), "ne.tif");
}

TEST(MosaicInputs, TilesOfAnotherGridAreOneLineErrors) {
  test::TempDir tmp;
  splitInFour(tmp / "tiles");
  auto error = [](const std::vector<std::string>& in) {
    try {
      layers::openGdalMosaic(in);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Half the resolution.
  quadrant(tmp.path(), "coarse.tif", 600, 0, 601, 600, {"-outsize", "50%", "50%"});
  std::string e = error({tmp / "tiles/nw.tif", tmp / "coarse.tif"});
  EXPECT_NE(e.find("coarse.tif: has pixels of"), std::string::npos) << e;
  EXPECT_NE(e.find("one resolution"), std::string::npos) << e;
  // Another CRS.
  quadrant(tmp.path(), "utm.tif", 600, 0, 601, 600, {"-a_srs", "EPSG:32632"});
  e = error({tmp / "tiles/nw.tif", tmp / "utm.tif"});
  EXPECT_NE(e.find("utm.tif: is in"), std::string::npos) << e;
  EXPECT_NE(e.find("reproject"), std::string::npos) << e;
  // Off the grid by half a pixel (the north-east quadrant's corners, half a pixel east).
  const double px = 1.0 / 1200;
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.12f", v);
    return std::string(b);
  };
  quadrant(tmp.path(), "shifted.tif", 600, 0, 601, 600,
           {"-a_ullr", num(11 + 600 * px), num(58 + px / 2), num(11 + 1201 * px), num(58 + px / 2 - 600 * px)});
  e = error({tmp / "tiles/nw.tif", tmp / "shifted.tif"});
  EXPECT_NE(e.find("shifted.tif: is not on the first tile's grid"), std::string::npos) << e;
  // A folder without rasters, the same file twice.
  fs::create_directories(tmp / "empty");
  std::ofstream(tmp / "empty/notes.txt") << "x\n";
  e = error({tmp / "empty"});
  EXPECT_NE(e.find("no raster in it"), std::string::npos) << e;
  e = error({tmp / "tiles/nw.tif", tmp / "tiles/../tiles/nw.tif"});
  EXPECT_NE(e.find("given twice"), std::string::npos) << e;
}

TEST(AssignCrs, ARasterWithoutOneGetsItAndTheErrorSaysHow) {
  // An ESRI ASCII grid of a corner of the SRTM tile, its .prj removed: no CRS.
  test::TempDir tmp;
  quadrant(tmp.path(), "corner.asc", 0, 0, 300, 300, {"-of", "AAIGrid"});
  fs::remove(tmp / "corner.prj");
  try {
    layers::openGdalSource(tmp / "corner.asc");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("corner.asc: has no coordinate reference system; say which it is with --assign-crs"),
              std::string::npos)
        << e.what();
  }
  layers::GdalSourceOptions o;
  o.assignCrs = "EPSG:4326";
  const std::unique_ptr<layers::RasterSource> g = layers::openGdalSource(tmp / "corner.asc", o);
  EXPECT_EQ(g->georef().crs().kind, geo::CrsKind::Geographic);
  EXPECT_NEAR(g->georef().gridToGeo({0, 0}).lonDeg, 11 - 1.0 / 2400, 1e-9);
  // It overrides a file's own too (here to a UTM zone: the numbers are then metres).
  o.assignCrs = "EPSG:32633";
  EXPECT_EQ(layers::openGdalSource(kHgt, o)->georef().crs().zone, 33);
  o.assignCrs = "EPSG:99999";
  EXPECT_THROW(layers::openGdalSource(kHgt, o), Error);
}

}  // namespace
}  // namespace tc
