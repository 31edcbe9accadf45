// Hostile files where terracast reads (issue 11, defects 6-10 and 13): FIFOs, devices, symbolic
// link loops, manifests whose values lie, colour layers given as height stores, impossible
// extents, escape bytes. Each case must end in one line on stderr naming the file and the problem
// and exit 1, within seconds, having allocated no more than the file's size.
#include <gtest/gtest.h>

#include <cpl_conv.h>
#include <gdal.h>
#include <ogr_srs_api.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "clipmap/Manifest.h"
#include "geo/Error.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using tc::test::TempDir;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

struct Result {
  int rc = -1;
  std::string out, err;
  double seconds = 0;
};

/// The binary under test; $TC_HOSTILE_TERRACAST runs these cases against another build (an
/// unfixed one, to see them fail).
std::string binary() {
  const char* e = std::getenv("TC_HOSTILE_TERRACAST");
  return e ? e : TC_TERRACAST;
}

/// `terracast ARGS` in cwd under a 30 s timeout (a hang fails the test with rc 124 instead of
/// hanging it), after the shell text `limits` (e.g. "ulimit -v N").
Result terracast(const std::string& args, const std::string& cwd, const std::string& limits = "") {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string errFile = cwd + "/stderr.txt";
  const std::string cmd = "cd '" + cwd + "' && " + (limits.empty() ? "" : limits + " && ") +
                          "timeout -k 5 30 '" + binary() + "' " + args + " 2>'" + errFile + "'";
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = slurp(errFile);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// The house rule: exit 1, exactly one line on stderr holding every needle, no "internal error",
/// and no byte on it that a terminal would act on.
void expectOneLine(const Result& r, const std::vector<std::string>& needles) {
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << "no '" << n << "' in: " << r.err;
  for (size_t i = 0; i + 1 < r.err.size(); ++i)
    EXPECT_GE(static_cast<unsigned char>(r.err[i]), 0x20) << "control byte at " << i << " in: " << r.err;
}

/// A copy of the real-data Olinda store (UTM 25S, tiles of 32, 3 levels, colour layer `landsat`).
std::string copyOlinda(const TempDir& tmp) {
  const std::string dst = tmp / "x.tcs";
  fs::copy(tc::test::storeDir() + "/olinda.tcs", dst, fs::copy_options::recursive);
  return dst;
}

/// The manifest of `store` with the (first) match of `re` replaced.
void editManifest(const std::string& store, const std::string& re, const std::string& with) {
  const std::string p = store + "/manifest.txt";
  const std::string before = slurp(p);
  const std::string after = std::regex_replace(before, std::regex(re), with, std::regex_constants::format_first_only);
  ASSERT_NE(before, after) << re;
  spit(p, after);
}

/// A one-band float GeoTIFF in EPSG:4326 with the geotransform gt (heights 10 .. 10 + w + h).
void writeGeographicTiff(const std::string& path, int w, int h, const double gt[6]) {
  GDALAllRegister();
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), w, h, 1, GDT_Float32, nullptr);
  ASSERT_NE(ds, nullptr) << path;
  GDALSetGeoTransform(ds, const_cast<double*>(gt));
  OGRSpatialReferenceH srs = OSRNewSpatialReference(nullptr);
  OSRImportFromEPSG(srs, 4326);
  char* wkt = nullptr;
  OSRExportToWkt(srs, &wkt);
  GDALSetProjection(ds, wkt);
  CPLFree(wkt);
  OSRDestroySpatialReference(srs);
  std::vector<float> v(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) v[size_t(y) * size_t(w) + size_t(x)] = float(10 + x + y);
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
}

/// A small geographic store built by terracast from a GeoTIFF near 11 E, 57 N.
std::string buildGeographic(const TempDir& tmp) {
  const double gt[6] = {11.0, 0.01, 0, 57.5, 0, -0.01};
  writeGeographicTiff(tmp / "g.tif", 40, 30, gt);
  const Result r = terracast("build g.tif -o g.tcs --tile-size 16 --quiet", tmp.path());
  EXPECT_EQ(r.rc, 0) << r.err;
  return tmp / "g.tcs";
}

