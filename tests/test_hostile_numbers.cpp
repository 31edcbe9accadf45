// Hostile numbers, cameras and the viewer (issue 11, defects 1, 10, 11, 13, 17, 18): every number
// a user types goes through one strict parser with a range (geo/Number.h), a flight's frame count
// is bounded, a camera outside a UTM store's zone is a place (or a one-line error), never an
// "internal error"; a camera below the ground is lifted and the user told; render prints the GPU
// time only where the timer measured one; the viewer's bad lines leave it usable.
#include <gtest/gtest.h>

#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/Args.h"
#include "app/cli/CommandLine.h"
#include "app/cli/Commands.h"
#include "app/render/CameraGround.h"
#include "app/render/EglContext.h"
#include "app/render/Sidecar.h"
#include "app/viewer/Script.h"
#include "app/viewer/ViewerModel.h"
#include "geo/Error.h"
#include "geo/Flight.h"
#include "geo/Number.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using namespace tc;

namespace {

const std::string kOlindaPlace = "-8.0084,-34.875";

std::string olinda() { return test::storeDir() + "/olinda.tcs"; }

size_t lineCount(const std::string& s) { return size_t(std::count(s.begin(), s.end(), '\n')); }

/// A two-keyframe flight of `seconds` over Olinda.
std::string writeFlight(const test::TempDir& tmp, double seconds) {
  const std::string path = tmp / "f.csv";
  std::ofstream(path) << "t,lat,lon,alt,heading,pitch,roll\n0,-8.0,-34.9,3000,0,-45,0\n"
                      << seconds << ",-8.01,-34.88,3000,10,-45,0\n";
  return path;
}

/// The highest level-0 cell of a store: its centre as a place, and its height (metres).
std::pair<geo::LatLon, double> highestCell(const clipmap::Store& s) {
  const geo::Georef g = s.manifest().georef();
  double best = -1e30;
  glm::dvec2 at{0, 0};
  for (int64_t r = 0; r < g.height(); ++r)
    for (int64_t c = 0; c < g.width(); ++c)
      if (const float h = s.cellHeight(0, c, r); h > best) {
        best = h;
        at = {double(c) + 0.5, double(r) + 0.5};
      }
  return {g.gridToGeo(at), best};
}

}  // namespace

// --- The strict parser itself.

TEST(HostileNumbers, TheParserTakesOnlyWholeFiniteDecimalNumbers) {
  for (const char* good : {"0", "-12.5", "1e-3", "+7", ".5", "5.", "1E3", "-0"})
    EXPECT_TRUE(geo::parseFinite(good).has_value()) << good;
  EXPECT_EQ(*geo::parseFinite("+7"), 7.0);
  EXPECT_EQ(*geo::parseFinite("1e-3"), 1e-3);
  for (const char* bad : {"", " ", " 1", "1 ", "0x10", "nan", "NaN", "inf", "-inf", "1e999", "1,5", "1.5.2", "--1",
                          "+-1", "++1", "+", "-", "e5", "1e", "5m", "\t5"})
    EXPECT_FALSE(geo::parseFinite(bad).has_value()) << "'" << bad << "'";
  EXPECT_EQ(geo::parseNumber("--x:", "2.5", {0, 10}), 2.5);
  try {
    geo::parseNumber("--step:", "", {0, 1e9, "s"});
    ADD_FAILURE() << "'' read as a number";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--step: '' is not a number in 0..1e+09 s");
  }
  EXPECT_THROW(geo::parseInteger("--n:", "2.5", 0, 10), Error);
  EXPECT_EQ(geo::parseInteger("--n:", "1e3", 0, 10000), 1000);
}

// --- Defect 13: every numeric option of build, render, bench and view, through the binary.

