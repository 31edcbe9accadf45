// Bad input through the real binary: one line on stderr naming the file and the problem, a
// non-zero exit, and nothing left behind that opens as a store.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "clipmap/Store.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;

namespace {

using tc::test::CmdResult;
CmdResult run(const std::string& args, const std::string& cwd, const std::string& binary = TC_TERRACAST) {
  return tc::test::runTerracast(args, cwd, binary);
}

int lines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

void sh(const std::string& cmd) { ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd; }

/// Expects a failed build of `src`: exit 1, one stderr line containing `file` and `problem`,
/// and no store (or partial directory) at the destination.
void expectBuildFails(const tc::test::TempDir& tmp, const std::string& src, const std::string& file,
                      const std::string& problem, const std::string& extra = "") {
  SCOPED_TRACE(src + " " + extra);
  const CmdResult r = run("build '" + src + "' -o out.tcs " + extra, tmp.path());
  EXPECT_EQ(r.rc, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(problem), std::string::npos) << r.err;
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find("out.tcs"), std::string::npos) << e.path();
}

}  // namespace

TEST(Cli, ColourLayersBuildTheirOwnPyramidOrFailWithOneLine) {
  tc::test::TempDir tmp;
  const std::string d = tc::test::dataDir();
  const std::string etopo = d + "/etopo5.tif", bm = d + "/earth-blue-marble.jpg", l7 = d + "/L7_ETMs.tif";
  // Bad colour input leaves nothing at the destination, heights included.
  expectBuildFails(tmp, etopo, "earth-blue-marble.jpg", "is not georeferenced; place it with --color-extent",
                   "--color '" + bm + "'");
  expectBuildFails(tmp, d + "/olinda_dem_utm25s.tif", "L7_ETMs.tif", "has no band 9",
                   "--color '" + l7 + "' --color-bands 9,2,1");
  expectBuildFails(tmp, etopo, "--color-extent", "is not WEST,SOUTH,EAST,NORTH",
                   "--color '" + bm + "' --color-extent -180,-90,180");
  expectBuildFails(tmp, etopo, "--color-stretch", "is not LO/HI", "--color '" + bm + "' --color-stretch loud");
  // A layer added to an existing store, listed by info.
  CmdResult r = run("build '" + d + "/olinda_dem_utm25s.tif' -o ol.tcs --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  r = run("build --color '" + l7 + "' --color-bands 3,2,1 --color-stretch auto -o ol.tcs", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("ol.tcs/color/L7_ETMs.tcs: colour layer 349 x 352 texels"), std::string::npos) << r.out;
  r = run("build --color '" + l7 + "' -o ol.tcs", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("already exists (use --force to replace it)"), std::string::npos) << r.err;
  // Imagery in another CRS is reprojected into the heights' (Landsat's UTM 25S onto ETOPO5's
  // geographic grid), with coverage only where the source was.
  r = run("build '" + etopo + "' -o e5.tcs --quiet --color '" + l7 + "' --color-bands 3,2,1 --color-stretch auto",
          tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  r = run("info e5.tcs", tmp.path());
  EXPECT_NE(r.out.find("colour layer  L7_ETMs: 351 x 353 texels (0.000258"), std::string::npos) << r.out;
  {
    const tc::clipmap::Store c = tc::clipmap::Store::open(tmp / "e5.tcs/color/L7_ETMs.tcs", tc::clipmap::Texel::Rgba8Srgb);
    EXPECT_EQ(c.manifest().crs.kind, tc::geo::CrsKind::Geographic);
    EXPECT_NEAR(c.manifest().transform.x0, -34.90, 0.02);  // the scene's west edge near Olinda
    EXPECT_NEAR(c.manifest().transform.y0, -7.94, 0.02);
  }
  r = run("info ol.tcs", tmp.path());
  EXPECT_NE(
      r.out.find("colour layer  L7_ETMs: 349 x 352 texels (28.5 x 28.5 per texel, 3.16 x 3.16 texels per sample)"),
      std::string::npos)
      << r.out;
  // A layer beside the heights is refused, both extents said (SRTM3 at 57 N, the image placed
  // over the Mediterranean).
  expectBuildFails(tmp, d + "/N57E011.hgt", "--color-extent", "they do not overlap",
                   "--color '" + bm + "' --color-extent 20,30,40,50");
  // A world image warped into a UTM store is cut to the store (and a margin): the part of the
  // earth the 10 km store covers, not the whole world in UTM 25S. info says it is coarse there.
  sh("gdal_translate -q -a_srs EPSG:4326 -a_ullr -180 90 180 -90 '" + bm + "' '" + tmp / "world.tif" + "'");
  r = run("build --color world.tif --color-name world -o ol.tcs", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  {
    const tc::clipmap::Store h = tc::clipmap::Store::open(tmp / "ol.tcs");
    const tc::clipmap::Store c = tc::clipmap::Store::open(tmp / "ol.tcs/color/world.tcs", tc::clipmap::Texel::Rgba8Srgb);
    const auto& ht = h.manifest().transform;
    const auto& ct = c.manifest().transform;
    const double hw = double(h.manifest().width) * ht.dx;
    EXPECT_EQ(c.manifest().crs.kind, tc::geo::CrsKind::Utm);
    EXPECT_LE(double(c.manifest().width) * ct.dx, 1.04 * hw + 2 * ct.dx);  // the store's width, not the earth's
    EXPECT_GE(ct.x0, ht.x0 - 0.02 * hw - ct.dx);
  }
  r = run("info ol.tcs", tmp.path());
  EXPECT_NE(r.out.find("note: world is"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("times coarser than the heights"), std::string::npos) << r.out;
}

TEST(Cli, BuildRejectsBadInputWithOneLine) {
  tc::test::TempDir tmp;
  const std::string d = tc::test::dataDir();
  expectBuildFails(tmp, "nothere.tif", "nothere.tif", "no such file");
  sh("touch '" + tmp / "empty.tif'");
  expectBuildFails(tmp, "empty.tif", "empty.tif", "empty");
  sh("echo 'not a raster' > '" + tmp / "text.tif'");
  expectBuildFails(tmp, "text.tif", "text.tif", "not a raster");
  expectBuildFails(tmp, d + "/L7_ETMs.tif", "L7_ETMs.tif", "has 6 bands; choose one with --band");
  expectBuildFails(tmp, d + "/L7_ETMs.tif", "L7_ETMs.tif", "has no band 9", "--band 9");
  // Projected CRSs of any kind are built (test_any_crs); longitude/latitude on another
  // ellipsoid (OSGB36's Airy) is refused with what to do.
  sh("gdal_translate -q -a_srs EPSG:4277 -a_ullr -3 53 -2 52 '" + d + "/olinda_dem_utm25s.tif' '" + tmp / "osgb.tif'");
  expectBuildFails(tmp, "osgb.tif", "osgb.tif",
                   "unsupported CRS 'OSGB36' (EPSG:4277): longitude/latitude on an ellipsoid other than WGS84/GRS80; "
                   "reproject it (gdalwarp -t_srs EPSG:4326");
  expectBuildFails(tmp, d + "/olinda_dem_utm25s.tif", "--crs", "'EPSG:99999' is not a CRS GDAL knows", "--crs EPSG:99999");
  sh("head -c 5000000 '" + d + "/etopo5.tif' > '" + tmp / "trunc.tif'");
  expectBuildFails(tmp, "trunc.tif", "trunc.tif", "read failed");
  sh("printf 'ncols 4\\nnrows 2\\nxllcorner 0\\nyllcorner 0\\ncellsize 1\\nNODATA_value -9999\\n"
     "-9999 -9999 -9999 -9999\\n-9999 -9999 -9999 -9999\\n' > '" +
     tmp / "nd.asc'");
  sh("gdal_translate -q -a_srs EPSG:4326 '" + tmp / "nd.asc' '" + tmp / "nd.tif'");
  expectBuildFails(tmp, "nd.tif", "nd.tif", "no valid samples");
  sh("gdal_translate -q '" + tmp / "nd.asc' '" + tmp / "nocrs.tif'");
  expectBuildFails(tmp, "nocrs.tif", "nocrs.tif", "no coordinate reference system");
}

TEST(Cli, BuildHonoursBandZFactorAndNodata) {
  tc::test::TempDir tmp;
  const std::string d = tc::test::dataDir();
  // Band 3 of the Landsat scene, feet -> metres style scaling by 0.5.
  CmdResult r = run("build '" + d + "/L7_ETMs.tif' --band 3 --z-factor 0.5 -o b3.tcs --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  r = run("build '" + d + "/L7_ETMs.tif' --band 3 -o b3full.tcs --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto half = tc::clipmap::Store::open(tmp / "b3.tcs"), full = tc::clipmap::Store::open(tmp / "b3full.tcs");
  EXPECT_DOUBLE_EQ(half.manifest().hMaxM * 2, full.manifest().hMaxM);
  EXPECT_DOUBLE_EQ(half.manifest().hMinM * 2, full.manifest().hMinM);
  // Nodata honoured: mark the DEM's minimum (-1 m) as nodata; the minimum must rise.
  sh("gdal_translate -q -a_nodata -1 '" + d + "/olinda_dem_utm25s.tif' '" + tmp / "nd.tif'");
  r = run("build nd.tif -o nd.tcs --quiet", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_GT(tc::clipmap::Store::open(tmp / "nd.tcs").manifest().hMinM, -1.0);
}

TEST(Cli, InfoAndRenderRejectBadInput) {
  tc::test::TempDir tmp;
  CmdResult r = run("info nostore.tcs", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("nostore.tcs: no such store"), std::string::npos) << r.err;
  sh("mkdir '" + tmp / "fake.tcs'");
  r = run("info fake.tcs", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("not a terracast store"), std::string::npos) << r.err;
  const std::string store = tc::test::storeDir() + "/olinda.tcs";
  r = run("render '" + store + "' --camera 1,2,3 -o x.png", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("--camera"), std::string::npos) << r.err;
  r = run("render '" + store + "' --camera -8,-34.9,500,0,-30 --lod fastest -o x.png", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("--lod: 'fastest'"), std::string::npos) << r.err;
  r = run("render '" + store + "' --camera -8,-34.9,500,0,-30 -o x.nosuchformat", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("x.nosuchformat: -o writes PNG, JPEG, TIFF or OpenEXR"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "x.nosuchformat"));
  // Colour and view options (issue 4): one line naming the option and the problem, no image.
  sh("printf '0 red 10 nocolour\\n' > '" + tmp / "bad.cpt'");
  const std::pair<const char*, const char*> bad[] = {
      {"--mode textured --layers nope", "--layers: 'nope' is not a colour layer of"},
      {"--mode pretty", "--mode: 'pretty' is not one of"},
      {"--colormap no-such-table", "--colormap: no colour table 'no-such-table'"},
      {"--colormap bad.cpt", "bad.cpt: line 1: unknown colour name 'nocolour'"},
      {"--colormap-range 10/5", "--colormap-range: '10/5' is not LO/HI in metres with LO < HI"},
      {"--sun 30", "--sun: '30' is not AZIMUTH,ELEVATION"},
      {"--shade maybe", "--shade: 'maybe' is not on or off"},
      {"--ambient 2", "--ambient: '2' is not a number in 0..1"},
      {"--refine smooth", "--refine: 'smooth' is not one of auto, none, linear, bicubic"},
      {"--refine bicubic --refine-steps 257", "--refine-steps: '257' is not an integer in 0..256"},
      {"--max-error -1", "--max-error: '-1' is not a number in 0..64"},
  };
  for (const auto& [opt, want] : bad) {
    r = run("render '" + store + "' --camera -8,-34.9,500,0,-30 " + opt + " -o x.png", tmp.path());
    EXPECT_EQ(r.rc, 1) << opt;
    EXPECT_EQ(lines(r.err), 1) << opt << ": " << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << opt << ": " << r.err;
    EXPECT_FALSE(fs::exists(tmp / "x.png")) << opt;
  }
  r = run("render '" + tc::test::storeDir() + "/srtm3.tcs' --camera 57.5,11.7,3000,0,-30 --mode split -o x.png",
          tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("has no colour layer (add one: terracast build --color IMG -o STORE)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "x.png"));
  r = run("render '" + store + "' --camera -8,-34.9,500,0,-30 --colormap globe --sun 90,30 --shade off -o x.png",
          tmp.path());
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp / "x.png"));
  // --goto instead of --camera (issue 6): a position in any notation on the screen centre.
  r = run("render '" + store + "' --goto \"8°0'30\\\"S 34°52'30\\\"W\" --range 3000 --pitch -35 -o g.png", tmp.path());
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp / "g.png"));
  r = run("render '" + store + "' --goto '91, 0' -o h.png", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--goto: '91, 0' is not a position"), std::string::npos) << r.err;
  r = run("render '" + store + "' --goto '48.85, 2.29' -o h.png", tmp.path());
  EXPECT_NE(r.err.find("is outside"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "h.png"));
  r = run("info '" + store + "'", tmp.path());
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("UTM 25S"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("111 x 111 samples"), std::string::npos) << r.out;
}

TEST(Cli, BenchViewsReadTheirCameraSetsFromCsvFiles) {
  tc::test::TempDir tmp;
  const std::string store = tc::test::storeDir() + "/olinda.tcs";
  const std::string quick = " --size 32x24 --repeats 1 --warmup 0";
  // The store's name picks assets/bench/views_olinda.csv: 4 views x 3 LOD rules.
  CmdResult r = run("bench views olinda='" + store + "'" + quick + " --csv v.csv", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  int rows = 0;
  for (size_t at = r.out.find("\n| olinda | "); at != std::string::npos; at = r.out.find("\n| olinda | ", at + 1))
    ++rows;
  EXPECT_EQ(rows, 12) << r.out;
  for (const char* v : {"| olinda | down | flat | exact |", "| olinda | grazing | flat | pixel |"})
    EXPECT_NE(r.out.find(v), std::string::npos) << v << r.out;
  std::ifstream csv(tmp / "v.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("store,view,earth,lod,width,height,", 0), 0u) << header;
  // --views FILE, positions as grid fractions; a set found in ./assets/bench/ by the name.
  sh("mkdir -p '" + tmp / "assets/bench'");
  sh("printf '# one view\\nname,col_fraction,row_fraction,alt,heading,pitch,roll,height_scale\\n"
     "mid,0.5,0.5,800,30,-20,0,2\\n' > '" +
     tmp / "assets/bench/views_mine.csv'");
  for (const std::string& args :
       {"--views assets/bench/views_mine.csv olinda='" + store + "'", std::string("mine='") + store + "'"}) {
    r = run("bench views " + args + quick, tmp.path());
    ASSERT_EQ(r.rc, 0) << args << ": " << r.err;
    EXPECT_NE(r.out.find("| mid | flat | paper |"), std::string::npos) << r.out;
  }
  // Bad camera sets and bad numbers: one line naming the file or the option, exit 1.
  sh("printf 'name,lat,lon,alt,heading,pitch,roll,height_scale\\na,1,2,x,4,5,6,1\\n' > '" + tmp / "nan.csv'");
  sh("printf 'name,lat,lon,alt\\n' > '" + tmp / "head.csv'");
  sh("printf 'name,lat,lon,alt,heading,pitch,roll,height_scale\\na,95,2,3,4,5,6,1\\n' > '" + tmp / "lat.csv'");
  const std::string olinda = " olinda='" + store + "'";
  const std::pair<std::string, std::string> bad[] = {
      {"views nosuchname='" + store + "'",
       "assets/bench/views_nosuchname.csv: no camera set for store name 'nosuchname'"},
      {"views --views missing.csv" + olinda, "missing.csv: no such camera set"},
      {"views --views nan.csv" + olinda, "nan.csv: line 2: 'x' is not a number"},
      {"views --views head.csv" + olinda, "head.csv: line 1: expected the header name,lat,lon,"},
      {"views --views lat.csv" + olinda, "lat.csv: line 2: latitude or pitch outside [-90, 90]"},
      {"views '" + store + "'", "is not NAME=STORE"},
      {"views" + olinda + " --repeats 2x", "--repeats: '2x' is not an integer in 1..100000 rounds"},
      {"views" + olinda + " --repeats 0", "--repeats: '0' is not an integer in 1..100000 rounds"},
      {"views" + olinda + " --warmup 1.5", "--warmup: '1.5' is not an integer"},
      {"views" + olinda + " --size 32", "--size: '32' is not WIDTHxHEIGHT"},
      {"views", "needs NAME=STORE"},
      {"--height-scale 2 views" + olinda, "options and arguments go after 'views'"},
      {"shading" + olinda + " --sizes 32x24,", "--sizes: '32x24,' is not WIDTHxHEIGHT"},
      {"refine" + olinda + " --quality-size 0x2", "--quality-size: '0x2'"},
      {"wiews" + olinda, "unknown subcommand 'wiews'; did you mean views?"},
  };
  for (const auto& [args, want] : bad) {
    r = run("bench " + args, tmp.path());
    EXPECT_EQ(r.rc, 1) << args;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(want), std::string::npos) << args << ": " << r.err;
  }
}

TEST(Cli, TheDeviceBuildHasBenchAndTheSyntheticBuilderOnly) {
  tc::test::TempDir tmp;
  CmdResult r = run("--help", tmp.path(), TC_TERRACAST_DEVICE);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("lacks render, view and info"), std::string::npos) << r.out;
  for (const char* cmd :
       {"bench --help", "bench views --help", "bench shading --help", "bench refine --help", "build --help"}) {
    r = run(cmd, tmp.path(), TC_TERRACAST_DEVICE);
    EXPECT_EQ(r.rc, 0) << cmd << ": " << r.err;
  }
  r = run("render x.tcs", tmp.path(), TC_TERRACAST_DEVICE);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("unknown command 'render'"), std::string::npos) << r.err;
  r = run("build '" + tc::test::dataDir() + "/etopo5.tif' -o out.tcs", tmp.path(), TC_TERRACAST_DEVICE);
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("is not a synthetic: spec"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out.tcs"));
  r = run("build synthetic:fractal:300x200:7 -o f.tcs --tile-size 128", tmp.path(), TC_TERRACAST_DEVICE);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("f.tcs: 300 x 200 samples"), std::string::npos) << r.out;
  EXPECT_EQ(tc::clipmap::Store::open(tmp / "f.tcs").manifest().width, 300);
}

// bench cpu casts the earth model asked for (the globe for a geographic store by default); only
// its POV-Ray scene (--scene) is the flat frame, and --earth globe beside it is refused.
TEST(Cli, BenchCpuHonoursTheEarthModel) {
  tc::test::TempDir tmp;
  const std::string store = tc::test::storeDir() + "/etopo5.tcs";
  CmdResult r = run("bench cpu '" + store + "' --size 64x36 --repeats 1", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find(", earth globe,"), std::string::npos) << r.out;
  r = run("bench cpu '" + store + "' --size 64x36 --repeats 1 --earth flat", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find(", earth flat,"), std::string::npos) << r.out;
  r = run("bench cpu '" + store + "' --size 64x36 --repeats 1 --scene pov", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find(", earth flat,"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(tmp / "pov/scene.pov"));
  r = run("bench cpu '" + store + "' --size 64x36 --repeats 1 --scene pov2 --earth globe", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--scene"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "pov2"));
}

/// Each `args` after `prefix` exits 1 with one stderr line containing its `what`.
static void expectOneLineErrors(const tc::test::TempDir& tmp, const std::string& prefix,
                         const std::vector<std::pair<std::string, std::string>>& cases) {
  for (const auto& [args, what] : cases) {
    const CmdResult r = run(prefix + args, tmp.path());
    EXPECT_EQ(r.rc, 1) << args;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << ": " << r.err;
  }
}

// terracast los: the answer on stdout (exit 0, visible or blocked), bad places as one line.
TEST(Cli, LosAnswersOrSaysWhatIsWrong) {
  tc::test::TempDir tmp;
  const std::string store = tc::test::storeDir() + "/srtm3.tcs";
  CmdResult r = run("los '" + store + "' --from '57.70, 11.97' --to '57.70, 11.96' --from-height 30", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\nvisible: the line clears the ground by"), std::string::npos) << r.out;
  r = run("los '" + store + "' --from '57.70, 11.97' --to '57.60, 11.60'", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\nblocked: the line meets the ground at"), std::string::npos) << r.out;
  r = run("los '" + store + "' --from '57.70, 11.97' --to '57.60, 11.60' --json los.json", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  std::ifstream js(tmp / "los.json");
  const std::string text((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"visible\": false"), std::string::npos) << text;
  EXPECT_NE(text.find("\"from_observer_m\""), std::string::npos) << text;
  expectOneLineErrors(tmp, "los '" + store + "' ",
                      {{"--from '57.7, 11.9'", "--to PLACE is required"},
                       {"--from '60, 11.9' --to '57.7, 11.9'", "--from: 60.000000, 11.900000 is outside"},
                       {"--from nowhere --to '57.7, 11.9'", "--from: 'nowhere' is not a position"},
                       {"--from '57.7, 11.9' --to '57.6, 11.9' --from-height x", "--from-height"},
                       {"--from '57.7, 11.9' --to '57.6, 11.9' --json /nonexistent/l.json", "--json: /nonexistent/l.json"}});
}

// terracast profile: the CSV (a header and a row per sample) and one-line errors.
TEST(Cli, ProfileWritesItsCsvOrSaysWhatIsWrong) {
  tc::test::TempDir tmp;
  const std::string store = tc::test::storeDir() + "/srtm3.tcs";
  CmdResult r = run(
      "profile '" + store + "' --from '57.70, 11.97' --to '57.60, 11.60' --samples 50 -o p.csv --plot p.png", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("p.csv: 50 samples over 24740."), std::string::npos) << r.out;
  // The length along the ground (through the samples' heights) beside the geodesic's.
  const size_t g = r.out.find(" m (geodesic), "), along = r.out.find(" m along the ground");
  ASSERT_NE(along, std::string::npos) << r.out;
  const double ground = std::stod(r.out.substr(g + 15, along - g - 15));
  EXPECT_GT(ground, 24740.0);
  EXPECT_LT(ground, 24740.0 * 1.01);
  std::ifstream in(tmp / "p.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "distance_m,lat,lon,height_m");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 50);
  EXPECT_GT(fs::file_size(tmp / "p.png"), 1000u);
  expectOneLineErrors(tmp, "profile '" + store + "' ",
                      {{"--from '57.7, 11.9' --to '57.6, 11.9'", "-o PROFILE.csv is required"},
                       {"--from '57.7, 11.9' --to '57.6, 11.9' --samples 1 -o q.csv", "--samples"},
                       {"--from '57.7, 11.9' --to '59.6, 11.9' -o q.csv", "--to: 59.600000, 11.900000 is outside"},
                       {"--from '57.7, 11.9' --to '57.6, 11.9' -o q.csv --plot /nonexistent/p.png",
                        "--plot: /nonexistent/p.png"}});
  EXPECT_FALSE(fs::exists(tmp / "q.csv"));
}