void mkfifo(const std::string& path) { ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0) << path; }
void symlink(const std::string& target, const std::string& link) {
  ASSERT_EQ(::symlink(target.c_str(), link.c_str()), 0) << link;
}

}  // namespace

// Defect 6: a FIFO where a file is read blocked open() for ever; /dev/zero was read until memory ran out.
TEST(HostileStores, FifosAndDevicesAreRefusedNotWaitedOn) {
  TempDir tmp;
  const std::string x = copyOlinda(tmp);
  fs::remove(x + "/manifest.txt");
  mkfifo(x + "/manifest.txt");
  Result r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/manifest.txt", "is a FIFO"});

  fs::remove(x + "/manifest.txt");
  symlink("/dev/zero", x + "/manifest.txt");
  r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/manifest.txt", "is a character device"});

  const std::string y = tmp / "y.tcs";
  fs::copy(tc::test::storeDir() + "/olinda.tcs", y, fs::copy_options::recursive);
  fs::remove(y + "/level_01.f32");
  mkfifo(y + "/level_01.f32");
  r = terracast("info y.tcs", tmp.path());
  expectOneLine(r, {"y.tcs/level_01.f32", "is a FIFO"});

  mkfifo(tmp / "dem.tif");
  r = terracast("build dem.tif -o out.tcs", tmp.path());
  expectOneLine(r, {"dem.tif", "is a FIFO"});
  EXPECT_FALSE(fs::exists(tmp / "out.tcs"));

  mkfifo(tmp / "f.csv");
  r = terracast("bench '" + tc::test::storeDir() + "/olinda.tcs' --flight f.csv", tmp.path());
  expectOneLine(r, {"f.csv", "is a FIFO"});

  mkfifo(tmp / "shot.json");
  r = terracast("render --from-json shot.json -o a.png", tmp.path());
  expectOneLine(r, {"shot.json", "is a FIFO"});
  EXPECT_FALSE(fs::exists(tmp / "a.png"));
}

TEST(HostileStores, FifoAsColourTableIsRefused) {  // defect 6: the CPT (opens an EGL context)
  TempDir tmp;
  mkfifo(tmp / "t.cpt");
  Result r = terracast("render '" + tc::test::storeDir() +
                              "/olinda.tcs' --goto -7.99,-34.85 --range 3000 --colormap t.cpt -o a.png --size 64x48",
                          tmp.path());
  expectOneLine(r, {"t.cpt", "is a FIFO"});
  EXPECT_FALSE(fs::exists(tmp / "a.png"));
  mkfifo(tmp / "c.ocio");  // and the OCIO config
  r = terracast("render '" + tc::test::storeDir() +
                    "/olinda.tcs' --goto -7.99,-34.85 --range 3000 --ocio-config c.ocio -o a.png --size 64x48",
                tmp.path());
  expectOneLine(r, {"c.ocio", "is a FIFO"});
  EXPECT_FALSE(fs::exists(tmp / "a.png"));
}

TEST(HostileStores, FifoAsViewerScriptIsRefused) {  // defect 6: read before any window opens
  TempDir tmp;
  mkfifo(tmp / "s.txt");
  const Result r = terracast("view '" + tc::test::storeDir() + "/olinda.tcs' --script s.txt", tmp.path());
  expectOneLine(r, {"s.txt", "is a FIFO"});
}

// Defect 6: a manifest longer than its grid's records can be is refused before it is read.
TEST(HostileStores, ManifestSizeIsBoundedByItsGrid) {
  TempDir tmp;
  const std::string x = copyOlinda(tmp);
  std::string m = slurp(x + "/manifest.txt");
  spit(x + "/manifest.txt", m + std::string(size_t(1) << 20, '#'));
  Result r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/manifest.txt", "more than the records of its grid take"});
  // Trailing records after `end` are not ignored either.
  spit(x + "/manifest.txt", m + "t 0 0 nan nan 00000000\n");
  r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/manifest.txt: line", "text after 'end'"});
  // Symbolic links are followed, loops are named.
  fs::remove(x + "/manifest.txt");
  symlink("manifest.txt", x + "/manifest.txt");
  r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/manifest.txt", "symbolic link loop"});
}

