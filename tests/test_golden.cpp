// Golden images rendered on Mesa llvmpipe, compared with tolerances kept beside them
// (tests/golden/tolerances.txt: name max_channel_diff mean_channel_diff max_differing_fraction).
// TC_UPDATE_GOLDEN=1 rewrites the goldens. On failure the actual image and a diff image are
// written to the build tree (golden-out/). Also checks the EXR channels of a render.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "app/render/EglContext.h"
#include "app/render/ImageFiles.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Error.h"
#include "layers/Colormap.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

struct Golden {
  std::string name, store;
  geo::CameraPose pose;
  double heightScale;
  render::LodMode lod;
  render::ViewMode mode = render::ViewMode::Colormap;
  std::string colormap = "default";
  int activeTiles = 0;  // > 0: only an active area resident, so l_low varies
  bool shade = true;
  render::RefineMode refine = render::RefineMode::None;  // the goldens before issue 14 are unrefined
};

const Golden kGoldens[] = {
    {"etopo5_india_down", "etopo5", {20, 80, 3500000, 0, -90, 0}, 1, render::LodMode::Paper},
    {"etopo5_himalaya_oblique", "etopo5", {18, 86, 900000, 0, -22, 0}, 20, render::LodMode::Paper},
    {"etopo5_alps_exact", "etopo5", {40, 9, 500000, 10, -25, 0}, 20, render::LodMode::Exact},
    {"srtm3_gothenburg", "srtm3", {57.55, 11.70, 6000, 30, -30, 0}, 3, render::LodMode::Paper},
    {"olinda_oblique", "olinda", {-8.07, -34.87, 2500, 0, -35, 0}, 5, render::LodMode::Pixel},
    // Issue 14: the defaults (lod and refine auto, --max-error 1): a close-up refined, smooth.
    {"olinda_close_default", "olinda", {-8.02, -34.90, 300, 45, -10, 0}, 5, render::LodMode::Auto,
     render::ViewMode::Colormap, "default", 0, true, render::RefineMode::Auto},
    {"srtm3_gothenburg_default", "srtm3", {57.55, 11.70, 6000, 30, -30, 0}, 3, render::LodMode::Auto,
     render::ViewMode::Colormap, "default", 0, true, render::RefineMode::Auto},
    // Issue 4: GMT tables (RGB with a hard hinge, HSV, unshaded) and the LOD and steps views.
    {"etopo5_himalaya_globe_cpt",
     "etopo5",
     {18, 86, 900000, 0, -22, 0},
     20,
     render::LodMode::Paper,
     render::ViewMode::Colormap,
     "globe"},
    {"srtm3_topo_cpt_flat",
     "srtm3",
     {57.55, 11.70, 6000, 30, -30, 0},
     3,
     render::LodMode::Paper,
     render::ViewMode::Colormap,
     "topo",
     0,
     false},
    {"etopo5_himalaya_l_low",
     "etopo5",
     {18, 86, 900000, 0, -22, 0},
     20,
     render::LodMode::Paper,
     render::ViewMode::LLow,
     "default",
     2},
    {"etopo5_himalaya_l_opt",
     "etopo5",
     {18, 86, 900000, 0, -22, 0},
     20,
     render::LodMode::Paper,
     render::ViewMode::LOpt},
    {"etopo5_himalaya_steps",
     "etopo5",
     {18, 86, 900000, 0, -22, 0},
     20,
     render::LodMode::Paper,
     render::ViewMode::Steps},
    // Colour layers: Blue Marble on ETOPO5, Landsat 7 on Olinda; split and the l_tex view.
    // clang-format off
    {"etopo5_himalaya_textured", "etopo5", {18, 86, 900000, 0, -22, 0}, 20, render::LodMode::Paper, render::ViewMode::Textured},
    {"etopo5_india_split", "etopo5", {20, 80, 3500000, 0, -90, 0}, 1, render::LodMode::Paper, render::ViewMode::Split},
    {"olinda_textured", "olinda", {-8.07, -34.87, 2500, 0, -35, 0}, 5, render::LodMode::Pixel, render::ViewMode::Textured},
    {"olinda_l_tex", "olinda", {-8.07, -34.87, 2500, 0, -35, 0}, 5, render::LodMode::Pixel, render::ViewMode::LTex},
    // clang-format on
};

