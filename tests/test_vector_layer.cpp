// Vector layers (issue 16) on real data: Natural Earth's 1:10M countries (npm world-atlas,
// TopoJSON in WGS 84) drawn onto the Olinda store (UTM 25S): the coastline lands on the texels
// GDAL's own rasterizer (with its own reprojection) touches, at level 0 and again at level 2 (each
// level drawn afresh: full alpha, not averaged); Brazil's fill at opacity 0.5 mixes with the
// Landsat layer in linear light in a render; bad input is one line.
#include <gtest/gtest.h>

#include <gdal.h>
#include <gdal_alg.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "clipmap/ColorLayer.h"
#include "clipmap/Manifest.h"
#include "geo/Error.h"
#include "clipmap/Store.h"
#include "layers/Colormap.h"
#include "layers/VectorOverlay.h"
#include "tests/ImageSupport.h"
#include "tests/TestSupport.h"

using namespace tc;
namespace fs = std::filesystem;

namespace {

/// A copy of the Olinda test store in `dir` (layers are added to it).
std::string olindaCopy(const test::TempDir& dir) {
  const std::string to = dir / "olinda.tcs";
  fs::copy(test::storeDir() + "/olinda.tcs", to, fs::copy_options::recursive);
  return to;
}

/// GDAL's own rasterization of the countries' outlines (OGR's Boundary, in WGS 84) onto a grid
/// of the store's CRS, every touched texel: GDAL reprojects the features itself.
std::vector<uint8_t> gdalOutlines(const clipmap::Manifest& layer, int level) {
  GDALAllRegister();
  GDALDatasetH src =
      GDALOpenEx((test::dataDir() + "/countries-10m.json").c_str(), GDAL_OF_VECTOR, nullptr, nullptr, nullptr);
  EXPECT_NE(src, nullptr);
  OGRLayerH countries = GDALDatasetGetLayerByName(src, "countries");
  GDALDatasetH mem = GDALCreate(GDALGetDriverByName("Memory"), "", 0, 0, 0, GDT_Unknown, nullptr);
  OGRSpatialReferenceH wgs84 = OSRNewSpatialReference(nullptr);
  OSRSetWellKnownGeogCS(wgs84, "WGS84");
  OSRSetAxisMappingStrategy(wgs84, OAMS_TRADITIONAL_GIS_ORDER);
  OGRLayerH lines = GDALDatasetCreateLayer(mem, "outlines", wgs84, wkbMultiLineString, nullptr);
  OGR_L_SetSpatialFilterRect(countries, -36, -9, -34, -7);  // around Olinda
  OGR_L_ResetReading(countries);
  for (OGRFeatureH f; (f = OGR_L_GetNextFeature(countries)) != nullptr; OGR_F_Destroy(f)) {
    OGRFeatureH out = OGR_F_Create(OGR_L_GetLayerDefn(lines));
    OGR_F_SetGeometryDirectly(out, OGR_G_Boundary(OGR_F_GetGeometryRef(f)));
    EXPECT_EQ(OGR_L_CreateFeature(lines, out), OGRERR_NONE);
    OGR_F_Destroy(out);
  }
  const clipmap::LevelInfo li = layer.levels[size_t(level)];
  const geo::GeoTransform t = layer.transform;
  const double s = std::ldexp(1.0, level);
  double gt[6] = {t.x0, t.dx * s, 0, t.y0, 0, t.dy * s};
  GDALDatasetH ras = GDALCreate(GDALGetDriverByName("MEM"), "", int(li.width), int(li.height), 1, GDT_Byte, nullptr);
  GDALSetGeoTransform(ras, gt);
  GDALSetProjection(ras, layer.crs.gdalDefinition().c_str());
  int band = 1;
  double one = 1;
  const char* opts[] = {"ALL_TOUCHED=TRUE", nullptr};
  EXPECT_EQ(
      GDALRasterizeLayers(ras, 1, &band, 1, &lines, nullptr, nullptr, &one, const_cast<char**>(opts), nullptr, nullptr),
      CE_None);
  std::vector<uint8_t> px(size_t(li.width * li.height));
  EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(ras, 1), GF_Read, 0, 0, int(li.width), int(li.height), px.data(),
                         int(li.width), int(li.height), GDT_Byte, 0, 0),
            CE_None);
  GDALClose(ras);
  GDALClose(mem);
  GDALClose(src);
  OSRDestroySpatialReference(wgs84);
  return px;
}

}  // namespace