// Defect 7: every manifest value checked against the format and the others.
TEST(HostileStores, ManifestValuesAreValidated) {
  struct Case {
    const char* re;
    const char* with;
    const char* problem;
  };
  const Case cases[] = {
      {R"(height-range (\S+) (\S+))", "height-range $2 $1", "is above H_max"},        // swapped
      {R"(geotransform (\S+) (\S+))", "geotransform 1e308 $2", "bad georeference"},  // off the Earth
      {R"(geotransform (\S+) (\S+))", "geotransform $1 inf", "not a finite number"},
      {R"(geotransform (\S+) (\S+))", "geotransform $1 0", "bad georeference"},       // zero dx
      {R"(tile-size 32 32)", "tile-size 4294967328 32", "out of range"},              // wraps to 32
      {R"(levels 3)", "levels 4294967299", "out of range"},                           // wraps to 3
      {R"(size 111 111)", "size 111 4294967407", "out of range"},                     // wraps to 111
      {R"(\nt 0 0 (\S+) (\S+) )", "\nt 0 0 1e30 1e31 ", "not within the height range"},
      {R"(\nt 0 0 (\S+) (\S+) )", "\nt 0 0 $1 nan ", "both be nan"},
      {R"(\nt 0 0 (\S+) (\S+) (\S+))", "\nt 0 0 $1 $2 -0000001", "bad CRC"},        // strtoul took it
      {R"(level_00\.f32)", "../../x.f32", "is not level_00.f32"},
      {R"(crs utm 25 S)", "crs utm 25 S extra", "takes 3 fields"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.with);
    TempDir tmp;
    const std::string x = copyOlinda(tmp);
    editManifest(x, c.re, c.with);
    const Result r = terracast("info x.tcs", tmp.path());
    expectOneLine(r, {"x.tcs/manifest.txt: line ", c.problem});
  }
}

// Defect 7 (and 9 in the manifest): geographic extents beyond the poles or 360 degrees.
TEST(HostileStores, ManifestGeographicExtentsArePossible) {
  TempDir tmp;
  const std::string g = buildGeographic(tmp);
  const std::string good = slurp(g + "/manifest.txt");
  ASSERT_EQ(terracast("info g.tcs", tmp.path()).rc, 0);
  const std::pair<const char*, const char*> cases[] = {
      {"geotransform 11 0.01 200 -0.01", "latitudes"},  // latitude 200
      {"geotransform 11 9.5 57.5 -0.01", "more than 360"},
      {"geotransform 11 0.01 -89.9 -0.01", "latitudes"},  // south edge below -90
  };
  for (const auto& [line, problem] : cases) {
    SCOPED_TRACE(line);
    spit(g + "/manifest.txt", std::regex_replace(good, std::regex("geotransform [^\n]*"), line));
    const Result r = terracast("info g.tcs", tmp.path());
    expectOneLine(r, {"g.tcs/manifest.txt: line ", "impossible extent", problem});
  }
}

