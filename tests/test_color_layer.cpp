// Colour layers (issue 4): linear-light averaging in the pyramid, coverage, the colour store's
// manifest, and — on the GPU — that draped imagery lands where the DEM says it should: Blue
// Marble's sea against ETOPO5's sign, Landsat 7's coastline against the Olinda DEM's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "clipmap/ColorLayer.h"
#include "clipmap/Store.h"
#include "layers/GdalSource.h"
#include "geo/Error.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

TEST(ColorLayer, CheckerboardAveragesInLinearLightTo188) {
  // 0/255 texels in a checkerboard: the mean in linear light is 0.5, sRGB-encoded 188 (a mean
  // of the encoded values would give 128).
  const uint8_t child[16] = {0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255};
  uint8_t parent[4] = {};
  clipmap::reduceLinear2x2(child, 2, 2, parent);
  EXPECT_EQ(parent[0], 188);
  EXPECT_EQ(parent[1], 188);
  EXPECT_EQ(parent[2], 188);
  EXPECT_EQ(parent[3], 255);
  // Coverage: one opaque white child among three uncovered ones stays white, a quarter covered.
  const uint8_t sparse[16] = {255, 255, 255, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  clipmap::reduceLinear2x2(sparse, 2, 2, parent);
  EXPECT_EQ(parent[0], 255);
  EXPECT_EQ(parent[3], 64);
  // An odd edge: the missing children are absent, not black.
  const uint8_t edge[8] = {255, 255, 255, 255, 255, 255, 255, 255};
  clipmap::reduceLinear2x2(edge, 1, 2, parent);
  EXPECT_EQ(parent[0], 255);
  EXPECT_EQ(parent[3], 255);
}

TEST(ColorLayer, BuiltPyramidIsAColourStoreWithLinearMeans) {
  test::TempDir tmp;
  layers::ColorImage img;
  img.source = "checkerboard";
  img.width = 300;  // not a multiple of the tile: edge tiles are padded
  img.height = 200;
  img.crs = geo::Crs{};
  img.transform = {-30, 0.1, 10, -0.1};
  img.rgba.resize(size_t(img.width * img.height * 4));
  for (int64_t y = 0; y < img.height; ++y)
    for (int64_t x = 0; x < img.width; ++x) {
      uint8_t* p = &img.rgba[size_t((y * img.width + x) * 4)];
      p[0] = p[1] = p[2] = ((x + y) % 2) ? 255 : 0;
      p[3] = 255;
    }
  const std::string dir = clipmap::colorLayerDir(tmp.path(), "chk");
  const clipmap::BuildStats st = clipmap::buildColorLayer(img, dir, 64, false);
  EXPECT_EQ(st.levels, clipmap::levelCountFor(300, 200, 64, 64));
  EXPECT_EQ(clipmap::listColorLayers(tmp.path()), std::vector<std::string>{"chk"});
  const clipmap::Store s = clipmap::Store::open(dir, clipmap::Texel::Rgba8Srgb);
  EXPECT_EQ(s.manifest().texel, clipmap::Texel::Rgba8Srgb);
  EXPECT_EQ(s.manifest().width, 300);
  EXPECT_DOUBLE_EQ(s.manifest().transform.x0, -30);
  std::vector<float> t(64 * 64);
  ASSERT_EQ(s.readTile(1, 0, 0, t.data()), clipmap::TileStatus::Ok);
  const auto* px = reinterpret_cast<const uint8_t*>(t.data());
  for (int i = 0; i < 64 * 64; ++i) {
    ASSERT_EQ(px[4 * i], 188) << i;
    ASSERT_EQ(px[4 * i + 3], 255) << i;
  }
  // Edge padding of level 0 (tile 4 spans columns 256..319 of 300): transparent beyond the grid.
  ASSERT_EQ(s.readTile(0, 4, 0, t.data()), clipmap::TileStatus::Ok);
  EXPECT_EQ(px[4 * 50 + 3], 0);
  EXPECT_EQ(px[4 * 40 + 3], 255);
  // Rebuilding needs --force.
  EXPECT_THROW(clipmap::buildColorLayer(img, dir, 64, false), Error);
}

namespace {

struct Agreement {
  int ground = 0, agree = 0;
  /// Agreement of each pixel's imagery with the DEM's sign dx, dy pixels away (index dy+2, dx+2):
  /// a registered layer agrees best at no shift.
  long shifted[5][5] = {};
  std::string table() const {
    std::string t;
    for (int y = 0; y < 5; ++y) {
      for (int x = 0; x < 5; ++x) t += std::to_string(shifted[y][x]) + " ";
      t += "\n";
    }
    return t;
  }
  long best() const {
    long b = 0;
    for (const auto& row : shifted)
      for (long v : row) b = std::max(b, v);
    return b;
  }
  bool bestAtZero() const {
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 5; ++x)
        if ((x != 2 || y != 2) && shifted[y][x] >= shifted[2][2]) return false;
    return true;
  }
};

/// Straight-down, unshaded textured views: per ground pixel, is the imagery water where the DEM
/// is at or below `seaM`?
Agreement seaAgreement(const std::string& store, const std::vector<geo::CameraPose>& poses, double seaM,
                       bool (*isWater)(const uint8_t*)) {
  const clipmap::Store s = clipmap::Store::open(test::storeDir() + "/" + store + ".tcs");
  render::RenderOptions ro;
  ro.mode = render::ViewMode::Textured;
  ro.shade = false;
  ro.lod = render::LodMode::Exact;  // the level-0 height at every hit
  render::RayCaster caster(s, ro);
  Agreement a;
  for (const geo::CameraPose& pose : poses) {
    const int g0 = a.ground, a0 = a.agree;
    const render::Frame f = caster.render(geo::makeCamera(s.manifest().georef(), pose, 40, 160, 120));
    if (const char* dump = std::getenv("TC_DUMP_DIR")) {  // the views as PPM, for a look at a failure
      std::ofstream ppm(std::string(dump) + "/" + store + "_" + std::to_string(a.ground) + ".ppm", std::ios::binary);
      ppm << "P6\n" << f.width << " " << f.height << "\n255\n";
      for (size_t i = 0; i < size_t(f.width * f.height); ++i)
        ppm.write(reinterpret_cast<const char*>(&f.rgba[4 * i]), 3);
    }
    for (size_t i = 0; i < size_t(f.width * f.height); ++i) {
      if (std::isnan(f.hit[4 * i])) continue;
      ++a.ground;
      const bool sea = f.hit[4 * i + 2] <= seaM, w = isWater(&f.rgba[4 * i]);
      a.agree += sea == w;
      if (sea != w && std::getenv("TC_DEBUG_AGREE"))
        std::printf("%s dem %.0f m rgb %d %d %d\n", sea ? "sea-not-water" : "land-but-water", f.hit[4 * i + 2],
                    f.rgba[4 * i], f.rgba[4 * i + 1], f.rgba[4 * i + 2]);
    }
    if (std::getenv("TC_DEBUG_AGREE"))
      std::printf("view %.0f,%.0f: %d of %d\n", pose.latDeg, pose.lonDeg, a.agree - a0, a.ground - g0);
    for (int y = 2; y < f.height - 2; ++y)
      for (int x = 2; x < f.width - 2; ++x)
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            const size_t i = size_t(y * f.width + x), j = size_t((y + dy) * f.width + x + dx);
            if (std::isnan(f.hit[4 * i]) || std::isnan(f.hit[4 * j])) continue;
            a.shifted[dy + 2][dx + 2] += (f.hit[4 * j + 2] <= seaM) == isWater(&f.rgba[4 * i]);
          }
  }
  return a;
}

}  // namespace