TEST(VectorLayer, TheCoastlineDrapesOntoTheTexelsGdalRasterizesAtEveryLevel) {
  test::TempDir tmp;
  const std::string store = olindaCopy(tmp);
  const test::CmdResult r =
      test::runTerracast("build --vector '" + test::dataDir() +
                             "/countries-10m.json' --vector-name coast --vector-style "
                             "stroke=red,width=1px --vector-resolution 1 --color-tile-size 32 -o '" +
                             store + "'",
                         tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("vector layer,"), std::string::npos) << r.out;
  const clipmap::Store layer = clipmap::Store::open(clipmap::colorLayerDir(store, "coast"), clipmap::Texel::Rgba8Srgb);
  const clipmap::Manifest& m = layer.manifest();
  ASSERT_GE(m.levels.size(), 3u);
  EXPECT_TRUE(m.crs.sameAs(clipmap::Store::open(store).manifest().crs));
  // An overlay by its manifest (above the imagery in the default stack); the record only where it belongs.
  EXPECT_TRUE(m.overlay);
  std::string text = m.serialize();
  const size_t at = text.find("layer-role overlay\n");
  ASSERT_NE(at, std::string::npos);
  EXPECT_THROW(clipmap::Manifest::parse("bad", std::string(text).replace(at, 18, "layer-role vector")), Error);
  EXPECT_FALSE(clipmap::Manifest::parse("imagery", std::string(text).replace(at, 18, "layer-role imagery")).overlay);
  std::string heights = clipmap::Store::open(store).manifest().serialize();
  heights.insert(heights.find("vertical-datum"), "layer-role overlay\n");
  EXPECT_THROW(clipmap::Manifest::parse("heights", heights), Error);
  for (int level : {0, 2}) {
    const std::vector<uint32_t> ours = layer.readLevelRgba8(level);
    const std::vector<uint8_t> gdal = gdalOutlines(m, level);
    ASSERT_EQ(ours.size(), gdal.size());
    int64_t both = 0, oursOnly = 0, gdalOnly = 0, partial = 0;
    for (size_t k = 0; k < ours.size(); ++k) {
      const uint32_t a = ours[k] >> 24;
      const bool drawn = a > 0;
      both += drawn && gdal[k];
      oursOnly += drawn && !gdal[k];
      gdalOnly += !drawn && gdal[k];
      partial += drawn && a != 255;
      if (drawn) {
        EXPECT_EQ(ours[k] & 0xffffffu, 0x0000ffu) << "level " << level << " texel " << k;  // red
      }
    }
    std::printf("level %d: %lld texels drawn by both, %lld by us alone, %lld by GDAL alone\n", level, (long long)both,
                (long long)oursOnly, (long long)gdalOnly);
    EXPECT_GT(both, level == 0 ? 100 : 25);  // the coast crosses the whole store (111 and 28 texels a side)
    EXPECT_LE(oursOnly + gdalOnly, (both + oursOnly + gdalOnly) / 100);
    EXPECT_EQ(partial, 0) << "level " << level << ": a line drawn afresh has full alpha, not an average";
  }
}