// Defect 7 / 10: a short manifest with a huge grid made `info` allocate its tile table (1.3 GB
// for 25 s; bad_alloc, "internal error", when larger) before reading a single tile record. Result
// under a 2 GiB address-space limit: the 3 GB table of the second case would not fit.
TEST(HostileStores, HugeGridInAShortManifestAllocatesNothing) {
  for (const std::pair<int64_t, int64_t>& size : {std::pair<int64_t, int64_t>{2147483647, 2147483647}, {512000, 512000}}) {
    const auto [w, h] = size;
    SCOPED_TRACE(w);
    TempDir tmp;
    const std::string x = copyOlinda(tmp);
    // The header and level record that grid implies (tiles of 32, cells of 0.1 mm so that it is on
    // the Earth), then one tile record: the other tile records are missing.
    const std::string p = x + "/manifest.txt";
    const std::string m = slurp(p);
    const tc::clipmap::LevelInfo li = tc::clipmap::levelInfoFor(w, h, 32, 32, 0);
    std::string head = m.substr(0, m.find("geotransform ")) + "geotransform 288776.25 0.0001 9120760.75 -0.0001\n" +
                       "size " + std::to_string(w) + " " + std::to_string(h) + "\ntile-size 32 32\nlevels " +
                       std::to_string(tc::clipmap::levelCountFor(w, h, 32, 32)) + "\n" +
                       m.substr(m.find("height-range"), m.find("\nlevel 0") - m.find("height-range") + 1) + "level 0 " +
                       std::to_string(li.width) + " " + std::to_string(li.height) + " " + std::to_string(li.tilesX) +
                       " " + std::to_string(li.tilesY) + " level_00.f32\nt 0 0 nan nan 00000000\n";
    spit(p, head);
    EXPECT_LT(head.size(), 400u);
#if defined(__SANITIZE_ADDRESS__)
    // AddressSanitizer reserves terabytes of shadow address space at start: no -v limit there (its
    // allocator still aborts on an absurd allocation, and the time limit below still holds).
    const Result r = terracast("info x.tcs", tmp.path(), "");
#else
    const Result r = terracast("info x.tcs", tmp.path(), "ulimit -v 2097152");
#endif
    expectOneLine(r, {"x.tcs/manifest.txt: line ", "tiles, but the manifest ends"});
    EXPECT_LT(r.seconds, 5.0);
  }
}

// The parser on its own: any bytes in, tc::Error or a manifest out; a manifest it wrote reads back.
TEST(HostileStores, ManifestParserTakesAnyBytes) {
  TempDir tmp;
  const std::string text = slurp(copyOlinda(tmp) + "/manifest.txt");
  const tc::clipmap::Manifest m = tc::clipmap::Manifest::parse("m", text);
  EXPECT_EQ(m.serialize(), text);
  EXPECT_GE(tc::clipmap::Manifest::sizeLimit("m", text.substr(0, tc::clipmap::kManifestHeadBytes)), text.size());
  // Every prefix is an error, but the whole text without its final newline (the same manifest:
  // "end" is its last line); every single-byte change to a few bytes is an error or a manifest.
  ASSERT_EQ(text.back(), '\n');
  EXPECT_EQ(tc::clipmap::Manifest::parse("m", text.substr(0, text.size() - 1)).serialize(), text);
  std::vector<size_t> prefixes;
  for (size_t n = 0; n + 1 < text.size(); n += 7) prefixes.push_back(n);
  prefixes.push_back(text.size() - 2);  // "en" of "end"
  for (const size_t n : prefixes) {
    try {
      (void)tc::clipmap::Manifest::parse("m", text.substr(0, n));
      ADD_FAILURE() << "a prefix of " << n << " bytes parsed";
    } catch (const tc::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("m: ", 0), 0u) << e.what();
    }
  }
  for (size_t i = 0; i < text.size(); i += 13)
    for (const char b : {'\0', '\x1b', '9', ' ', '\n', '-', 'e'}) {
      std::string t = text;
      t[i] = b;
      try {
        (void)tc::clipmap::Manifest::parse("m", t);
      } catch (const tc::Error&) {
      }
    }
}

// Defect 8: a colour layer opened where a height store is wanted rendered sky, exit 0.
TEST(HostileStores, ColourLayerIsNotAHeightStore) {
  TempDir tmp;
  copyOlinda(tmp);
  Result r = terracast("info x.tcs/color/landsat.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/color/landsat.tcs: is a colour layer",
                    "open the store it belongs to, x.tcs, and choose it with --layers landsat"});
  r = terracast("render x.tcs/color/landsat.tcs --goto -7.99,-34.85 --range 3000 -o a.png --size 64x48", tmp.path());
  expectOneLine(r, {"x.tcs/color/landsat.tcs: is a colour layer"});
  EXPECT_FALSE(fs::exists(tmp / "a.png"));
  r = terracast("bench x.tcs/color/landsat.tcs/ --flight '" + std::string(TC_SOURCE_DIR) + "/assets/flights/olinda_low.csv'",
                tmp.path());
  expectOneLine(r, {"landsat.tcs/: is a colour layer"});
  // The store itself still opens, with its layer.
  r = terracast("info x.tcs", tmp.path());
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("colour layer  landsat"), std::string::npos) << r.out;
}

