// The CPU backend (render::CpuCaster, `render --backend cpu`) against the GL backend (the compute
// shader, llvmpipe in CI), pixel by pixel, on the real stores: ETOPO5 (global, wrapping) and
// SRTM3 (geographic), each flat and on the globe (with views from orbit, over both poles, across
// the antimeridian and along a grazing horizon on ETOPO5), and Olinda (UTM: flat or curved from
// --max-error); the colour layers draped (ETOPO5's Blue Marble, Olinda's Landsat). Both cast
// from the same parameters (FrameParams.h); the tolerances are those of the GPU-vs-CPU tests:
// hit masks >= 99.5 %, hit positions within a cell of the hit's level >= 99.5 %, levels and steps
// equal >= 99 %, colours within 2/255 a channel >= 99 %. Also: what the CPU backend refuses, and
// `render --backend cpu` on the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "app/render/CpuCaster.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "clipmap/ColorLayer.h"
#include "geo/Error.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

struct Shot {
  const char* what;
  double col, row;     ///< fractions of the grid
  double altAboveTop;  ///< fraction of the store's span above its highest point
  double headingDeg, pitchDeg;
  double fovDeg = 50;
};

// Straight down, oblique, grazing, low inside the box, long range: the kinds of view the
// GPU-vs-reference tests use.
const Shot kShots[] = {
    {"straight down", 0.5, 0.5, 0.8, 0, -90},
    {"oblique from the south", 0.5, 0.95, 0.15, 0, -30},
    {"grazing near the horizon", 0.3, 0.7, 0.002, 60, -1.5},
    {"low, looking across", 0.45, 0.45, 0.0005, 135, -6},
    {"narrow field of view, long range", 0.1, 0.9, 0.05, 45, -8, 8},
    {"tile corner, diagonal", 0.25, 0.25, 0.05, 45, -45},
};

struct Agreement {
  long rays = 0, maskAgree = 0, bothHit = 0, posWithinCell = 0, levelEqual = 0, stepsEqual = 0, pixels = 0,
       colourClose = 0;
};

void compare(const render::Frame& gl, const render::Frame& cpu, Agreement& a) {
  ASSERT_EQ(gl.width, cpu.width);
  ASSERT_EQ(gl.height, cpu.height);
  const size_t n = size_t(gl.width) * size_t(gl.height);
  for (size_t i = 0; i < n; ++i) {
    ++a.rays;
    ++a.pixels;
    const bool hg = gl.info[4 * i + 2] > 0.5f, hc = cpu.info[4 * i + 2] > 0.5f;
    a.maskAgree += hg == hc ? 1 : 0;
    a.stepsEqual += gl.info[4 * i + 1] == cpu.info[4 * i + 1] ? 1 : 0;
    int worst = 0;
    for (int ch = 0; ch < 3; ++ch)
      worst = std::max(worst, std::abs(int(gl.rgba[4 * i + ch]) - int(cpu.rgba[4 * i + ch])));
    a.colourClose += worst <= 2 ? 1 : 0;
    if (!hg || !hc) continue;
    ++a.bothHit;
    const float level = gl.info[4 * i];
    a.levelEqual += level == cpu.info[4 * i] ? 1 : 0;
    const double cell = std::ldexp(1.0, int(level));
    a.posWithinCell +=
        std::abs(gl.hit[4 * i] - cpu.hit[4 * i]) <= cell && std::abs(gl.hit[4 * i + 1] - cpu.hit[4 * i + 1]) <= cell
            ? 1
            : 0;
  }
}

// The globe's own views (docs/GLOBE.md's kinds), for a global store: latitude, longitude, altitude
// above the ellipsoid (m), heading, pitch.
struct GlobeShot {
  const char* what;
  geo::CameraPose pose;
  double fovDeg = 50;
};
const GlobeShot kGlobeShots[] = {
    {"the whole globe from 2.5 earth radii", {20, 10, 1.6e7, 0, -90, 0}},
    {"over the north pole", {88.5, 30, 4.0e5, 180, -50, 0}},
    {"over the south pole", {-87, -60, 6.0e5, 0, -60, 0}},
    {"across the antimeridian, eastward, inside the box", {-17, 179.95, 3000, 90, -8, 0}},
    {"across the antimeridian, westward, inside the box", {-17, -179.95, 3000, 270, -8, 0}},
    {"a grazing horizon over the Himalaya", {28, 84, 9000, 80, -1, 0}, 30},
};

class CpuBackend : public test::GlSuite<::testing::TestWithParam<std::string>> {};

}  // namespace