TEST(HostileNumbers, EveryNumericOptionRefusesEmptyNonFiniteAndOutOfRangeValues) {
  test::TempDir tmp;
  const std::string store = " '" + olinda() + "'";
  const std::string flight = writeFlight(tmp, 2);
  const std::string dem = " '" + test::dataDir() + "/N57E011.hgt'";
  const std::string still = "render" + store + " --goto " + kOlindaPlace + " --size 8x8 -o a.png";
  struct Case {
    std::string args, want;  // `want`: the start of the one line after "terracast CMD: "
  };
  const std::vector<Case> cases = {
      // render's own numbers (an empty value used to read as 0)
      {still + " --heading ''", "--heading: '' is not a number in -360..360 deg"},
      {still + " --heading nan", "--heading: 'nan' is not a number"},
      {still + " --heading 1e308", "--heading: '1e308' is not a number"},
      {still + " --pitch ''", "--pitch: '' is not a number in -90..90 deg"},
      {still + " --range ''", "--range: '' is not a number in 0.01..1e+09 m"},
      {still + " --range ' 500'", "--range: ' 500' is not a number"},
      {still + " --range 0x100", "--range: '0x100' is not a number"},
      {still + " --range inf", "--range: 'inf' is not a number"},
      {"render" + store + " --camera -8,-34.9,1e308,0,-45 -o a.png", "--camera: camera '-8,-34.9,1e308,0,-45': ALT"},
      {"render" + store + " --camera -8,-34.9,300,nan,-45 -o a.png", "--camera: camera '-8,-34.9,300,nan,-45': HEADING"},
      {"render" + store + " --camera -8,-34.9,300,0,-45, -o a.png", "--camera: camera '-8,-34.9,300,0,-45,': ROLL"},
      {"render" + store + " --camera -8,1e9,300,0,-45 -o a.png", "--camera: camera '-8,1e9,300,0,-45': LON"},
      // the options table (render, view, bench share it)
      {still + " --ambient ''", "--ambient: '' is not a number in 0..1"},
      {still + " --sun nan,40", "--sun: 'nan,40' is not AZIMUTH,ELEVATION"},
      {still + " --height-scale 1e308", "--height-scale: '1e308' is not a number in 0.001..10000"},
      {still + " --fov ' 45'", "--fov: ' 45' is not a number"},
      {still + " --colormap-range -1e308/1e308", "--colormap-range: '-1e308/1e308' is not LO/HI in metres"},
      // flights
      {"render" + store + " --flight '" + flight + "' --step '' -o fr", "--step: '' is not a number in 0..1e+09 s"},
      {"render" + store + " --flight '" + flight + "' --step 0 -o fr", "--step: '0' is not a positive number of seconds"},
      {"bench" + store + " --flight '" + flight + "' --step nan", "--step: 'nan' is not a number"},
      {"bench" + store + " --flight '" + flight + "' --warmup ''", "--warmup: '' is not an integer in 0..1e+06 casts"},
      {"bench" + store + " --flight '" + flight + "' --sizes ' 8x8'", "--sizes: ' 8x8' is not WIDTHxHEIGHT"},
      {"bench" + store + " --flight '" + flight + "' --sizes 8x99999999999", "--sizes: '8x99999999999' is not"},
      {"bench views olinda=" + olinda() + " --repeats 1e12", "--repeats: '1e12' is not an integer in 1..100000"},
      // build's numbers (--z-factor 1e308 built a store of infinite heights)
      {"build" + dem + " -o z.tcs --z-factor 1e308", "--z-factor: '1e308' is not a number in 1e-06..1e+06"},
      {"build" + dem + " -o z.tcs --z-factor ''", "--z-factor: '' is not a number"},
      {"build" + dem + " -o z.tcs --band ''", "--band: '' is not an integer in 1..65535"},
      {"build" + dem + " -o z.tcs --band 4294967297", "--band: '4294967297' is not an integer"},
      {"build" + dem + " -o z.tcs --tile-size ''", "--tile-size: '' is not an integer in 16..8192"},
      {"build" + dem + " -o z.tcs --color x.png --color-tile-size nan", "--color-tile-size: 'nan' is not an integer"},
      {"build" + dem + " -o z.tcs --color x.png --color-bands 1,2,4294967299", "--color-bands: '1,2,4294967299'"},
      {"build" + dem + " -o z.tcs --color x.png --color-extent nan,0,1,1", "--color-extent: 'nan,0,1,1' is not"},
      {"build" + dem + " -o z.tcs --color x.png --color-extent 5,0,1,1", "--color-extent: '5,0,1,1' needs WEST < EAST"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const test::CmdResult r = test::runTerracast(c.args, tmp.path());
    EXPECT_EQ(r.rc, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    const std::string cmd = c.args.substr(0, c.args.find(' '));
    const std::string prefix = "terracast " + cmd + (c.args.rfind("bench views", 0) == 0 ? " views" : "") + ": ";
    EXPECT_EQ(r.err.rfind(prefix + c.want, 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists(tmp / "z.tcs"));
  EXPECT_FALSE(fs::exists(tmp / "a.png"));
}

// --- Defect 1: a flight's frame count.

TEST(HostileNumbers, FlightFrameCountsAreBoundedAndNeverWrap) {
  test::TempDir tmp;
  const geo::Flight f = geo::Flight::load(writeFlight(tmp, 2));
  EXPECT_EQ(cli::flightFrameCount(f, 0.5), 5);
  EXPECT_EQ(cli::flightFrameCount(f, 2.0 / (cli::kMaxFlightFrames - 1)), cli::kMaxFlightFrames);
  for (const double step : {1e-12, 1e-300, 2.0 / double(cli::kMaxFlightFrames)}) {
    try {
      cli::flightFrameCount(f, step);
      ADD_FAILURE() << step << " s gave a frame count";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("more than 10000000; give --step 2.01e-07 or more"), std::string::npos)
          << e.what();
    }
  }
  // Through the binary: bench crashed (the count wrapped), render said "-2147483647 frames written".
  const std::string flight = writeFlight(tmp, 2);
  for (const std::string& cmd : std::vector<std::string>{"bench '" + olinda() + "' --flight '" + flight + "' --step 1e-12 --sizes 8x8",
                                "render '" + olinda() + "' --flight '" + flight + "' --step 1e-12 -o '" +
                                    tmp / "frames" + "' --size 8x8"}) {
    SCOPED_TRACE(cmd);
    const test::CmdResult r = test::runTerracast(cmd, tmp.path());
    EXPECT_EQ(r.rc, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(": --step: 1e-12 s gives 2e+12 frames over the flight's 2 s, more than 10000000; give "
                         "--step 2.01e-07 or more"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out.find("frames written"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(tmp / "frames"));
}

// --- Defect 10: cameras outside a UTM store's zone.

TEST(HostileNumbers, UtmFramesReachBeyondTheZoneAndAgreeWithGeographicLibInside) {
  const clipmap::Store store = clipmap::Store::open(olinda());
  const geo::Georef g = store.manifest().georef();  // UTM 25S: central meridian -33
  // Inside the zone: exactly GeographicLib's UTMUPS (the conversion the store was built with).
  for (const geo::LatLon p : {geo::LatLon{-8.0084, -34.875}, geo::LatLon{-1, -35.9}, geo::LatLon{2, -30.5}}) {
    int zone = 0;
    bool north = false;
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(p.latDeg, p.lonDeg, zone, north, x, y, 25);
    if (north) y += 10'000'000;
    const glm::dvec2 want = g.nativeToGrid({x, y}), got = g.geoToGrid(p);
    EXPECT_NEAR(got.x, want.x, 1e-9);
    EXPECT_NEAR(got.y, want.y, 1e-9);
  }
  // Beyond it (UTMUPS threw there): a place, and back again.
  for (const geo::LatLon p : {geo::LatLon{-8, -40}, geo::LatLon{-8, -54}, geo::LatLon{-27, -34.9}, geo::LatLon{40, -5}}) {
    const geo::LatLon back = g.gridToGeo(g.geoToGrid(p));
    EXPECT_NEAR(back.latDeg, p.latDeg, 1e-9);
    EXPECT_NEAR(back.lonDeg, p.lonDeg, 1e-9);
  }
  // Past the reach: a one-line tc::Error naming the place.
  try {
    g.geoToGrid({-8, 40});
    ADD_FAILURE() << "73 degrees from the meridian converted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "-8.000000, 40.000000 is more than 35 degrees of longitude from the central meridian of UTM 25S "
                 "(-33), beyond what its frame reaches");
  }
  EXPECT_THROW(g.gridToGeo({1e12, 0}), Error);
  EXPECT_THROW(g.gridToGeo({NAN, 0}), Error);
}

TEST(HostileNumbers, RenderOutsideTheUtmZoneIsAViewOrAOneLineError) {
  test::TempDir tmp;
  const std::string store = "'" + olinda() + "'";
  // 7 degrees west of the zone's meridian, looking north at nothing: a valid, empty view (flat:
  // --earth auto, every ray looks 20 degrees down or more, so nothing 9 km away is in view).
  test::CmdResult r = test::runTerracast("render " + store + " --camera -8,-40,3000,0,-45 --size 16x16 -o a.png",
                                         tmp.path());
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("a.png: 16x16, earth flat, lod auto, refine auto, max-error 1 px, 0.0% hit"), std::string::npos) << r.out;
  // Olinda from 3000 km to its west: the camera 2121 km out and 2121 km up, the store in view (the
  // flat frame's geometry; in the curved frame, the default here, the goto aims s^2/2R lower:
  // test_globe_gpu's AGotoInTheCurvedFrameLandsOnThePlace).
  r = test::runTerracast("render " + store + " --goto " + kOlindaPlace +
                             " --range 3e6 --heading 90 --size 16x16 --earth flat -o b.png --sidecar",
                         tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const render::Sidecar sc = render::readSidecar(tmp / "b.png.json");
  const clipmap::Store s = clipmap::Store::open(olinda());
  EXPECT_NEAR(sc.pose.altM, s.groundHeight({-8.0084, -34.875}) + 3e6 * std::sqrt(0.5), 1e-3);
  EXPECT_LT(sc.pose.lonDeg, -50);
  EXPECT_GT(sc.pose.lonDeg, -56);
  r = test::runTerracast("render " + store + " --goto " + kOlindaPlace +
                             " --range 3e6 --heading 90 --size 16x16 -o d.png --sidecar",
                         tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("earth curved"), std::string::npos) << r.out;
  EXPECT_LT(render::readSidecar(tmp / "d.png.json").pose.altM, sc.pose.altM - 1e5);  // aimed at where it appears
  // Beyond the reach: one line naming the option, exit 1, no image.
  for (const auto& [args, want] : std::vector<std::pair<std::string, std::string>>{
           {"--camera -8,40,3000,0,-45",
            "terracast render: --camera: -8.000000, 40.000000 is more than 35 degrees of longitude from the central "
            "meridian of UTM 25S (-33), beyond what its frame reaches\n"},
           {"--goto " + kOlindaPlace + " --range 1e9 --heading 90",
            "terracast render: --goto: with --range 1e9: the camera at easting "}}) {
    SCOPED_TRACE(args);
    r = test::runTerracast("render " + store + " " + args + " --size 16x16 -o c.png", tmp.path());
    EXPECT_EQ(r.rc, 1) << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind(want, 0), 0u) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(tmp / "c.png"));
}

// --- Defects 17 and 18: a camera below the ground; the GPU time that was not measured.

TEST(HostileNumbers, RenderLiftsACameraBelowTheGroundAndSaysSo) {
  test::TempDir tmp;
  const clipmap::Store s = clipmap::Store::open(olinda());
  const auto [place, groundM] = highestCell(s);
  ASSERT_GT(groundM, 50);
  char cam[128];
  std::snprintf(cam, sizeof cam, "%.9f,%.9f,%.3f,30,-20", place.latDeg, place.lonDeg, groundM - 40);
  const test::CmdResult r = test::runTerracast(
      "render '" + olinda() + "' --camera " + cam + " --size 32x24 -o a.png --sidecar", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const double lifted = groundM + render::groundClearanceM(s.manifest().georef());
  char want[256];
  std::snprintf(want, sizeof want,
                "terracast render: warning: --camera: the camera at %.2f m is below the ground (%.2f m) under it; "
                "lifted to %.2f m\n",
                groundM - 40, groundM, lifted);
  EXPECT_EQ(r.err, want);
  // The sidecar holds the camera used; rendering it again warns of nothing.
  const render::Sidecar sc = render::readSidecar(tmp / "a.png.json");
  EXPECT_NEAR(sc.pose.altM, lifted, 1e-9);
  const test::CmdResult again = test::runTerracast("render --from-json a.png.json -o b.png", tmp.path());
  EXPECT_EQ(again.rc, 0) << again.err;
  EXPECT_EQ(again.err, "");
  // A camera above the ground (within the clearance too) is left where it is.
  std::snprintf(cam, sizeof cam, "%.9f,%.9f,%.3f,30,-20", place.latDeg, place.lonDeg, groundM + 0.5);
  const test::CmdResult above = test::runTerracast("render '" + olinda() + "' --camera " + cam + " --size 8x8 -o c.png",
                                                   tmp.path());
  EXPECT_EQ(above.rc, 0);
  EXPECT_EQ(above.err, "");
}

TEST(HostileNumbers, RenderPrintsTheGpuTimeOnlyWhereTheTimerMeasuredOne) {
  test::TempDir tmp;
  const test::CmdResult r = test::runTerracast(
      "render '" + olinda() + "' --goto " + kOlindaPlace + " --size 16x16 -o a.png", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  // llvmpipe's timer reads microseconds around a dispatch of tens of ms: "0.00 ms gpu" was printed.
  EXPECT_EQ(r.out.find("0.00 ms gpu"), std::string::npos) << r.out;
  const size_t gpu = r.out.find(" ms gpu");
  if (gpu == std::string::npos) {
    EXPECT_NE(r.out.find(", gpu timer n/a"), std::string::npos) << r.out;
  } else {
    const size_t start = r.out.rfind(' ', gpu - 1) + 1;
    EXPECT_GT(std::stod(r.out.substr(start, gpu - start)), 0.0) << r.out;
  }
}

// --- Defect 11 and 17 in the viewer: its model and script without a window, then one window.

namespace {

class HostileViewer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = new render::EglContext(); }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  void open(const std::string& store) {
    model_.reset();
    store_ = std::make_unique<clipmap::Store>(clipmap::Store::open(store));
    render::RenderOptions ro = cli::renderOptionsFrom(cli::Args{});
    ro.width = 48;
    ro.height = 32;
    model_ = std::make_unique<viewer::ViewerModel>(*store_, ro);
    model_->overview();
    model_->startRendering();
  }
  void SetUp() override { open(olinda()); }
  void TearDown() override { model_.reset(); }

  /// Runs `lines` as the script "s.txt", frames advancing the model as the window loop does.
  std::pair<std::string, std::string> run(const std::vector<std::string>& lines) {
    viewer::Script s("s.txt", lines);
    viewer::ScriptRequests req;
    std::ostringstream out, err;
    while (!s.finished() && !req.quit) {
      for (; req.frames > 0; --req.frames) model_->advance(1.0 / 60.0);
      s.run(*model_, req, out, err);
    }
    for (; req.frames > 0; --req.frames) model_->advance(1.0 / 60.0);
    return {out.str(), err.str()};
  }
  bool poseFinite() const {
    const geo::CameraPose& p = model_->pose();
    return std::isfinite(p.latDeg) && std::isfinite(p.lonDeg) && std::isfinite(p.altM) &&
           std::isfinite(p.headingDeg) && std::isfinite(p.pitchDeg) && std::isfinite(p.rollDeg);
  }

  static render::EglContext* ctx_;
  test::TempDir tmp_;
  std::unique_ptr<clipmap::Store> store_;
  std::unique_ptr<viewer::ViewerModel> model_;
};
render::EglContext* HostileViewer::ctx_ = nullptr;

}  // namespace

TEST_F(HostileViewer, BadRangesAndEndlessFlightsAreRefusedAndTheCameraStaysFinite) {
  for (const std::string& line : std::vector<std::string>{"flyto " + kOlindaPlace + " @ nan", "flyto " + kOlindaPlace + " @ -inf", "flyto " + kOlindaPlace + " @ 1e300",
        "goto " + kOlindaPlace + " @ ", "flyto nan,nan", "fly 1 0 0 1e12", "fly 1e300 0 0 1", "camera 1,2,nan,0,0",
        "camera -8,-34.9,1e308,0,-45", "camera -8,40,3000,0,-45"}) {
    SCOPED_TRACE(line);
    const geo::CameraPose before = model_->pose();
    const auto [out, err] = run({line, "frames 300"});
    EXPECT_EQ(lineCount(err), 1u) << err;
    EXPECT_EQ(err.rfind("terracast view: s.txt: line 1: ", 0), 0u) << err;
    EXPECT_TRUE(poseFinite());
    EXPECT_EQ(model_->pose().altM, before.altM);
  }
  // 3000 km out is a place on this UTM store: an animated hop there and back ends finite, on the target.
  const auto [out, err] = run({"flyto " + kOlindaPlace + " @ 3e6", "frames 400", "flyto " + kOlindaPlace + " @ 800",
                               "frames 400"});
  EXPECT_EQ(err, "");
  EXPECT_TRUE(poseFinite());
  EXPECT_FALSE(model_->animating());
}

TEST_F(HostileViewer, AModeTheStoreCannotShowIsRefusedAndNeverRecorded) {
  open(test::storeDir() + "/srtm3.tcs");  // no colour layer
  const auto [out, err] = run({"mode textured", "set mode split", "screenshot " + tmp_ / "a.png"});
  EXPECT_EQ(lineCount(err), 2u) << err;
  EXPECT_EQ(render::readSidecar(tmp_ / "a.png.json").options.mode, render::ViewMode::Colormap);
  // From the command line the same: refused when the model is made, not a sidecar that lies later.
  model_.reset();
  render::RenderOptions ro = cli::renderOptionsFrom(cli::Args{});
  ro.mode = render::ViewMode::Textured;
  try {
    viewer::ViewerModel m(*store_, ro);
    ADD_FAILURE() << "a textured viewer on a store without colour";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--mode textured: "), std::string::npos) << e.what();
  }
}

TEST_F(HostileViewer, ACameraBelowTheGroundIsLiftedAndReported) {
  const auto [place, groundM] = highestCell(*store_);
  char line[160];
  std::snprintf(line, sizeof line, "camera %.9f,%.9f,%.3f,0,-30", place.latDeg, place.lonDeg, groundM - 30);
  const auto [out, err] = run({line});
  EXPECT_EQ(err, "");
  const double lifted = groundM + render::groundClearanceM(model_->georef());
  char want[256];
  std::snprintf(want, sizeof want, "camera: the camera at %.2f m is below the ground (%.2f m) under it; lifted to %.2f m\n",
                groundM - 30, groundM, lifted);
  EXPECT_EQ(out, want);
  EXPECT_NEAR(model_->pose().altM, lifted, 1e-9);
  // Above the ground: left alone, nothing said.
  std::snprintf(line, sizeof line, "camera %.9f,%.9f,%.3f,0,-30", place.latDeg, place.lonDeg, groundM + 300);
  EXPECT_EQ(run({line}).first, "");
  EXPECT_EQ(model_->pose().altM, groundM + 300);
}

TEST(HostileViewerWindow, AWindowshotThatCannotBeWrittenIsReportedAndTheViewerGoesOn) {
  test::TempDir tmp;
  std::ofstream(tmp / "s.txt") << "frames 2\nwindowshot " << tmp / "no/such/dir/w.png" << "\nframes 2\nscreenshot "
                               << tmp / "after.png" << "\n";
  const std::string cmd = test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" +
                          olinda() + "' --size 64x48 --script '" + tmp / "s.txt" + "' > '" + tmp / "out.txt" +
                          "' 2> '" + tmp / "err.txt" + "'";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 1);  // a line failed
  std::ifstream e(tmp / "err.txt");
  std::vector<std::string> ours;  // the viewer's lines (Xvfb and Mesa may add their own)
  for (std::string l; std::getline(e, l);)
    if (l.rfind("terracast", 0) == 0) ours.push_back(l);
  ASSERT_EQ(ours.size(), 1u);
  EXPECT_EQ(ours[0].rfind("terracast view: windowshot: " + tmp / "no/such/dir/w.png" + ": ", 0), 0u) << ours[0];
  EXPECT_TRUE(fs::exists(tmp / "after.png"));  // the script went on after the failed windowshot
  EXPECT_TRUE(fs::exists(tmp / "after.png.json"));
}