struct Tolerance {
  double maxDiff = 0, meanDiff = 0, maxFraction = 0;
};

std::map<std::string, Tolerance> readTolerances() {
  std::map<std::string, Tolerance> t;
  std::ifstream f(std::string(TC_SOURCE_DIR) + "/tests/golden/tolerances.txt");
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name;
    Tolerance tol;
    ls >> name >> tol.maxDiff >> tol.meanDiff >> tol.maxFraction;
    t[name] = tol;
  }
  return t;
}

class Goldens : public test::GlSuite<> {};

}  // namespace

TEST_F(Goldens, RenderedViewsMatchTheirGoldens) {
  const auto tolerances = readTolerances();
  const bool update = std::getenv("TC_UPDATE_GOLDEN") != nullptr;
  const std::string outDir = std::filesystem::current_path().string() + "/golden-out";
  std::filesystem::create_directories(outDir);
  for (const Golden& gd : kGoldens) {
    SCOPED_TRACE(gd.name);
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + gd.store + ".tcs");
    render::RenderOptions ro;
    ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    ro.lod = gd.lod;
    ro.heightScale = gd.heightScale;
    ro.mode = gd.mode;
    ro.colormap = gd.colormap;
    ro.activeTiles = gd.activeTiles;
    ro.shade = gd.shade;
    ro.refine = gd.refine;
    render::RayCaster caster(store, ro);
    const geo::Camera cam = geo::makeCamera(store.manifest().georef(), gd.pose, 50, 240, 135);
    const render::Frame f = caster.render(cam);
    const std::string goldenPath = std::string(TC_SOURCE_DIR) + "/tests/golden/" + gd.name + ".png";
    if (update) {
      render::writePng(goldenPath, f);
      continue;
    }
    ASSERT_TRUE(tolerances.count(gd.name)) << "no tolerance for " << gd.name;
    const Tolerance tol = tolerances.at(gd.name);
    OIIO::ImageBuf golden(goldenPath);
    ASSERT_TRUE(golden.read(0, 0, true, OIIO::TypeDesc::UINT8)) << golden.geterror();
    ASSERT_EQ(golden.spec().width, f.width);
    ASSERT_EQ(golden.spec().height, f.height);
    std::vector<unsigned char> g(size_t(f.width) * size_t(f.height) * 4);
    golden.get_pixels(golden.roi(), OIIO::TypeDesc::UINT8, g.data());
    double maxDiff = 0, sum = 0;
    size_t differing = 0;
    std::vector<unsigned char> diff(g.size(), 255);
    for (size_t i = 0; i < g.size(); i += 4) {
      int px = 0;
      for (int c = 0; c < 3; ++c) {
        const int d = std::abs(int(g[i + size_t(c)]) - int(f.rgba[i + size_t(c)]));
        maxDiff = std::max(maxDiff, double(d));
        sum += d;
        px = std::max(px, d);
        diff[i + size_t(c)] = (unsigned char)std::min(255, d * 8);
      }
      differing += px > 2 ? 1 : 0;
    }
    const double mean = sum / double(g.size() / 4 * 3), frac = double(differing) / double(g.size() / 4);
    const bool ok = maxDiff <= tol.maxDiff && mean <= tol.meanDiff && frac <= tol.maxFraction;
    std::printf("  %-26s max %3.0f mean %.4f differing %.5f\n", gd.name.c_str(), maxDiff, mean, frac);
    if (!ok) {
      render::writePng(outDir + "/" + gd.name + ".actual.png", f);
      render::Frame d = f;
      d.rgba = diff;
      render::writePng(outDir + "/" + gd.name + ".diff.png", d);
    }
    EXPECT_TRUE(ok) << "max " << maxDiff << " (<= " << tol.maxDiff << "), mean " << mean << " (<= " << tol.meanDiff
                    << "), differing " << frac << " (<= " << tol.maxFraction << "); see " << outDir;
  }
}