TEST(VectorLayer, AFillAtHalfOpacityMixesWithTheImageryInLinearLight) {
  test::TempDir tmp;
  const std::string store = olindaCopy(tmp);
  test::CmdResult r = test::runTerracast("build --vector '" + test::dataDir() +
                                             "/countries-10m.json' --vector-name brazil --vector-style "
                                             "'stroke=#00000000,fill=white,opacity=0.5' --vector-resolution 2 -o '" +
                                             store + "' --quiet",
                                         tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string common = "render '" + store + "' --backend cpu --mode textured --shade off --size 240x180 ";
  // The default stack: the overlay above the imagery, though its 45 m texels are coarser than
  // Landsat's 28.5 m (imagery alone would be stacked coarsest at the bottom).
  r = test::runTerracast(common + "-o on.png --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  r = test::runTerracast(common + "--layers landsat -o off.png --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const test::Rgba8 on = test::readRgba8(tmp / "on.png"), off = test::readRgba8(tmp / "off.png");
  ASSERT_EQ(on.width, off.width);
  int64_t linear = 0, same = 0, other = 0, discriminating = 0;
  for (int y = 0; y < on.height; ++y)
    for (int x = 0; x < on.width; ++x) {
      bool isLinear = true, isSame = true, isSrgbMix = true;
      for (int c = 0; c < 3; ++c) {
        const float a = float(on.at(x, y)[c]) / 255.f, b = float(off.at(x, y)[c]) / 255.f;
        const float mix = layers::linearToSrgb(0.5f * layers::srgbToLinear(b) + 0.5f);
        isLinear = isLinear && std::abs(a - mix) <= 2.5f / 255.f;
        isSame = isSame && std::abs(a - b) <= 1.f / 255.f;
        isSrgbMix = isSrgbMix && std::abs(a - (0.5f * b + 0.5f)) <= 2.5f / 255.f;
      }
      if (isLinear && !isSame) {
        ++linear;
        discriminating += !isSrgbMix;  // the same pixel mixed in sRGB code values would be off
      } else if (isSame) {
        ++same;
      } else {
        ++other;
      }
    }
  const int64_t n = int64_t(on.width) * on.height;
  std::printf("%lld pixels mixed in linear light, %lld unchanged (sea, background), %lld other\n", (long long)linear,
              (long long)same, (long long)other);
  EXPECT_GT(linear, n / 3);               // the land, under Brazil's fill
  EXPECT_GT(discriminating, linear / 2);  // where linear and sRGB mixing differ, it is linear
  EXPECT_GT(same, n / 20);                // the sea beyond the coast and the background
  EXPECT_LT(other, n / 50);               // the coast's edge texels
}

TEST(VectorLayer, BadInputIsOneLineAndLeavesNoLayer) {
  test::TempDir tmp;
  const std::string store = olindaCopy(tmp);
  {
    std::ofstream f(tmp / "sweden.geojson");
    f << R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},)"
      << R"("geometry":{"type":"LineString","coordinates":[[11.9,57.7],[12.0,57.6]]}}]})";
    std::ofstream p(tmp / "point.geojson");
    p << R"({"type":"FeatureCollection","features":[{"type":"Feature","properties":{},)"
      << R"("geometry":{"type":"Point","coordinates":[-34.86,-8.0]}}]})";
    std::ofstream t(tmp / "notes.txt");
    t << "not vector data\n";
  }
  const std::string world = "'" + test::dataDir() + "/countries-10m.json'";
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {"--vector nowhere.geojson -o '" + store + "'", "nowhere.geojson: OGR cannot open it"},
           {"--vector notes.txt -o '" + store + "'", "notes.txt: OGR cannot open it"},
           {"--vector sweden.geojson -o '" + store + "'", "sweden.geojson: no line or polygon of it meets the store"},
           {"--vector point.geojson -o '" + store + "'", "point.geojson: no line or polygon of it meets the store"},
           {"--vector " + world + " --vector-style width=0px -o '" + store + "'", "--vector-style: width=0"},
           {"--vector " + world + " --vector-style colour=red -o '" + store + "'",
            "--vector-style: unknown key 'colour'"},
           {"--vector " + world + " --vector-style stroke=#12345 -o '" + store + "'", "is not a colour"},
           {"--vector " + world + " --vector-style opacity=2 -o '" + store + "'", "--vector-style: opacity=2"},
           {"--vector " + world + " --vector-name 'a b' -o '" + store + "'", "--vector-name: 'a b' may use"},
           {"--vector " + world + " '" + test::dataDir() + "/olinda_dem_utm25s.tif' -o x.tcs",
            "--vector adds a layer to an existing store"},
           {"--vector " + world, "--vector FILE needs -o STORE"}}) {
    const test::CmdResult e = test::runTerracast("build " + args, tmp.path());
    EXPECT_EQ(e.rc, 1) << args;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << args << ": " << e.err;
    EXPECT_NE(e.err.find(what), std::string::npos) << args << ": " << e.err;
  }
  EXPECT_EQ(clipmap::listColorLayers(store), std::vector<std::string>{"landsat"});
  // The style's defaults and its parts.
  const layers::VectorStyle s = layers::parseVectorStyle("");
  EXPECT_EQ(s.width, 2);
  EXPECT_FALSE(s.widthMetres);
  EXPECT_FALSE(s.filled);
  const layers::VectorStyle t = layers::parseVectorStyle(" stroke = SeaGreen , width=15m,fill=#ff000080,opacity=0.25");
  EXPECT_EQ(t.stroke, (std::array<uint8_t, 4>{46, 139, 87, 255}));
  EXPECT_TRUE(t.widthMetres);
  EXPECT_EQ(t.width, 15);
  EXPECT_TRUE(t.filled);
  EXPECT_EQ(t.fill, (std::array<uint8_t, 4>{255, 0, 0, 128}));
  EXPECT_EQ(t.opacity, 0.25);
}
