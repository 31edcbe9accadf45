// The viewer's script interpreter (issue 10) without a window: the model on a headless EGL context,
// commands run as `terracast view --script` would run them. `set` reaches every script-scoped
// option of the options model and gives what the command line gives — the same value for a good
// one, the same one-line error for a bad one (which changes nothing); numeric arguments are strict;
// `goto ... @ RANGE` really puts the camera RANGE metres from the target.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "app/cli/Args.h"
#include "app/cli/CommandLine.h"
#include "app/measure/Profile.h"
#include "app/render/EglContext.h"
#include "app/render/GlobeFrame.h"
#include "app/viewer/Script.h"
#include "app/render/Sidecar.h"
#include "app/viewer/ViewerModel.h"
#include "geo/Error.h"
#include "geo/Globe.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using namespace tc;

namespace {

constexpr const char* kOlinda = "-8.0084, -34.875";

/// What one script run printed and whether a line failed.
struct Ran {
  std::string out, err;
  bool failed = false;
  viewer::ScriptRequests req;
};

class ScriptTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = new render::EglContext(); }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  void SetUp() override {
    store_ = std::make_unique<clipmap::Store>(clipmap::Store::open(test::storeDir() + "/olinda.tcs"));
    render::RenderOptions ro = cli::renderOptionsFrom(cli::Args{});
    ro.width = 64;
    ro.height = 48;
    model_ = std::make_unique<viewer::ViewerModel>(*store_, ro);
    model_->overview();
    model_->startRendering();
  }
  void TearDown() override { model_.reset(); }

  /// Runs `lines` as the script "s.txt" (every line: a test of one command is one script).
  Ran run(const std::vector<std::string>& lines) {
    viewer::Script s("s.txt", lines);
    Ran r;
    std::ostringstream out, err;
    while (!s.finished() && !r.req.quit) {
      r.req.frames = 0;
      s.run(*model_, r.req, out, err);
    }
    r.out = out.str();
    r.err = err.str();
    r.failed = s.failed();
    return r;
  }
  /// Every option's value, to see that a bad line changed nothing.
  std::map<std::string, std::string> allOptions() const {
    std::map<std::string, std::string> m;
    for (const render::OptionSpec& s : render::optionTable()) m[s.name] = model_->option(s.name);
    return m;
  }

  static render::EglContext* ctx_;
  test::TempDir tmp_;
  std::unique_ptr<clipmap::Store> store_;
  std::unique_ptr<viewer::ViewerModel> model_;
};
render::EglContext* ScriptTest::ctx_ = nullptr;