// Unshaded, a hit pixel's colour is the colour map at the hit's height: the shader's slice search
// and interpolation against layers::Colormap on the CPU, for an RGB and an HSV GMT table.
TEST_F(Goldens, UnshadedColoursAreTheColourMapAtTheHitHeight) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  for (const char* table : {"etopo1", "topo"}) {
    SCOPED_TRACE(table);
    render::RenderOptions ro;
    ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    ro.colormap = table;
    ro.shade = false;
    ro.lod = render::LodMode::Exact;
    render::RayCaster caster(store, ro);
    const layers::Colormap cm = layers::resolveColormap(table, store.manifest().hMaxM)
                                    .fitted(std::nullopt, store.manifest().hMinM, store.manifest().hMaxM);
    const geo::Camera cam = geo::makeCamera(store.manifest().georef(), {10, 60, 4000000, 0, -90, 0}, 50, 96, 64);
    const render::Frame f = caster.render(cam);
    int hits = 0, same = 0;
    for (size_t i = 0; i < size_t(f.width * f.height); ++i) {
      if (std::isnan(f.hit[4 * i])) continue;
      ++hits;
      const layers::Rgb want = cm.linearAt(f.hit[4 * i + 2]);
      bool ok = true;
      for (int c = 0; c < 3; ++c)
        ok = ok && std::abs(int(f.rgba[4 * i + size_t(c)]) -
                            int(std::lround(layers::linearToSrgb(want[size_t(c)]) * 255))) <= 1;
      same += ok;
    }
    EXPECT_GT(hits, 96 * 64 / 2);
    EXPECT_GE(double(same) / hits, 0.99) << same << " of " << hits;
  }
}

// An OCIO config of our own: the shader's display transform (OCIO's GLSL, with a 1D LUT texture
// for one display, analytic for the other) against OCIO's CPU processor at the hit height.
TEST_F(Goldens, OcioDisplayTransformsMatchTheCpuProcessor) {
  test::TempDir tmp;
  {
    std::ofstream lut(tmp / "curve.spi1d");
    lut << "Version 1\nFrom 0.0 1.0\nLength 64\nComponents 1\n{\n";
    for (int i = 0; i < 64; ++i) lut << std::pow(i / 63.0, 0.35) << "\n";  // a steep film-like curve
    lut << "}\n";
    std::ofstream cfg(tmp / "config.ocio");
    cfg << "ocio_profile_version: 2\nsearch_path: \".\"\nroles:\n  scene_linear: linear\n  default: linear\n"
           "displays:\n  gamma22:\n    - !<View> {name: Raw, colorspace: g22}\n"
           "  lut:\n    - !<View> {name: Film, colorspace: lutted}\n"
           "active_displays: []\nactive_views: []\ncolorspaces:\n"
           "  - !<ColorSpace>\n    name: linear\n"
           "  - !<ColorSpace>\n    name: g22\n"
           "    from_scene_reference: !<ExponentTransform> {value: [2.2, 2.2, 2.2, 1], direction: inverse}\n"
           "  - !<ColorSpace>\n    name: lutted\n"
           "    from_scene_reference: !<FileTransform> {src: curve.spi1d, interpolation: linear}\n";
  }
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  for (const char* display : {"gamma22", "lut"}) {
    SCOPED_TRACE(display);
    render::RenderOptions ro;
    ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
    ro.shade = false;
    ro.lod = render::LodMode::Exact;
    ro.display.config = tmp / "config.ocio";
    ro.display.display = display;
    render::RayCaster caster(store, ro);
    EXPECT_NE(caster.display().describe().find(std::string(display) + " / "), std::string::npos);
    const layers::Colormap cm = layers::resolveColormap("default", store.manifest().hMaxM);
    const geo::Camera cam = geo::makeCamera(store.manifest().georef(), {10, 60, 4000000, 0, -90, 0}, 50, 96, 64);
    const render::Frame f = caster.render(cam);
    int hits = 0, same = 0, differsFromSrgb = 0;
    for (size_t i = 0; i < size_t(f.width * f.height); ++i) {
      if (std::isnan(f.hit[4 * i])) continue;
      ++hits;
      const layers::Rgb lin = cm.linearAt(f.hit[4 * i + 2]);
      const std::array<float, 3> want = caster.display().applyCpu(lin);
      bool ok = true;
      for (int c = 0; c < 3; ++c) {
        const int w = int(std::lround(std::clamp(want[size_t(c)], 0.f, 1.f) * 255));
        ok = ok && std::abs(int(f.rgba[4 * i + size_t(c)]) - w) <= 2;
        differsFromSrgb += std::abs(w - int(std::lround(layers::linearToSrgb(lin[size_t(c)]) * 255))) > 4;
      }
      same += ok;
    }
    EXPECT_GT(hits, 96 * 64 / 2);
    EXPECT_GE(double(same) / hits, 0.99) << same << " of " << hits;
    EXPECT_GT(differsFromSrgb, hits / 10);  // the transform really is not the default sRGB
  }
  // A config that does not exist, and a display it lacks: one clear error.
  render::RenderOptions bad;
  bad.display.config = tmp / "nope.ocio";
  EXPECT_THROW(render::RayCaster(store, bad), Error);
  bad.display.config = tmp / "config.ocio";
  bad.display.display = "cinema";
  try {
    render::RayCaster c(store, bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("config.ocio: no display 'cinema'"), std::string::npos) << e.what();
  }
}