TEST_P(CpuBackend, ImagesEqualTheGlBackendsWithinTheGpuVsCpuTolerances) {
  const std::string name = GetParam();
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  const double spanM = std::max(double(m.width) * g.metresPerColumn(), double(m.height) * g.metresPerRow());
  // The defaults (the knob at 1 px: lod auto, refine auto; earth auto, which is flat for a
  // geographic store here and flat or curved for Olinda), then the expert switches.
  std::vector<std::pair<std::string, render::RenderOptions>> settings;
  render::RenderOptions base;
  base.earth = g.crs().kind == geo::CrsKind::Geographic ? render::EarthModel::Flat : render::EarthModel::Auto;
  settings.push_back({"defaults", base});
  render::RenderOptions o = base;
  o.lod = render::LodMode::Paper;
  o.refine = render::RefineMode::None;
  settings.push_back({"paper, no refinement", o});
  o = base;
  o.lod = render::LodMode::Pixel;
  o.refine = render::RefineMode::Linear;
  o.mode = render::ViewMode::Steps;
  settings.push_back({"pixel, linear, steps view", o});
  o = base;
  o.lodTest = render::LodTest::Depth;
  o.maxErrorPx = 0.5;
  o.mode = render::ViewMode::LOpt;
  o.heightScale = 3;
  settings.push_back({"depth test, 0.5 px, l_opt view, height x3", o});
  o = base;
  o.refine = render::RefineMode::Bicubic;  // steps from the cell's size on screen
  settings.push_back({"bicubic, automatic steps", o});
  o.refineSteps = 8;
  o.lod = render::LodMode::Exact;
  settings.push_back({"bicubic, 8 steps, exact", o});
  o = base;
  o.earth = render::EarthModel::Globe;  // a projected store: the curved frame always
  o.lod = render::LodMode::Exact;
  if (g.crs().kind != geo::CrsKind::Geographic) settings.push_back({"curved, exact", o});
  // The colour layers draped (ETOPO5's Blue Marble, wrapping; Olinda's Landsat), at half opacity
  // over the colour map, and the l_tex view.
  const std::vector<std::string> layers = clipmap::listColorLayers(store.path());
  if (!layers.empty()) {
    o = base;
    o.mode = render::ViewMode::Textured;
    settings.push_back({"textured", o});
    o.mode = render::ViewMode::Split;
    o.refine = render::RefineMode::Linear;
    o.layers = render::parseLayers(layers[0] + ":0.5");
    settings.push_back({"split, half opacity, linear", o});
    o = base;
    o.mode = render::ViewMode::LTex;
    settings.push_back({"l_tex view", o});
  }
  // The same on the globe (a geographic store's default; it refines linear, not bicubic).
  const bool geographic = g.crs().kind == geo::CrsKind::Geographic;
  const size_t flatSettings = settings.size();
  if (geographic) {
    for (size_t k = 0; k < 3; ++k) {  // defaults; paper, none; pixel, linear, steps
      auto [what, ro] = settings[k];
      ro.earth = render::EarthModel::Globe;
      settings.push_back({"globe, " + what, ro});
    }
    o = settings[0].second;
    o.earth = render::EarthModel::Globe;
    o.lod = render::LodMode::Exact;
    o.maxErrorPx = 0.5;
    o.mode = render::ViewMode::LOpt;
    o.heightScale = 3;
    settings.push_back({"globe, exact, 0.5 px, l_opt view, height x3", o});
    if (!layers.empty()) {
      o = settings[0].second;
      o.earth = render::EarthModel::Globe;
      o.mode = render::ViewMode::Textured;
      settings.push_back({"globe, textured", o});
    }
  }
  const int w = 96, h = 64;
  for (size_t si = 0; si < settings.size(); ++si) {
    const auto& [what, ro] = settings[si];
    const bool onGlobe = si >= flatSettings;
    render::RayCaster gl(store, ro);
    render::CpuCaster cpu(store, ro, 2);
    Agreement a;
    for (const Shot& s : kShots) {
      const geo::LatLon ll = g.gridToGeo({s.col * double(m.width), s.row * double(m.height)});
      const geo::CameraPose pose{ll.latDeg,
                                 ll.lonDeg,
                                 m.hMaxM * ro.heightScale + s.altAboveTop * spanM,
                                 s.headingDeg + g.gridConvergenceDeg(ll),
                                 s.pitchDeg,
                                 0};
      const geo::Camera cam = geo::makeCamera(g, pose, s.fovDeg, w, h);
      ASSERT_EQ(gl.frameModel(cam), cpu.frameModel(cam));
      ASSERT_EQ(cpu.frameModel(cam) == render::FrameModel::Globe, onGlobe);
      compare(gl.render(cam), cpu.render(cam), a);
    }
    if (onGlobe && g.wrapColumns() > 0)
      for (const GlobeShot& s : kGlobeShots) {
        SCOPED_TRACE(s.what);
        const geo::Camera cam = geo::makeCamera(g, s.pose, s.fovDeg, w, h);
        ASSERT_EQ(cpu.frameModel(cam), render::FrameModel::Globe);
        compare(gl.render(cam), cpu.render(cam), a);
      }
    SCOPED_TRACE(name + ", " + what);
    std::printf("%s, %s: masks %.3f %%, positions %.3f %%, levels %.3f %%, steps %.3f %%, colours %.3f %%\n",
                name.c_str(), what.c_str(), 100.0 * double(a.maskAgree) / double(a.rays),
                100.0 * double(a.posWithinCell) / double(std::max(1L, a.bothHit)),
                100.0 * double(a.levelEqual) / double(std::max(1L, a.bothHit)),
                100.0 * double(a.stepsEqual) / double(a.rays), 100.0 * double(a.colourClose) / double(a.pixels));
    ASSERT_GT(a.bothHit, a.rays / 4);  // the shots see terrain
    EXPECT_GE(double(a.maskAgree) / double(a.rays), 0.995);
    EXPECT_GE(double(a.posWithinCell) / double(a.bothHit), 0.995);
    EXPECT_GE(double(a.levelEqual) / double(a.bothHit), 0.99);
    EXPECT_GE(double(a.stepsEqual) / double(a.rays), 0.99);
    EXPECT_GE(double(a.colourClose) / double(a.pixels), 0.99);
  }
}

