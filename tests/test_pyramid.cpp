// The max pyramid and the on-disk store (§3.2): max property, odd sizes, nodata, exact small
// grids, round trip, damage detection, atomic builds.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "clipmap/Crc32.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

/// Brute-force max over the level-0 block a level-l texel covers; NaN if all nodata.
float bruteMax(const std::vector<float>& g, int64_t w, int64_t h, int l, int64_t x, int64_t y) {
  float m = kNan;
  const int64_t s = int64_t(1) << l;
  for (int64_t r = y * s; r < std::min(h, (y + 1) * s); ++r)
    for (int64_t c = x * s; c < std::min(w, (x + 1) * s); ++c) m = std::fmax(m, g[size_t(r * w + c)]);
  return m;
}

/// Every texel of every level of the store, checked against brute force, plus padding = NaN.
void expectPyramidMatches(const clipmap::Store& st, const std::vector<float>& g, int64_t w, int64_t h) {
  const clipmap::Manifest& m = st.manifest();
  std::vector<float> tile(size_t(m.tileW) * size_t(m.tileH));
  for (int l = 0; l < m.levelCount(); ++l) {
    const clipmap::LevelInfo& li = m.levels[size_t(l)];
    for (int ty = 0; ty < li.tilesY; ++ty)
      for (int tx = 0; tx < li.tilesX; ++tx) {
        ASSERT_EQ(st.readTile(l, tx, ty, tile.data()), clipmap::TileStatus::Ok);
        float mn = INFINITY, mx = -INFINITY;
        for (int r = 0; r < m.tileH; ++r)
          for (int c = 0; c < m.tileW; ++c) {
            const int64_t x = int64_t(tx) * m.tileW + c, y = int64_t(ty) * m.tileH + r;
            const float v = tile[size_t(r * m.tileW + c)];
            if (x >= li.width || y >= li.height) {
              ASSERT_TRUE(std::isnan(v)) << "padding at level " << l;
              continue;
            }
            const float want = bruteMax(g, w, h, l, x, y);
            if (std::isnan(want))
              ASSERT_TRUE(std::isnan(v)) << "level " << l << " x " << x << " y " << y;
            else
              ASSERT_EQ(v, want) << "level " << l << " x " << x << " y " << y;
            if (!std::isnan(v)) {
              mn = std::min(mn, v);
              mx = std::max(mx, v);
            }
          }
        const clipmap::TileInfo& ti = m.tile(l, tx, ty);
        if (mn <= mx) {
          EXPECT_EQ(ti.minM, mn);
          EXPECT_EQ(ti.maxM, mx);
        } else {
          EXPECT_TRUE(std::isnan(ti.minM) && std::isnan(ti.maxM));
        }
      }
  }
}

std::vector<float> randomGrid(int64_t w, int64_t h, unsigned seed, double nodataFraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-500.f, 4000.f);
  std::uniform_real_distribution<double> p(0, 1);
  std::vector<float> g(size_t(w * h));
  for (auto& v : g) v = p(rng) < nodataFraction ? kNan : u(rng);
  return g;
}

/// XORs one byte of a file with `mask`: a damaged tile.
void flipBits(const std::string& path, std::streamoff off, int mask) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(off);
  char c = 0;
  f.read(&c, 1);
  c = char(c ^ mask);
  f.seekp(off);
  f.write(&c, 1);
}

}  // namespace

TEST(Pyramid, LevelCountAndSizes) {
  EXPECT_EQ(clipmap::levelCountFor(512, 512, 512, 512), 1);
  EXPECT_EQ(clipmap::levelCountFor(513, 512, 512, 512), 2);
  EXPECT_EQ(clipmap::levelCountFor(4320, 2161, 512, 512), 5);     // ETOPO5
  EXPECT_EQ(clipmap::levelCountFor(83600, 105200, 512, 512), 9);  // the paper's City 2: L = 9
  EXPECT_EQ(clipmap::levelCountFor(86400, 43200, 512, 512), 9);   // Blue Marble: L = 9
  EXPECT_EQ(clipmap::levelCountFor(21600, 10800, 512, 512), 7);   // ETOPO1: L = 7
  const clipmap::LevelInfo li = clipmap::levelInfoFor(4320, 2161, 512, 512, 1);
  EXPECT_EQ(li.width, 2160);
  EXPECT_EQ(li.height, 1081);
  EXPECT_EQ(li.tilesX, 5);
  EXPECT_EQ(li.tilesY, 3);
}