// Defect 9: rasters whose extent cannot be on the Earth are refused by build, naming the file.
TEST(HostileStores, ImpossibleRasterExtentsDoNotBuild) {
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double gt[6];
    int w;
    const char* problem;
  };
  const Case cases[] = {
      {{10, 0.1, 0, 95, 0, -0.1}, 20, "latitudes"},     // latitude 95
      {{-180, 1, 0, 10, 0, -1}, 400, "more than 360"},  // 400 degrees of longitude
      {{10, inf, 0, 50, 0, -0.1}, 20, "north-up"},       // non-finite pixel size
      {{10, 1e308, 0, 50, 0, -0.1}, 20, "more than 360"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.problem);
    TempDir tmp;
    writeGeographicTiff(tmp / "bad.tif", c.w, 20, c.gt);
    const Result r = terracast("build bad.tif -o out.tcs", tmp.path());
    expectOneLine(r, {"bad.tif", c.problem});
    EXPECT_FALSE(fs::exists(tmp / "out.tcs"));
  }
  // A pixel-is-point whole-globe grid (ETOPO5: samples on the poles and the seam) still builds.
  TempDir tmp;
  const double etopo[6] = {-181.0, 2.0, 0, 91.0, 0, -2.0};
  writeGeographicTiff(tmp / "globe.tif", 181, 91, etopo);
  const Result r = terracast("build globe.tif -o globe.tcs --quiet", tmp.path());
  EXPECT_EQ(r.rc, 0) << r.err;
}

// Defect 10: symbolic link loops where a colour layer or a CPT is read were "internal error".
TEST(HostileStores, SymlinkLoopsAreNamed) {
  TempDir tmp;
  const std::string x = copyOlinda(tmp);
  symlink("loop.tcs", x + "/color/loop.tcs");
  Result r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/color/loop.tcs", "symbolic link loop"});
  fs::remove(x + "/color/loop.tcs");
  fs::remove_all(x + "/color");
  symlink("color", x + "/color");
  r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/color", "symbolic link loop"});
  symlink("loop.cpt", tmp / "loop.cpt");
  r = terracast("render '" + tc::test::storeDir() +
                    "/olinda.tcs' --goto -7.99,-34.85 --range 3000 --colormap loop.cpt -o a.png --size 64x48",
                tmp.path());
  expectOneLine(r, {"loop.cpt", "symbolic link loop"});
  EXPECT_FALSE(fs::exists(tmp / "a.png"));
}

// Defect 13: escape and control bytes from a bad file never reach the terminal raw.
TEST(HostileStores, EscapeBytesFromFilesArePrintedEscaped) {
  TempDir tmp;
  const std::string x = copyOlinda(tmp);
  editManifest(x, "tile-size 32 32", "tile-size \x1b]0;pwned\x07 32");
  Result r = terracast("info x.tcs", tmp.path());
  expectOneLine(r, {"x.tcs/manifest.txt: line ", "\\x1b]0;pwned\\x07"});
  // Free text (the CRS name) is read as it is but printed escaped.
  TempDir tmp2;
  const std::string y = copyOlinda(tmp2);
  editManifest(y, "crs-name [^\n]*", "crs-name evil\x1b[2J\xc2\x9b name \xe2\x82\xac");
  r = terracast("info x.tcs", tmp2.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos);
  EXPECT_NE(r.out.find("evil\\x1b[2J\\xc2\\x9b name \xe2\x82\xac"), std::string::npos) << r.out;  // the euro sign stays
  EXPECT_EQ(tc::printable(tc::printable("a\nb\xff")), "a\\x0ab\\xff");
}
