// Compressed tiles (issue 13, clipmap/Codec.h): a store built with --codec zstd holds tiles that
// decode bit-identical to the raw store's, from the real ETOPO5 and SRTM3 rasters; it is smaller
// than the raw store; a corrupt or truncated encoded tile is a checksum failure or an open
// error naming the file, never wrong heights.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "clipmap/Codec.h"
#include "clipmap/Manifest.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "layers/GdalSource.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;

namespace tc {
namespace {

clipmap::Store build(const std::string& src, const std::string& dir, clipmap::Codec codec,
                     clipmap::BuildStats* st = nullptr, double maxError = 0,
                     int zstdLevel = clipmap::kDefaultZstdLevel) {
  clipmap::BuildOptions bo;
  bo.tileSize = 256;
  bo.codec = codec;
  bo.maxError = maxError;
  bo.zstdLevel = zstdLevel;
  const clipmap::BuildStats s = clipmap::buildStore(*layers::openGdalSource(src), dir, bo);
  if (st) *st = s;
  return clipmap::Store::open(dir);
}

TEST(Codec, ZstdTilesDecodeBitIdenticalToRawAndAreSmaller) {
  test::TempDir tmp;
  for (const char* name : {"etopo5.tif", "N57E011.hgt"})
    for (int level : {1, clipmap::kDefaultZstdLevel, 19}) {  // zstd's fastest, the default, its smallest
      static uint64_t bytesAtLevel1 = 0;
      SCOPED_TRACE(std::string(name) + " at zstd level " + std::to_string(level));
      const std::string src = test::dataDir() + "/" + name;
      clipmap::BuildStats sr, sz;
      const clipmap::Store raw = build(src, tmp / "raw.tcs", clipmap::Codec::Raw, &sr);
      const clipmap::Store z = build(src, tmp / "zstd.tcs", clipmap::Codec::Zstd, &sz, 0, level);
      ASSERT_EQ(z.manifest().codec, clipmap::Codec::Zstd);
      const clipmap::Manifest& m = raw.manifest();
      std::vector<float> a(m.tileBytes() / 4), b(m.tileBytes() / 4);
      int tiles = 0;
      for (int l = 0; l < m.levelCount(); ++l)
        for (int ty = 0; ty < m.levels[size_t(l)].tilesY; ++ty)
          for (int tx = 0; tx < m.levels[size_t(l)].tilesX; ++tx) {
            ASSERT_EQ(raw.readTile(l, tx, ty, a.data()), clipmap::TileStatus::Ok);
            ASSERT_EQ(z.readTile(l, tx, ty, b.data()), clipmap::TileStatus::Ok);
            ASSERT_EQ(0, std::memcmp(a.data(), b.data(), m.tileBytes())) << l << " " << tx << " " << ty;  // NaNs too
            EXPECT_EQ(m.tile(l, tx, ty).crc, z.manifest().tile(l, tx, ty).crc);
            ++tiles;
          }
      EXPECT_GT(tiles, 4);
      std::printf("%s: %d tiles, raw %.2f MiB, zstd level %d %.2f MiB (%.2fx), source %.2f MiB\n", name, tiles,
                  double(sr.bytes) / 1048576, level, double(sz.bytes) / 1048576, double(sr.bytes) / double(sz.bytes),
                  double(fs::file_size(src)) / 1048576);
      EXPECT_EQ(sz.bytes, z.bytesOnDisk());
      EXPECT_LT(double(sz.bytes), 0.5 * double(sr.bytes));
      EXPECT_LT(double(sz.bytes), 1.5 * double(fs::file_size(src))) << "the issue's target: at most 1.5x the source";
      if (level == 1) bytesAtLevel1 = sz.bytes;
      if (level == 19) {
        EXPECT_LT(sz.bytes, bytesAtLevel1) << "a higher level is smaller";
      }
      fs::remove_all(tmp / "raw.tcs");
      fs::remove_all(tmp / "zstd.tcs");
    }
}

TEST(Codec, TheZstdLevelOnTheCommandLine) {
  test::TempDir tmp;
  const std::string src = "'" + test::dataDir() + "/N57E011.hgt'";
  test::CmdResult r = test::runTerracast("build " + src + " --codec zstd:19 -o a.tcs --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(clipmap::Store::open(tmp / "a.tcs").manifest().codec, clipmap::Codec::Zstd);
  for (const char* bad : {"zstd:0", "zstd:20", "zstd:2.5", "zstd:", "zstd:x"}) {
    r = test::runTerracast("build " + src + " --codec " + bad + " -o b.tcs --quiet", tmp.path());
    EXPECT_EQ(r.rc, 1) << bad;
    EXPECT_NE(r.err.find("LEVEL is zstd's compression level, 1..19 (default 5)"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp / "b.tcs")) << bad;
  }
  r = test::runTerracast("build " + src + " --codec raw:3 -o b.tcs --quiet", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("raw takes no parameter"), std::string::npos) << r.err;
}

TEST(Codec, ACorruptOrTruncatedEncodedTileIsCaught) {
  test::TempDir tmp;
  const clipmap::Store z = build(test::dataDir() + "/N57E011.hgt", tmp / "z.tcs", clipmap::Codec::Zstd);
  const clipmap::TileInfo t = z.manifest().tile(0, 1, 1);
  const std::string level = tmp / "z.tcs/level_00.f32";
  {  // one byte in the middle of tile (1, 1) changed
    std::fstream f(level, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(std::streamoff(t.offset + t.length / 2));
    char c = 0;
    f.read(&c, 1);
    c = char(c ^ 0x5a);
    f.seekp(std::streamoff(t.offset + t.length / 2));
    f.write(&c, 1);
  }
  std::vector<float> buf(z.manifest().tileBytes() / 4);
  EXPECT_EQ(z.readTile(0, 1, 1, buf.data()), clipmap::TileStatus::ChecksumMismatch);
  EXPECT_EQ(z.readTile(0, 0, 0, buf.data()), clipmap::TileStatus::Ok) << "the other tiles are untouched";
  // Cut short: the store does not open, and says which file.
  fs::resize_file(level, fs::file_size(level) - 1);
  try {
    (void)clipmap::Store::open(tmp / "z.tcs");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("level_00.f32: truncated or wrong size"), std::string::npos) << e.what();
  }
  // The decoder refuses what is not exactly one tile.
  std::vector<char> scratch;
  const std::vector<float> ones(64, 1.0f);
  const std::vector<char> enc = clipmap::encodeTile(clipmap::Codec::Zstd, ones.data(), 256);
  std::vector<float> out(64);
  EXPECT_TRUE(clipmap::decodeTile(clipmap::Codec::Zstd, enc.data(), enc.size(), out.data(), 256, scratch));
  EXPECT_EQ(out, ones);
  EXPECT_FALSE(clipmap::decodeTile(clipmap::Codec::Zstd, enc.data(), enc.size(), out.data(), 128, scratch));
  // Both layouts decode: a smooth real-valued ramp (byte planes win) and a few noisy values
  // repeated in runs (the texels as they are win).
  std::vector<float> ramp(4096), runs(4096);
  uint32_t h = 12345;
  float v = 0;
  for (size_t i = 0; i < ramp.size(); ++i) {
    ramp[i] = 100.0f + 0.37f * float(i % 64) + 0.11f * float(i / 64);
    if (i % 16 == 0) {
      h = h * 1664525u + 1013904223u;
      v = float(h) / 4096.0f;
    }
    runs[i] = v;
  }
  std::vector<char> layouts;
  for (const std::vector<float>* texels : {&ramp, &runs}) {
    const std::vector<char> e = clipmap::encodeTile(clipmap::Codec::Zstd, texels->data(), texels->size() * 4);
    layouts.push_back(e[0]);
    std::vector<float> back(texels->size());
    ASSERT_TRUE(
        clipmap::decodeTile(clipmap::Codec::Zstd, e.data(), e.size(), back.data(), texels->size() * 4, scratch));
    EXPECT_EQ(back, *texels);
  }
  EXPECT_NE(layouts[0], layouts[1]) << "the two tiles take the two layouts";
  std::vector<char> badLayout = enc;
  badLayout[0] = 7;
  EXPECT_FALSE(clipmap::decodeTile(clipmap::Codec::Zstd, badLayout.data(), badLayout.size(), out.data(), 256, scratch));
  EXPECT_FALSE(clipmap::decodeTile(clipmap::Codec::Zstd, enc.data(), enc.size() - 1, out.data(), 256, scratch));
}

TEST(Codec, TheManifestRecordsAreChecked) {
  test::TempDir tmp;
  (void)build(test::dataDir() + "/N57E011.hgt", tmp / "z.tcs", clipmap::Codec::Zstd);
  std::ifstream in(tmp / "z.tcs/manifest.txt");
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  ASSERT_NE(text.find("\ncodec zstd\n"), std::string::npos);
  auto error = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    try {
      clipmap::Manifest::parse("m.txt", t);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("codec zstd", "codec lzma").find("unknown codec 'lzma' (raw, zstd or lerc MAXERR)"),
            std::string::npos);
  EXPECT_NE(error("codec zstd", "codec lerc").find("m.txt: line"), std::string::npos) << "lerc without its max error";
  EXPECT_NE(error("codec zstd", "codec lerc -1").find("lerc max error '-1'"), std::string::npos);
  // A length beyond what any tile can encode to.
  const size_t t0 = text.find("\nt 0 0 ");
  const size_t eol = text.find('\n', t0 + 1);
  const std::string rec = text.substr(t0 + 1, eol - t0 - 1);
  const std::string bad = rec.substr(0, rec.rfind(' ')) + " 999999999";
  EXPECT_NE(error(rec, bad).find("tile length '999999999' is out of range"), std::string::npos) << error(rec, bad);
  EXPECT_NE(error(rec, rec.substr(0, rec.rfind(' '))).find("m.txt: line"), std::string::npos) << "a field missing";
}

TEST(Codec, LercLosslessDecodesBitIdenticalWithItsNodata) {
  // Real-valued heights (the Marble SRTM3 mosaic, resampled floats) and the SRTM tile's integers,
  // with MAXERR 0: every tile (nodata padding at the ragged edges included) is the raw one.
  test::TempDir tmp;
  const std::string marble = test::dataDir() + "/marble_srtm3.tif";
  for (const std::string& src : {test::dataDir() + "/N57E011.hgt", marble}) {
    SCOPED_TRACE(src);
    std::string in = src;
    if (src == marble) {  // a 700 x 500 window: two ragged tile columns and rows
      in = tmp / "marble_crop.tif";
      ASSERT_EQ(std::system(("gdal_translate -q -srcwin 4000 1500 700 500 '" + src + "' '" + in + "'").c_str()), 0);
    }
    clipmap::BuildStats sr, sl;
    const clipmap::Store raw = build(in, tmp / "raw.tcs", clipmap::Codec::Raw, &sr);
    const clipmap::Store lerc = build(in, tmp / "lerc.tcs", clipmap::Codec::Lerc, &sl, 0.0);
    ASSERT_EQ(lerc.manifest().codec, clipmap::Codec::Lerc);
    const clipmap::Manifest& m = raw.manifest();
    std::vector<float> a(m.tileBytes() / 4), b(m.tileBytes() / 4);
    size_t nodata = 0;
    for (int l = 0; l < m.levelCount(); ++l)
      for (int ty = 0; ty < m.levels[size_t(l)].tilesY; ++ty)
        for (int tx = 0; tx < m.levels[size_t(l)].tilesX; ++tx) {
          ASSERT_EQ(raw.readTile(l, tx, ty, a.data()), clipmap::TileStatus::Ok);
          ASSERT_EQ(lerc.readTile(l, tx, ty, b.data()), clipmap::TileStatus::Ok);
          ASSERT_EQ(0, std::memcmp(a.data(), b.data(), m.tileBytes())) << l << " " << tx << " " << ty;
          for (float v : b) nodata += std::isnan(v);
        }
    EXPECT_GT(nodata, 0u);
    EXPECT_EQ(sl.maxErrorM, 0.0);
    EXPECT_LT(sl.bytes, sr.bytes / 2);
    fs::remove_all(tmp / "raw.tcs");
    fs::remove_all(tmp / "lerc.tcs");
  }
}

TEST(Codec, LercLossyStaysWithinItsErrorAndEveryLevelBoundsTheOnesBelow) {
  // The Marble mosaic's real-valued heights at MAXERR 0.1 m: level 0 within 0.1 m of the raw
  // store (plus half a float ulp), every coarser sample at least the max of its four decoded
  // children (the max-pyramid walk stays conservative: no ray passes through a peak) and at most
  // 2 x 0.1 m above it, each tile's recorded range its decoded range.
  test::TempDir tmp;
  const std::string in = tmp / "marble_crop.tif";
  ASSERT_EQ(std::system(
                ("gdal_translate -q -srcwin 4000 1500 700 500 '" + test::dataDir() + "/marble_srtm3.tif' '" + in + "'")
                    .c_str()),
            0);
  const double e = 0.1;
  clipmap::BuildStats sr, sl;
  const clipmap::Store raw = build(in, tmp / "raw.tcs", clipmap::Codec::Raw, &sr);
  const clipmap::Store lerc = build(in, tmp / "lerc.tcs", clipmap::Codec::Lerc, &sl, e);
  EXPECT_EQ(lerc.manifest().codecMaxError, e);
  const clipmap::Manifest& m = lerc.manifest();
  auto level = [&](const clipmap::Store& s, int l) {  // a whole level, row-major
    const clipmap::LevelInfo& li = m.levels[size_t(l)];
    std::vector<float> all(size_t(li.width) * size_t(li.height)), t(m.tileBytes() / 4);
    for (int ty = 0; ty < li.tilesY; ++ty)
      for (int tx = 0; tx < li.tilesX; ++tx) {
        EXPECT_EQ(s.readTile(l, tx, ty, t.data()), clipmap::TileStatus::Ok);
        float mn = INFINITY, mx = -INFINITY;
        for (int r = 0; r < m.tileH && ty * m.tileH + r < li.height; ++r)
          for (int c = 0; c < m.tileW && tx * m.tileW + c < li.width; ++c) {
            const float v = t[size_t(r) * m.tileW + c];
            all[size_t(ty * m.tileH + r) * size_t(li.width) + size_t(tx * m.tileW + c)] = v;
            if (!std::isnan(v)) mn = std::min(mn, v), mx = std::max(mx, v);
          }
        if (&s == &lerc) {
          EXPECT_EQ(m.tile(l, tx, ty).minM, mn);
          EXPECT_EQ(m.tile(l, tx, ty).maxM, mx);
        }
      }
    return all;
  };
  const std::vector<float> r0 = level(raw, 0), l0 = level(lerc, 0);
  double worst = 0;
  for (size_t i = 0; i < r0.size(); ++i) {
    ASSERT_EQ(std::isnan(r0[i]), std::isnan(l0[i]));
    if (!std::isnan(r0[i])) worst = std::max(worst, std::abs(double(l0[i]) - double(r0[i])));
  }
  EXPECT_LE(worst, e + 1e-3);
  EXPECT_GT(worst, 0.5 * e) << "lossy: it used the error it was given";
  EXPECT_EQ(worst, sl.maxErrorM);
  std::vector<float> child = l0;
  for (int l = 1; l < m.levelCount(); ++l) {
    const std::vector<float> parent = level(lerc, l);
    const clipmap::LevelInfo &ci = m.levels[size_t(l - 1)], &pi = m.levels[size_t(l)];
    size_t checked = 0;
    for (int64_t y = 0; y < pi.height; ++y)
      for (int64_t x = 0; x < pi.width; ++x) {
        float mx = NAN;
        for (int64_t dy = 0; dy < 2; ++dy)
          for (int64_t dx = 0; dx < 2; ++dx)
            if (2 * x + dx < ci.width && 2 * y + dy < ci.height)
              mx = std::fmax(mx, child[size_t(2 * y + dy) * size_t(ci.width) + size_t(2 * x + dx)]);
        const float p = parent[size_t(y) * size_t(pi.width) + size_t(x)];
        ASSERT_EQ(std::isnan(mx), std::isnan(p));
        if (std::isnan(p)) continue;
        ASSERT_GE(p, mx) << "level " << l << " at " << x << "," << y;
        ASSERT_LE(p, mx + 2 * e + 1e-3) << "level " << l << " at " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 0u);
    child = parent;
  }
  std::printf("Marble crop: raw %.2f MiB, lerc 0.1 m %.2f MiB (%.2fx), worst level-0 error %.4f m\n",
              double(sr.bytes) / 1048576, double(sl.bytes) / 1048576, double(sr.bytes) / double(sl.bytes), worst);
  // A corrupt lerc tile is a checksum failure, never wrong heights.
  std::vector<char> scratch;
  std::vector<float> out(m.tileBytes() / 4);
  const std::vector<char> enc = clipmap::encodeTile(clipmap::Codec::Lerc, l0.data(), 64 * 64 * 4, 64, 64, e);
  EXPECT_TRUE(clipmap::decodeTile(clipmap::Codec::Lerc, enc.data(), enc.size(), out.data(), 64 * 64 * 4, scratch));
  EXPECT_FALSE(clipmap::decodeTile(clipmap::Codec::Lerc, enc.data(), enc.size() - 1, out.data(), 64 * 64 * 4, scratch));
  EXPECT_FALSE(clipmap::decodeTile(clipmap::Codec::Lerc, enc.data(), enc.size(), out.data(), 32 * 64 * 4, scratch));
  std::vector<char> junk(enc.size(), 'x');
  EXPECT_FALSE(clipmap::decodeTile(clipmap::Codec::Lerc, junk.data(), junk.size(), out.data(), 64 * 64 * 4, scratch));
}

}  // namespace
}  // namespace tc