TEST(Pyramid, ReduceMaxExactSmallGrid) {
  // 3x3 -> 2x2 with an odd edge and a nodata that must not win.
  const std::vector<float> child = {1,    5,    2,  //
                                    3,    kNan, 9,  //
                                    kNan, kNan, -4};
  std::vector<float> parent(4);
  clipmap::reduceMax2x2(child.data(), 3, 3, parent.data());
  EXPECT_EQ(parent[0], 5);
  EXPECT_EQ(parent[1], 9);
  EXPECT_TRUE(std::isnan(parent[2]));
  EXPECT_EQ(parent[3], -4);
}

TEST(Pyramid, MaxPropertyOnRandomGridsOfAwkwardSizes) {
  // Sizes that are neither multiples of the tile size nor powers of two.
  const std::pair<int64_t, int64_t> sizes[] = {{37, 23}, {100, 129}, {257, 31}, {16, 16}, {1, 70}};
  unsigned seed = 1;
  for (auto [w, h] : sizes) {
    test::TempDir tmp;
    const auto g = randomGrid(w, h, seed++, 0.1);
    test::MemorySource src(w, h, g);
    clipmap::BuildOptions bo;
    bo.tileSize = 16;
    const clipmap::BuildStats st = clipmap::buildStore(src, tmp / "s.tcs", bo);
    const clipmap::Store store = clipmap::Store::open(tmp / "s.tcs");
    EXPECT_EQ(st.levels, clipmap::levelCountFor(w, h, 16, 16));
    expectPyramidMatches(store, g, w, h);
    float hmin = INFINITY, hmax = -INFINITY;
    for (float v : g)
      if (!std::isnan(v)) hmin = std::min(hmin, v), hmax = std::max(hmax, v);
    EXPECT_EQ(store.manifest().hMinM, hmin);
    EXPECT_EQ(store.manifest().hMaxM, hmax);
    // The source was read once, in bands of tile rows: out of core.
    EXPECT_EQ(src.reads, int((h + 15) / 16));
  }
}

TEST(Pyramid, ManifestRoundTripPreservesEverything) {
  test::TempDir tmp;
  const auto g = randomGrid(70, 45, 7, 0.05);
  test::MemorySource src(70, 45, g, 2.5);
  clipmap::BuildOptions bo;
  bo.tileSize = 32;
  clipmap::buildStore(src, tmp / "s.tcs", bo);
  const clipmap::Store a = clipmap::Store::open(tmp / "s.tcs");
  const clipmap::Manifest b = clipmap::Manifest::parse("x", a.manifest().serialize());
  EXPECT_EQ(b.serialize(), a.manifest().serialize());
  EXPECT_EQ(b.crs.zone, 32);
  EXPECT_EQ(b.transform.dx, 2.5);
  EXPECT_EQ(b.width, 70);
  EXPECT_EQ(b.levelCount(), 3);  // 70 -> 35 -> 18 texels across
  EXPECT_EQ(b.tiles[0].size(), 6u);
}

TEST(Pyramid, FlippedByteInATileIsDetected) {
  test::TempDir tmp;
  const auto g = randomGrid(40, 40, 3, 0.0);
  test::MemorySource src(40, 40, g);
  clipmap::BuildOptions bo;
  bo.tileSize = 16;
  clipmap::buildStore(src, tmp / "s.tcs", bo);
  flipBits(tmp / "s.tcs/level_00.f32", 4 * 16 * 16 * 4 + 100, 0x10);  // tile index 4 = (1, 1) of 3 x 3
  const clipmap::Store st = clipmap::Store::open(tmp / "s.tcs");
  std::vector<float> tile(16 * 16);
  EXPECT_EQ(st.readTile(0, 0, 1, tile.data()), clipmap::TileStatus::Ok);
  EXPECT_EQ(st.readTile(0, 1, 1, tile.data()), clipmap::TileStatus::ChecksumMismatch);
}