TEST(ColorLayer, StreamedBuildMatchesTheWholeImagesPyramid) {
  // The builder holds one band of tile rows per level (issue 13). Its tiles must be those of the
  // whole image reduced level by level in memory: the real Blue Marble JPEG (4096 x 2048) at a
  // tile size of 96, whose bands end ragged (2048 = 21 x 96 + 32) and whose levels are odd.
  test::TempDir tmp;
  layers::ColorReadOptions co;
  co.extent = std::array<double, 4>{-180, -90, 180, 90};
  const std::unique_ptr<layers::ColorSource> src = layers::openColorRaster(test::dataDir() + "/earth-blue-marble.jpg", co);
  const int tile = 96;
  const clipmap::BuildStats st = clipmap::buildColorLayer(*src, tmp / "bm.tcs", tile, false);
  const clipmap::Store s = clipmap::Store::open(tmp / "bm.tcs", clipmap::Texel::Rgba8Srgb);
  const clipmap::Manifest& m = s.manifest();
  ASSERT_EQ(m.width, 4096);
  ASSERT_EQ(st.levels, m.levelCount());
  const layers::ColorImage whole = layers::readColorRaster(test::dataDir() + "/earth-blue-marble.jpg", co);
  std::vector<uint8_t> level = whole.rgba, next;
  int64_t w = whole.width, h = whole.height;
  std::vector<uint8_t> t(m.tileBytes());
  int64_t compared = 0;
  for (int l = 0; l < m.levelCount(); ++l) {
    const clipmap::LevelInfo& li = m.levels[size_t(l)];
    ASSERT_EQ(li.width, w);
    ASSERT_EQ(li.height, h);
    for (int ty = 0; ty < li.tilesY; ++ty)
      for (int tx = 0; tx < li.tilesX; ++tx) {
        ASSERT_EQ(s.readTile(l, tx, ty, reinterpret_cast<float*>(t.data())), clipmap::TileStatus::Ok);
        for (int r = 0; r < tile; ++r)
          for (int c = 0; c < tile; ++c) {
            const int64_t x = int64_t(tx) * tile + c, y = int64_t(ty) * tile + r;
            const uint8_t* got = t.data() + 4 * (size_t(r) * tile + size_t(c));
            if (x >= w || y >= h) {
              ASSERT_EQ(got[3], 0) << "padding is transparent";
              continue;
            }
            const uint8_t* want = level.data() + 4 * size_t(y * w + x);
            ASSERT_TRUE(std::equal(got, got + 4, want)) << "level " << l << " texel " << x << "," << y;
            ++compared;
          }
      }
    if (l + 1 < m.levelCount()) {
      next.assign(size_t((w + 1) / 2) * size_t((h + 1) / 2) * 4, 0);
      clipmap::reduceLinear2x2(level.data(), w, h, next.data());
      level.swap(next);
      w = (w + 1) / 2;
      h = (h + 1) / 2;
    }
  }
  EXPECT_GT(compared, 4096 * 2048);
}