TEST_F(Goldens, ExrChannelsAreConsistent) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const geo::Georef g = store.manifest().georef();
  render::RenderOptions ro;
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.heightScale = 20;
  render::RayCaster caster(store, ro);
  // Looking over the Himalaya towards the horizon: ground and sky in one frame.
  const geo::Camera cam = geo::makeCamera(g, {18, 86, 900000, 0, -22, 0}, 50, 64, 48);
  const render::Frame f = caster.render(cam);
  test::TempDir tmp;
  render::writeExr(tmp / "hit.exr", f, g);
  auto in = OIIO::ImageInput::open(tmp / "hit.exr");
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& s = in->spec();
  const std::vector<std::string> want = {"lat", "lon", "height", "col", "row", "distance", "level", "steps"};
  ASSERT_EQ(s.nchannels, 8);
  // OpenEXR keeps channels sorted by name: find each by name.
  std::vector<int> at;
  for (const std::string& n : want) {
    const auto it = std::find(s.channelnames.begin(), s.channelnames.end(), n);
    ASSERT_NE(it, s.channelnames.end()) << "no channel " << n;
    at.push_back(int(it - s.channelnames.begin()));
  }
  std::vector<float> raw(size_t(s.width) * size_t(s.height) * 8);
  ASSERT_TRUE(in->read_image(0, 0, 0, 8, OIIO::TypeDesc::FLOAT, raw.data()));
  int hits = 0, misses = 0;
  for (int i = 0; i < s.width * s.height; ++i) {
    float p[8];
    for (int c = 0; c < 8; ++c) p[c] = raw[size_t(i) * 8 + size_t(at[size_t(c)])];
    EXPECT_GE(p[7], 0);  // steps always written
    if (std::isnan(p[0])) {
      ++misses;
      for (int c = 0; c < 7; ++c) EXPECT_TRUE(std::isnan(p[c]));
      continue;
    }
    ++hits;
    const geo::LatLon ll = g.gridToGeo({double(p[3]), double(p[4])});
    EXPECT_NEAR(p[0], ll.latDeg, 1e-4);
    EXPECT_NEAR(p[1], ll.lonDeg, 1e-4);
    // distance = |hit - camera| in the local frame (metres).
    const double dx = (double(p[3]) - cam.posGrid.x) * cam.metresPerColumn;
    const double dy = (double(p[4]) - cam.posGrid.y) * cam.metresPerRow;
    const double dz = double(p[2]) * ro.heightScale - cam.posGrid.z;
    EXPECT_NEAR(p[5], std::sqrt(dx * dx + dy * dy + dz * dz), 1e-4 * p[5] + 1);
    EXPECT_GE(p[2], store.manifest().hMinM - 1);
    EXPECT_LE(p[2], store.manifest().hMaxM + 1);
    EXPECT_GE(p[6], 0);
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 100);  // the sky above the horizon
}