TEST(Pyramid, PointQueriesReadWhatTheLevelsHold) {
  // cellHeight keeps the last few tiles it read: queries hopping over more tiles than it keeps,
  // on every level, in an order that revisits some, give what the whole levels hold; a damaged
  // tile's cells read NaN (every time, not only the first), the cells around it their values.
  test::TempDir tmp;
  const auto g = randomGrid(200, 180, 11, 0.05);
  test::MemorySource src(200, 180, g);
  clipmap::BuildOptions bo;
  bo.tileSize = 16;  // 13 x 12 tiles at level 0
  clipmap::buildStore(src, tmp / "s.tcs", bo);
  flipBits(tmp / "s.tcs/level_00.f32", (2 * 13 + 3) * 16 * 16 * 4 + 17, 0x40);  // tile (3, 2)
  const clipmap::Store st = clipmap::Store::open(tmp / "s.tcs");
  const clipmap::Manifest& m = st.manifest();
  std::mt19937 rng(5);
  int damaged = 0, compared = 0;
  for (int l = 0; l < m.levelCount(); ++l) {
    const clipmap::LevelInfo& li = m.levels[size_t(l)];
    std::vector<float> level(size_t(li.width * li.height), kNan);
    if (l > 0) level = st.readLevel(l);
    for (int64_t r = 0; l == 0 && r < li.height; ++r)
      for (int64_t c = 0; c < li.width; ++c) level[size_t(r * li.width + c)] = bruteMax(g, 200, 180, 0, c, r);
    std::uniform_int_distribution<int64_t> col(0, li.width - 1), row(0, li.height - 1);
    for (int i = 0; i < 3000; ++i) {
      const int64_t c = col(rng), r = row(rng);
      const float got = st.cellHeight(l, c, r), want = level[size_t(r * li.width + c)];
      if (l == 0 && c / 16 == 3 && r / 16 == 2) {
        EXPECT_TRUE(std::isnan(got)) << c << ", " << r << " is in the damaged tile";
        ++damaged;
      } else if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(got)) << "level " << l << " " << c << ", " << r;
      } else {
        ASSERT_EQ(got, want) << "level " << l << " " << c << ", " << r;
        ++compared;
      }
    }
  }
  EXPECT_GT(damaged, 5);
  EXPECT_GT(compared, 8000);
  EXPECT_TRUE(std::isnan(st.cellHeight(0, 200, 0)));
  EXPECT_TRUE(std::isnan(st.cellHeight(m.levelCount(), 0, 0)));
  // The georeference is the manifest's.
  EXPECT_EQ(st.georef().width(), 200);
  EXPECT_EQ(st.georef().transform().dx, m.transform.dx);
}

TEST(Pyramid, TruncatedLevelFileMakesTheStoreInvalid) {
  test::TempDir tmp;
  test::MemorySource src(40, 40, randomGrid(40, 40, 4, 0));
  clipmap::BuildOptions bo;
  bo.tileSize = 16;
  clipmap::buildStore(src, tmp / "s.tcs", bo);
  std::filesystem::resize_file(tmp / "s.tcs/level_00.f32", 1000);
  EXPECT_THROW(clipmap::Store::open(tmp / "s.tcs"), Error);
}

TEST(Pyramid, AllNodataIsAnErrorAndLeavesNothing) {
  test::TempDir tmp;
  test::MemorySource src(20, 20, std::vector<float>(400, kNan));
  clipmap::BuildOptions bo;
  bo.tileSize = 16;
  try {
    clipmap::buildStore(src, tmp / "s.tcs", bo);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no valid samples"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

TEST(Pyramid, CancelledBuildLeavesNothingThatOpens) {
  test::TempDir tmp;
  test::MemorySource src(64, 64, randomGrid(64, 64, 5, 0));
  std::atomic<bool> cancel{false};
  clipmap::BuildOptions bo;
  bo.tileSize = 16;
  bo.cancel = &cancel;
  bo.progress = [&](int64_t done, int64_t) {
    if (done >= 32) cancel = true;
  };
  EXPECT_THROW(clipmap::buildStore(src, tmp / "s.tcs", bo), Error);
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
  EXPECT_THROW(clipmap::Store::open(tmp / "s.tcs"), Error);
}

TEST(Pyramid, ExistingStoreIsKeptUnlessForced) {
  test::TempDir tmp;
  test::MemorySource a(20, 20, std::vector<float>(400, 1.f));
  test::MemorySource b(20, 20, std::vector<float>(400, 2.f));
  clipmap::BuildOptions bo;
  bo.tileSize = 16;
  clipmap::buildStore(a, tmp / "s.tcs", bo);
  EXPECT_THROW(clipmap::buildStore(b, tmp / "s.tcs", bo), Error);
  EXPECT_EQ(clipmap::Store::open(tmp / "s.tcs").manifest().hMaxM, 1.0);
  bo.force = true;
  clipmap::buildStore(b, tmp / "s.tcs", bo);
  EXPECT_EQ(clipmap::Store::open(tmp / "s.tcs").manifest().hMaxM, 2.0);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(tmp.path()), {}), 1);
}

TEST(Pyramid, Crc32KnownValue) {
  // The standard check value of CRC-32/ISO-HDLC.
  EXPECT_EQ(clipmap::crc32("123456789", 9), 0xCBF43926u);
}