TEST(ColorLayer, SyntheticImageryIsPlacedOnTheHeightsExtent) {
  const geo::Crs wgs;
  const std::unique_ptr<layers::ColorSource> s = layers::openSyntheticImagery("synthetic:imagery:720x360", wgs, {-180, -90.04, 180, 90.04});
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->width, 720);
  EXPECT_DOUBLE_EQ(s->transform.y0, 90) << "clamped to the pole";
  EXPECT_DOUBLE_EQ(s->transform.dx, 0.5);
  EXPECT_EQ(layers::openSyntheticImagery("lena.png", wgs, {-180, -90, 180, 90}), nullptr);
  EXPECT_THROW(layers::openSyntheticImagery("synthetic:imagery:0x5", wgs, {-180, -90, 180, 90}), Error);
}

TEST(ColorLayer, BlueMarbleSeaAgreesWithEtopo5Sign) {
  render::EglContext ctx;
  // Coasts of several continents, straight down from 3000 km. Not the lake districts of the
  // boreal zone: there Blue Marble's lakes (land in the DEM) and its dark blue-green forests
  // defeat any colour test (Scandinavia, 60 N 15 E: 93 % with the same classifier).
  const std::vector<geo::CameraPose> poses = {
      {40, 15, 3000000, 0, -90, 0},   {15, 80, 3000000, 0, -90, 0},  {35, 135, 3000000, 0, -90, 0},
      {20, -80, 3000000, 0, -90, 0},  {-30, 25, 3000000, 0, -90, 0}, {-25, 135, 3000000, 0, -90, 0},
      {-15, -45, 3000000, 0, -90, 0}, {5, 5, 3000000, 0, -90, 0},    {25, 50, 3000000, 0, -90, 0},
  };
  // Blue Marble's sea is dark blue; land is green, brown, white (ice) or grey.
  // Blue Marble's sea is navy to black, blue well above green; its dark boreal forests and
  // wetlands are blue-green (blue only a little above green), so the ratio tells them apart.
  auto water = [](const uint8_t* c) {
    return (c[2] > c[0] + 8 && c[2] >= c[1]) || (c[0] + c[1] + c[2] < 45 && c[2] >= c[0]);
  };
  // ETOPO5's sea is below 0 m; coastal lowlands and deltas sit at 0 m exactly.
  const Agreement a = seaAgreement("etopo5", poses, -0.5, water);
  EXPECT_GT(a.ground, 9 * 160 * 120 * 9 / 10);
  EXPECT_GE(double(a.agree) / a.ground, 0.98) << a.agree << " of " << a.ground;
  EXPECT_TRUE(a.bestAtZero()) << "the imagery agrees better with the DEM shifted by a pixel or two:\n" << a.table();
}

TEST(ColorLayer, LandsatCoastlineAgreesWithTheOlindaDem) {
  render::EglContext ctx;
  const std::vector<geo::CameraPose> poses = {{-8.02, -34.88, 12000, 0, -90, 0}, {-8.06, -34.90, 8000, 0, -90, 0}};
  // Landsat 7 bands 3,2,1 (auto-stretched): the sea is turquoise, green and blue well above red;
  // the city is grey-violet, the vegetation dark green-brown.
  auto water = [](const uint8_t* c) { return (int(c[1]) + int(c[2])) / 2 > int(c[0]) + 30; };
  // The sea is 0 m in this DEM; a hit on its top face reads 0 plus float rounding (which differs
  // between drivers: NVIDIA gives +1e-4 where llvmpipe gives 0), so the cut is a quarter metre.
  const Agreement a = seaAgreement("olinda", poses, 0.25, water);
  EXPECT_GT(a.ground, 1000);
  EXPECT_GE(double(a.agree) / a.ground, 0.97) << a.agree << " of " << a.ground;  // 98.5 % measured
  // Registered to within the DEM's 90 m cell (a pixel is 49-73 m here): no shift of up to two
  // pixels agrees more than 1 % better. (Measured: two pixels north agrees 0.4 % better — the
  // 90 m DEM's coast cells are coarser than the 28.5 m imagery's beach and surf.)
  EXPECT_GE(double(a.shifted[2][2]), 0.99 * double(a.best())) << a.table();
}