/// The command line's error for `--NAME VALUE`, or "" when it takes the value.
std::string cliError(const std::string& name, const std::string& value) {
  cli::Args a;
  a.values["--" + name] = value;
  try {
    cli::renderOptionsFrom(a);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

/// A GMT colour table and an OCIO config (two displays) of the test's own.
void writeColourFiles(const test::TempDir& tmp) {
  std::ofstream(tmp / "ramp.cpt") << "0 0 0 255 100 255 0 0\n";
  std::ofstream(tmp / "config.ocio")
      << "ocio_profile_version: 2\nsearch_path: \".\"\nroles:\n  scene_linear: linear\n  default: linear\n"
         "displays:\n  gamma22:\n    - !<View> {name: Raw, colorspace: g22}\n"
         "active_displays: []\nactive_views: []\ncolorspaces:\n"
         "  - !<ColorSpace>\n    name: linear\n"
         "  - !<ColorSpace>\n    name: g22\n"
         "    from_scene_reference: !<ExponentTransform> {value: [2.2, 2.2, 2.2, 1], direction: inverse}\n";
}

}  // namespace

TEST_F(ScriptTest, SetReachesEveryScriptOptionAsTheCommandLineDoes) {
  writeColourFiles(tmp_);
  // A good value, not the default, for every option a script may set (in table order: the OCIO
  // config before its display and view). A new option without one here fails the test.
  const std::map<std::string, std::string> good = {{"fov", "30"},
                                                   {"max-error", "0.5"},
                                                   {"traversal", "march"},
                                                   {"lod-test", "depth"},
                                                   {"lod", "pixel"},
                                                   {"lod-bias", "1.5"},
                                                   {"height-scale", "3"},
                                                   {"step-cap", "5000"},
                                                   {"refine", "bicubic"},
                                                   {"refine-steps", "24"},
                                                   {"mode", "textured"},
                                                   {"colormap", tmp_ / "ramp.cpt"},
                                                   {"colormap-range", "-10/120"},
                                                   {"sun", "300,30"},
                                                   {"ambient", "0.5"},
                                                   {"shade", "off"},
                                                   {"layers", "landsat"},
                                                   {"furniture", "scale,readout"},
                                                   {"placemark", "-8.0084,-34.875,Olinda"},
                                                   {"placemarks", TC_SOURCE_DIR "/assets/places/placemarks.geojson"},
                                                   {"coords", "dms"},
                                                   {"ocio-config", tmp_ / "config.ocio"},
                                                   {"display", "gamma22"},
                                                   {"view", "Raw"},
                                                   {"ocio-input", "linear"}};
  int options = 0;
  for (const render::OptionSpec& s : render::optionTable()) {
    if (!(s.scope & render::kScript)) continue;
    if (s.name == std::string("earth")) continue;  // Olinda is UTM: EarthGlobeNeedsAGeographicStore
    SCOPED_TRACE(s.name);
    ++options;
    ASSERT_TRUE(good.count(s.name)) << "no good value for " << s.name;
    const std::string v = good.at(s.name);
    ASSERT_NE(model_->option(s.name), v) << "the good value is the default: it tests nothing";
    const render::RayCaster* before = model_->caster();
    const Ran r = run({"set " + std::string(s.name) + " " + v, "get " + std::string(s.name)});
    EXPECT_EQ(r.err, "");
    EXPECT_FALSE(r.failed);
    EXPECT_EQ(model_->option(s.name), v);
    EXPECT_EQ(r.out, std::string(s.name) + "=" + v + "\n");
    cli::Args a;  // the command line's value for the same text
    a.values[std::string("--") + s.name] = v;
    EXPECT_EQ(render::optionValue(cli::renderOptionsFrom(a), s.name), v);
    for (const render::OptionSpec& t : render::optionTable())  // the caster has them too
      if (t.name == std::string("earth")) {  // the model auto resolves to for this store
        EXPECT_EQ(model_->caster()->options().earth, render::earthFor(model_->options(), model_->georef()));
      } else if (t.scope & render::kScript) {
        EXPECT_EQ(render::optionValue(model_->caster()->options(), t.name), model_->option(t.name));
      }
    const bool rebuilt = model_->caster() != before;
    // (layers: the value names the stack already open, so its caster stays)
    const bool fixedAtConstruction = s.name == std::string("mode") ||
                                     s.group == std::string("colour management");
    EXPECT_EQ(rebuilt, fixedAtConstruction);
  }
  EXPECT_GE(options, 18);
  EXPECT_NE(model_->caster()->colorStore(), nullptr);  // textured: the Landsat layer is open
  EXPECT_NE(model_->caster()->display().describe().find("gamma22"), std::string::npos);
}

// The earth model: on the UTM store auto is the flat frame, curved where that would be half a
// pixel off, and `set earth globe` is the curved frame always (the camera stays in the store's
// frame); on a geographic store (SRTM3) auto is the globe, and `set earth flat` switches it.
TEST_F(ScriptTest, EarthModelsOnAProjectedAndAGeographicStore) {
  EXPECT_EQ(model_->option("earth"), "auto");
  EXPECT_FALSE(model_->onGlobe());
  EXPECT_EQ(model_->caster()->options().earth, render::EarthModel::Auto);
  EXPECT_EQ(model_->caster()->frameModel(model_->camera()), render::FrameModel::Flat);  // 64 x 48: 0.03 px
  model_->resize(1920, 1080);
  model_->setPose({-8.0084, -34.875, 300, 0, -90, 0});  // straight down: nothing 400 m away is in view
  EXPECT_EQ(model_->caster()->frameModel(model_->camera()), render::FrameModel::Flat);
  model_->setPose({-7.98, -34.85, 2500, 0, -5, 0});  // in a corner: the other is 14 km away, 1.3 px
  EXPECT_EQ(model_->caster()->frameModel(model_->camera()), render::FrameModel::Curved);
  Ran r = run({"set earth globe", "get earth"});
  EXPECT_FALSE(r.failed) << r.err;
  EXPECT_EQ(r.out, "earth=globe\n");
  EXPECT_FALSE(model_->onGlobe());
  model_->setPose({-8.0084, -34.875, 300, 0, -90, 0});
  EXPECT_EQ(model_->caster()->frameModel(model_->camera()), render::FrameModel::Curved);
  r = run({"set earth flat"});
  EXPECT_FALSE(r.failed) << r.err;
  model_->setPose({-8.0084, -34.875, 2500, 0, -5, 0});
  EXPECT_EQ(model_->caster()->frameModel(model_->camera()), render::FrameModel::Flat);
  const clipmap::Store srtm3 = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  render::RenderOptions ro = cli::renderOptionsFrom(cli::Args{});
  ro.width = 64;
  ro.height = 48;
  model_ = std::make_unique<viewer::ViewerModel>(srtm3, ro);
  model_->overview();
  model_->startRendering();
  EXPECT_TRUE(model_->onGlobe());
  EXPECT_EQ(model_->caster()->options().earth, render::EarthModel::Globe);
  r = run({"set earth flat", "get earth"});
  EXPECT_FALSE(r.failed) << r.err;
  EXPECT_EQ(r.out, "earth=flat\n");
  EXPECT_FALSE(model_->onGlobe());
  EXPECT_EQ(model_->caster()->options().earth, render::EarthModel::Flat);
  r = run({"set earth globe", "get earth"});
  EXPECT_FALSE(r.failed) << r.err;
  EXPECT_EQ(r.out, "earth=globe\n");
  EXPECT_EQ(model_->caster()->options().earth, render::EarthModel::Globe);
  model_.reset();  // before srtm3 goes
}

// The viewer's navigation on the globe (ETOPO5, --earth auto): fly follows great circles (along
// the equator, over the north pole), zoom moves along the ECEF line to the point under the
// cursor and keeps it under the cursor, orbit keeps the pivot's distance and turns the line of
// sight's heading at the pivot by the yaw asked.
TEST_F(ScriptTest, OnTheGlobeFlyZoomAndOrbitWorkInEcef) {
  const clipmap::Store etopo5 = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  render::RenderOptions ro = cli::renderOptionsFrom(cli::Args{});
  ro.width = 64;
  ro.height = 48;
  model_ = std::make_unique<viewer::ViewerModel>(etopo5, ro);
  model_->startRendering();
  ASSERT_TRUE(model_->onGlobe());
  const geo::Georef g = etopo5.manifest().georef();
  auto ecef = [](const geo::CameraPose& p) { return geo::ecefFromGeodetic(p.latDeg, p.lonDeg, p.altM); };
  auto pixelOf = [&](const glm::dvec3& pointEcef) {
    const geo::GlobeCamera c = geo::makeGlobeCamera(model_->pose(), ro.fovDeg, ro.width, ro.height);
    glm::dvec2 s{-1, -1};
    EXPECT_TRUE(c.project(pointEcef, s));
    return glm::dvec2{s.x * ro.width, (1 - s.y) * ro.height};
  };
  auto hitEcef = [&](double px, double py, glm::dvec3& out) {
    model_->caster()->render(model_->camera());
    glm::dvec3 h;
    if (!model_->probe(px, py, h)) return false;
    const geo::LatLon ll = g.gridToGeo({h.x, h.y});
    out = geo::ecefFromGeodetic(ll.latDeg, ll.lonDeg, h.z * ro.heightScale);
    return true;
  };
  // `home`: the overview (the whole globe straight down on 20 N 0 E), from anywhere.
  model_->setPose({-40, 170, 5000, 30, -20, 0});
  Ran r = run({"home"});
  EXPECT_FALSE(r.failed) << r.err;
  EXPECT_NEAR(model_->pose().latDeg, 20, 1e-9);
  EXPECT_NEAR(model_->pose().lonDeg, 0, 1e-9);
  EXPECT_GT(model_->pose().altM, 1.0e7);
  EXPECT_TRUE(run({"home now"}).failed);
  // Along the equator, eastward: the great circle is the equator; the heading stays east.
  model_->setPose({0, 10, 500000, 90, -30, 0});
  for (int i = 0; i < 120; ++i) model_->fly(1.0 / 60, 1, 0, 0, 1);
  EXPECT_NEAR(model_->pose().latDeg, 0, 1e-9);
  EXPECT_NEAR(model_->pose().headingDeg, 90, 1e-9);
  EXPECT_GT(model_->pose().lonDeg, 10.5);
  // Due north over the pole: on the plane of meridians 0 and 180 all the way, no step larger than
  // a frame's travel, and beyond it heading south along 180.
  model_->setPose({89.95, 0, 30000, 0, -30, 0});
  glm::dvec3 prev = ecef(model_->pose());
  for (int i = 0; i < 240; ++i) {
    model_->fly(1.0 / 60, 1, 0, 0, 1);
    const glm::dvec3 p = ecef(model_->pose());
    EXPECT_LT(std::abs(p.y), 1e-3) << "frame " << i;
    EXPECT_LT(glm::length(p - prev), 1000) << "frame " << i;
    prev = p;
  }
  EXPECT_NEAR(std::remainder(model_->pose().lonDeg - 180, 360.0), 0, 1e-9);
  EXPECT_NEAR(std::remainder(model_->pose().headingDeg - 180, 360.0), 0, 1e-6);
  EXPECT_LT(model_->pose().latDeg, 89.5);
  // The script's `fly` walks one geodesic line where the keys take a GeographicLib Direct step a
  // frame: the same path, frame for frame — a slanted course climbing over the pole and across
  // the antimeridian, and one climbing to thousands of km, where each frame goes far (a new line
  // every 2,000 km).
  for (const auto& [start, line] : std::vector<std::pair<geo::CameraPose, std::string>>{
           {{89.9, 179.5, 2000, 20, -30, 0}, "fly 1 0.4 0.3 5"}, {{-30, -170, 2000, 250, -30, 0}, "fly 1 -0.2 1 9"}}) {
    model_->setPose(start);
    const Ran fr = run({line});
    ASSERT_FALSE(fr.failed) << fr.err;
    const geo::CameraPose byLine = model_->pose();
    model_->setPose(start);
    std::istringstream w(line.substr(4));
    double f = 0, rt = 0, u = 0, secs = 0;
    w >> f >> rt >> u >> secs;
    for (double t = 0; t < secs; t += 1.0 / 60.0) model_->fly(1.0 / 60.0, f, rt, u, 1);
    const geo::CameraPose& byFrame = model_->pose();
    const double apart = glm::length(ecef(byLine) - ecef(byFrame));
    EXPECT_LT(apart, 1e-6 * byFrame.altM + 1e-3) << line << " from " << start.latDeg << "," << start.lonDeg;
    EXPECT_NEAR(std::remainder(byLine.headingDeg - byFrame.headingDeg, 360.0), 0, 1e-6) << line;
    EXPECT_GT(glm::length(ecef(byFrame) - ecef(start)), 1e4) << line;  // it went somewhere
  }
  // Zoom at an off-centre pixel: half the distance, the point where it was on the screen.
  model_->setPose({45, 7, 300000, 0, -60, 0});
  glm::dvec3 h;
  ASSERT_TRUE(hitEcef(20.5, 30.5, h));
  const double d0 = glm::length(h - ecef(model_->pose()));
  const glm::dvec2 before = pixelOf(h);
  ASSERT_TRUE(model_->zoomTowards(20.5, 30.5, 0.5));
  EXPECT_NEAR(glm::length(h - ecef(model_->pose())), 0.5 * d0, 1e-6 * d0);
  EXPECT_LT(glm::length(pixelOf(h) - before), 1e-3);
  // Orbit about the centre's point: same distance, still on the centre, the line of sight's
  // heading at the pivot turned by 30 degrees.
  ASSERT_TRUE(hitEcef(32, 24, h));
  ASSERT_TRUE(model_->pickPivot(32, 24));
  const double r0 = glm::length(h - ecef(model_->pose()));
  const geo::Geodetic hp = geo::geodeticFromEcef(h);
  const geo::EnuBasis b = geo::enuBasis(hp.latDeg, hp.lonDeg);
  auto headingAtPivot = [&]() {
    const glm::dvec3 d = h - ecef(model_->pose());
    return std::atan2(glm::dot(d, b.east), glm::dot(d, b.north)) * 180 / 3.14159265358979323846;
  };
  const double h0 = headingAtPivot();
  model_->orbit(30, -10);
  EXPECT_NEAR(glm::length(h - ecef(model_->pose())), r0, 1e-3 * r0);  // the pivot: the probe's float hit
  EXPECT_NEAR(std::remainder(headingAtPivot() - h0 - 30, 360.0), 0, 0.05);
  EXPECT_LT(glm::length(pixelOf(h) - glm::dvec2(32, 24)), 0.5);
  model_.reset();  // before etopo5 goes
}

TEST_F(ScriptTest, BadValuesGiveTheOptionsModelsErrorAndChangeNothing) {
  const std::vector<std::string> generic = {"nan", "inf", "-inf", "-1e300", "1e300", "", "abc", "1,5x"};
  const std::map<render::OptionType, std::vector<std::string>> special = {
      {render::OptionType::Int, {"1.5", "1e9", "-1"}},
      {render::OptionType::Sun, {"nan,30", "inf,30", "300,nan", "-400,30", "300,100", "300", "north"}},
      {render::OptionType::Range, {"nan/1", "1/inf", "5/-5", "10/10", "/", "low/high"}},
      {render::OptionType::Choice, {"PAPER", "0", "paper,pixel"}},
      {render::OptionType::OnOff, {"yes", "1", "true"}}};
  const auto before = allOptions();
  int line = 0, rejected = 0;
  for (const render::OptionSpec& s : render::optionTable()) {
    if (!(s.scope & render::kScript)) continue;
    std::vector<std::string> values = generic;
    if (special.count(s.type)) values.insert(values.end(), special.at(s.type).begin(), special.at(s.type).end());
    for (const std::string& v : values) {
      const std::string want = cliError(s.name, v);
      if (want.empty()) {  // free text (a layer or config name): the table takes anything on one line
        EXPECT_EQ(s.type, render::OptionType::Text) << s.name << " '" << v << "'";
        continue;
      }
      SCOPED_TRACE(std::string(s.name) + " '" + v + "'");
      ++rejected;
      EXPECT_EQ(want.rfind(std::string("--") + s.name + ": '" + v + "' is not ", 0), 0u) << want;
      const Ran r = run({"set " + std::string(s.name) + " " + v, "screenshot " + tmp_ / "shot.png"});
      ++line;
      EXPECT_EQ(r.err, "terracast view: s.txt: line 1: " + want + "\n");
      EXPECT_TRUE(r.failed);
      EXPECT_EQ(allOptions(), before);
      // The next line ran (the script goes on), with the options as they were.
      ASSERT_TRUE(fs::exists(tmp_ / "shot.png.json"));
      EXPECT_EQ(render::optionsToJson(render::readSidecar(tmp_ / "shot.png.json").options),
                render::optionsToJson(model_->options()));
      fs::remove(tmp_ / "shot.png.json");
    }
  }
  EXPECT_GE(rejected, 12 * int(generic.size()));  // every generic bad value, for every non-text option
  // The short forms are `set`: the same messages.
  for (const char* opt : {"mode", "refine", "lod"}) {
    const Ran r = run({std::string(opt) + " nan"});
    EXPECT_EQ(r.err, "terracast view: s.txt: line 1: " + cliError(opt, "nan") + "\n");
  }
}

TEST_F(ScriptTest, BadLinesWriteNoScreenshotAndTheScriptGoesOn) {
  const Ran r = run({"set lod-bias nan", "screenshot " + tmp_ / "a.bmp", "screenshot", "set lod-bias 2",
                     "screenshot " + tmp_ / "good.png"});
  EXPECT_TRUE(r.failed);
  std::istringstream err(r.err);
  std::vector<std::string> lines;
  for (std::string l; std::getline(err, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  EXPECT_EQ(lines[0], "terracast view: s.txt: line 1: --lod-bias: 'nan' is not a number in -16..16 levels");
  EXPECT_EQ(lines[1], "terracast view: s.txt: line 2: screenshot: '" + tmp_ / "a.bmp" +
                          "' is not an image name (.png, .jpg, .tif or .exr)");
  EXPECT_EQ(lines[2], "terracast view: s.txt: line 3: screenshot: expected FILE.png");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(tmp_.path())) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ(files, (std::vector<std::string>{"good.png", "good.png.json"}));
  EXPECT_EQ(render::readSidecar(tmp_ / "good.png.json").options.lodBias, 2.0);
}

TEST_F(ScriptTest, UnknownNamesSuggestTheNearest) {
  const Ran r = run({"set lod-bais 1", "get fovv", "set size 10x10", "gotoo 1 2", "set"});
  std::istringstream err(r.err);
  std::vector<std::string> lines;
  for (std::string l; std::getline(err, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 5u) << r.err;
  EXPECT_EQ(lines[0], "terracast view: s.txt: line 1: unknown option 'lod-bais'; did you mean lod-bias?");
  EXPECT_EQ(lines[1], "terracast view: s.txt: line 2: unknown option 'fovv'; did you mean fov?");
  EXPECT_EQ(lines[2].rfind("terracast view: s.txt: line 3: --size: not settable in the viewer", 0), 0u) << lines[2];
  EXPECT_EQ(lines[3].rfind("terracast view: s.txt: line 4: unknown command 'gotoo'; did you mean goto?", 0), 0u)
      << lines[3];
  EXPECT_EQ(lines[4].rfind("terracast view: s.txt: line 5: set: expected OPTION VALUE", 0), 0u) << lines[4];
  // `get` reads any option, the command line's too: the size is the window's.
  EXPECT_EQ(run({"get size"}).out, "size=64x48\n");
}

TEST_F(ScriptTest, ACasterThatCannotBeMadeIsAnErrorNamingTheOptionAndKeepsTheOldOne) {
  // A colour layer the store lacks is refused when it is set, whatever the mode.
  EXPECT_EQ(run({"set layers nope"})
                .err.rfind("terracast view: s.txt: line 1: --layers: 'nope' is not a colour layer of", 0),
            0u);
  const render::RayCaster* caster = model_->caster();
  const auto options = allOptions();
  const Ran r = run({"set ocio-config " + tmp_ / "none.ocio", "set colormap nope-table", "set display nope"});
  std::istringstream err(r.err);
  std::vector<std::string> lines;
  for (std::string l; std::getline(err, l);) lines.push_back(l);
  ASSERT_EQ(lines.size(), 3u) << r.err;
  EXPECT_EQ(lines[0].rfind("terracast view: s.txt: line 1: --ocio-config: ", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("terracast view: s.txt: line 2: --colormap: ", 0), 0u) << lines[1];
  EXPECT_EQ(lines[2].rfind("terracast view: s.txt: line 3: --display: ", 0), 0u) << lines[2];
  EXPECT_NE(lines[2].find("no display 'nope'"), std::string::npos) << lines[2];
  EXPECT_EQ(allOptions(), options);
  EXPECT_EQ(model_->caster(), caster);  // the old caster, still rendering
  for (const render::OptionSpec& t : render::optionTable()) {
    if (t.scope & render::kScript && t.name != std::string("earth")) {  // earth: the caster's is auto resolved
      EXPECT_EQ(render::optionValue(caster->options(), t.name), options.at(t.name)) << t.name;
    }
  }
  EXPECT_EQ(run({"screenshot " + tmp_ / "still.png"}).err, "");
}

TEST_F(ScriptTest, NumericArgumentsAreStrict) {
  const geo::CameraPose start = model_->pose();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {std::string("goto ") + kOlinda + " @ nan", "goto: RANGE 'nan' is not a number in 0.01..1e+09 m"},
      {std::string("goto ") + kOlinda + " @ inf", "goto: RANGE 'inf' is not a number"},
      {std::string("goto ") + kOlinda + " @ -500", "goto: RANGE '-500' is not a number"},
      {std::string("goto ") + kOlinda + " @ 0", "goto: RANGE '0' is not a number"},
      {std::string("goto ") + kOlinda + " @ 3km", "goto: RANGE '3km' is not a number"},
      {std::string("flyto ") + kOlinda + " @", "flyto: RANGE '' is not a number"},
      {"frames nan", "frames: N 'nan' is not an integer in 1..1e+06"},
      {"frames inf", "frames: N 'inf' is not an integer"},
      {"frames 0", "frames: N '0' is not an integer"},
      {"frames 2.5", "frames: N '2.5' is not an integer"},
      {"frames 1e300", "frames: N '1e300' is not an integer"},
      {"frames", "frames: expected N"},
      {"frames 3 4", "frames: expected N"},
      {"fly 1 0 0 nan", "fly: SECONDS 'nan' is not a number in 0..600 s"},
      {"fly inf 0 0 1", "fly: FORWARD 'inf' is not a number"},
      {"fly 1 0 0 1e300", "fly: SECONDS '1e300' is not a number"},
      {"fly 1 0 x 1", "fly: UP 'x' is not a number"},
      {"fly 1 0 0", "fly: expected FORWARD RIGHT UP SECONDS"},
      {"zoom nan", "zoom: FACTOR 'nan' is not a number"},
      {"zoom 0", "zoom: FACTOR '0' is not a number"},
      {"zoom -2", "zoom: FACTOR '-2' is not a number"},
      {"zoom inf", "zoom: FACTOR 'inf' is not a number"},
      {"zoom 0.5 10", "zoom: expected FACTOR [PX PY]"},
      {"zoom 0.5 10 nan", "zoom: PY 'nan' is not a number"},
      {"orbit nan 0", "orbit: DYAW 'nan' is not a number in -360..360 deg"},
      {"orbit 10 -inf", "orbit: DPITCH '-inf' is not a number"},
      {"orbit 10", "orbit: expected DYAW DPITCH"},
  };
  for (const auto& [line, want] : bad) {
    SCOPED_TRACE(line);
    const Ran r = run({line});
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.err.rfind("terracast view: s.txt: line 1: " + want, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.req.frames, 0);
    EXPECT_EQ(model_->pose().altM, start.altM);
    EXPECT_EQ(model_->pose().latDeg, start.latDeg);
  }
}

// The measuring tool's path from a script: places as goto takes them, the ground under a pixel,
// undo and clear; the summary's lengths are measure::measurePath's over the whole of level 0
// (the model reads it a tile at a time); a place on no store is one line and adds nothing.
TEST_F(ScriptTest, MeasureAddsPlacesAndPrintsThePathsLengths) {
  model_->caster()->render(model_->camera());  // a frame to pick from
  const Ran r = run({"measure -7.96, -34.90", "measure 7d57'30\"S 34d51'W", "measure pick", "measure undo",
                     "measure 50, 10", "measure nowhere", "measure"});
  EXPECT_TRUE(r.failed);  // the place off the store
  EXPECT_NE(r.err.find("line 5: measure: 50.000000, 10.000000 is on no store shown"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("line 6: measure: 'nowhere' is not a position"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("line 2"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("line 3"), std::string::npos) << r.err;
  ASSERT_EQ(model_->measurePlaces().size(), 2u) << r.out << r.err;
  EXPECT_NEAR(model_->measurePlaces()[1].latDeg, -(7 + 57.5 / 60), 1e-12);
  const measure::GroundModel whole(*store_);
  const measure::PathMeasure m = measure::measurePath(whole, model_->measurePlaces());
  ASSERT_EQ(m.legs.size(), 1u);
  EXPECT_EQ(model_->measurement().surfaceM, m.surfaceM);
  EXPECT_GT(m.surfaceM, m.geodesicM);
  char line[200];
  std::snprintf(line, sizeof line, "measure: 2 places, %.1f m along the geodesic, %.1f m along the ground", m.geodesicM,
                m.surfaceM);
  EXPECT_NE(r.out.find(line), std::string::npos) << r.out;
  // pick: three places (the centre's ground), then undo back to two.
  EXPECT_NE(r.out.find("measure: 3 places"), std::string::npos) << r.out;
  const Ran c = run({"measure clear", "measure pick 99999 0"});
  EXPECT_TRUE(model_->measurePlaces().empty());
  EXPECT_NE(c.out.find("measure: no places"), std::string::npos) << c.out;
  EXPECT_NE(c.err.find("measure pick: PX '99999' is not a number in 0..63 px"), std::string::npos) << c.err;
}

// Flying up for minutes (0.8 x the height above the ground a second) stops at the navigation's
// ceiling, on the flat frame and on the globe: the pose stays finite (fuzz_script found a long
// `fly` taking it to inf and NaN, then NaN into a grid cell: tests/corpus/script/crash-*).
TEST_F(ScriptTest, FlyingUpForMinutesStopsAtTheCeiling) {
  const clipmap::Store etopo5 = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  for (const clipmap::Store* st : {static_cast<const clipmap::Store*>(store_.get()), &etopo5}) {
    render::RenderOptions ro = cli::renderOptionsFrom(cli::Args{});
    ro.width = 64;
    ro.height = 48;
    model_ = std::make_unique<viewer::ViewerModel>(*st, ro);
    model_->overview();
    const Ran r = run({"fly 1 0.5 5 20", "fly -3 0 10 20"});
    EXPECT_FALSE(r.failed) << r.err;
    const geo::CameraPose& p = model_->pose();
    EXPECT_TRUE(std::isfinite(p.latDeg) && std::isfinite(p.lonDeg) && std::isfinite(p.headingDeg)) << st->path();
    EXPECT_EQ(p.altM, viewer::ViewerModel::kMaxAltitudeM) << st->path();
  }
}

TEST_F(ScriptTest, GotoRangeIsTheCameraDistanceToTheTarget) {
  const geo::Georef& g = model_->georef();
  const glm::dvec2 gp = g.geoToGrid({-8.0084, -34.875});
  for (const double hs : {1.0, 5.0}) {
    for (const std::string range : {"", "800", "3000", "25000.5"}) {
      SCOPED_TRACE(range + " at height scale " + std::to_string(hs));
      const Ran r = run({"set height-scale " + std::to_string(hs),
                         std::string("goto ") + kOlinda + (range.empty() ? "" : " @ " + range)});
      ASSERT_EQ(r.err, "");
      const glm::dvec3 target{gp.x, gp.y, model_->groundAt({-8.0084, -34.875}) * hs};
      const glm::dvec3 cam = model_->camera().posGrid;
      const glm::dvec3 d{(cam.x - target.x) * g.metresPerColumn(), (cam.y - target.y) * g.metresPerRow(),
                         cam.z - target.z};
      const double want = range.empty() ? viewer::ViewerModel::kGotoRangeM : std::stod(range);
      EXPECT_NEAR(glm::length(d), want, 1e-6 * want);
    }
  }
}