INSTANTIATE_TEST_SUITE_P(RealStores, CpuBackend, ::testing::Values("etopo5", "srtm3", "olinda"));

TEST(CpuBackendRefuses, WhatItCannotCastWithOneLine) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  auto refusal = [&](render::RenderOptions ro) {
    try {
      render::CpuCaster c(store, ro, 1);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Globe;
  EXPECT_EQ(refusal(ro), "");  // the globe is cast
  ro = {};
  ro.mode = render::ViewMode::Textured;  // SRTM3 has no colour layer: as the GL backend says
  EXPECT_NE(refusal(ro).find("needs a colour layer, and this store has none"), std::string::npos) << refusal(ro);
  ro.layers = render::parseLayers("nosuch");
  EXPECT_NE(refusal(ro).find("--layers: 'nosuch' is not a colour layer of"), std::string::npos) << refusal(ro);
  ro = {};
  ro.traversal = render::Traversal::March;
  EXPECT_NE(refusal(ro).find("march"), std::string::npos);
  EXPECT_EQ(refusal({}), "");  // earth auto: the globe
  try {
    render::CpuCaster c(store, {}, 1, 1024);
    ADD_FAILURE() << "a 1 KiB memory limit was not refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("every level in memory takes"), std::string::npos) << e.what();
  }
}

TEST(CpuBackendCli, RenderWritesTheCpuBackendsImage) {
  test::TempDir d;
  const std::string store = "'" + test::storeDir() + "/srtm3.tcs'";
  test::CmdResult r =
      test::runTerracast("render " + store + " --backend cpu --threads 2 --size 64x36 -o a.png", d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("earth globe"), std::string::npos) << r.out;  // a geographic store's default
  EXPECT_NE(r.out.find("[CPU backend, 2 threads]"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(d / "a.png"));
  r = test::runTerracast("render " + store + " --backend cpu --earth flat --size 64x36 -o b.png", d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("earth flat"), std::string::npos) << r.out;
  r = test::runTerracast("render " + store + " --backend cpu --earth globe --refine bicubic --size 64x36 -o c.png",
                         d.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("--refine bicubic: the flat or curved frame only"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d / "c.png"));
  // A flight: each frame the CPU backend's still of that pose, byte for byte.
  std::ofstream(d / "f.csv") << "0,57.45,11.75,400,120,-12,0\n1,57.5,11.8,600,140,-20,0\n";
  r = test::runTerracast("render " + store + " --backend cpu --size 64x36 --flight f.csv --step 1 -o 'f_%d.png'",
                         d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("2 frames written (f_%d.png), CPU backend"), std::string::npos) << r.out;
  r = test::runTerracast("render " + store + " --backend cpu --size 64x36 --camera 57.5,11.8,600,140,-20 -o s1.png",
                         d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_GT(bytes(d / "f_1.png").size(), 300u);
  EXPECT_EQ(bytes(d / "f_1.png"), bytes(d / "s1.png"));
  r = test::runTerracast("render " + store + " --backend vulkan -o c.png", d.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("--backend: 'vulkan' is not a backend (valid: auto, gl, cpu)"), std::string::npos) << r.err;
  r = test::runTerracast("render " + store + " --backend gl --threads 2 -o c.png", d.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("--threads: the CPU backend's"), std::string::npos) << r.err;
}
