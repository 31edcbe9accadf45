// `terracast render`'s shading and placement options, through the binary's command line (the
// parser may change; the spellings stay), checked on the pixels and hit channels it writes:
// --shade off gives the colour map's own colours, --shade on the hillshade of the store's heights
// under the --sun given, --goto ... --range places the camera that far from the target.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>

#include "app/reference/CpuRayCaster.h"
#include "geo/Globe.h"
#include "layers/Colormap.h"
#include "tests/GpuSupport.h"
#include "tests/ImageSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

/// Renders the store with ARGS to out.png and out.exr in tmp; checks the renderer it names.
void renderTo(const test::TempDir& tmp, const std::string& store, const std::string& args, const std::string& out) {
  const test::CmdResult r =
      test::runTerracast("render '" + store + "' " + args + " -o " + out + ".png --exr " + out + ".exr", tmp.path());
  ASSERT_EQ(r.rc, 0) << args << ": " << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex("\\[(.*)\\]"))) << r.out;  // "... [GL_RENDERER]"
  const std::string bad = test::rendererMismatch(m[1]);
  EXPECT_TRUE(bad.empty()) << bad;
}

int srgb8(float linear) { return int(std::lround(layers::linearToSrgb(std::clamp(linear, 0.f, 1.f)) * 255)); }

struct Shading {
  double azDeg, elDeg;  // --sun
};

}  // namespace

// Straight down over the hills around Gothenburg, every pixel on a level-0 box (exact LOD): the
// colour of a hit is the colour map at its box's height, times ambient + (1 - ambient) * max(n.s, 0)
// when shaded, with n from the heights' central differences at the hit cell (the hillshade rule,
// shaders/shade.glsl) and s the sun at the given azimuth and elevation in the store's frame.
// On the globe (--earth auto: both stores are geographic) the east-west cell size is the hit's
// parallel's, N(phi) cos(phi) times the column's longitude span (at 62 N on ETOPO5 the flat
// frame's equator value is 2.1x too wide, and slopes facing east or west came out half as steep).
void expectHillshade(const std::string& storePath, const std::string& camera, double S) {
  test::TempDir tmp;
  const clipmap::Store store = clipmap::Store::open(storePath);
  const reference::HeightPyramid pyr(store);
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  const double ambient = 0.25;
  const layers::Colormap cm = layers::resolveColormap("default", m.hMaxM).fitted(std::nullopt, m.hMinM, m.hMaxM);
  const std::string common = "--camera " + camera + " --size 96x72 --lod exact --height-scale " + std::to_string(int(S)) +
                             " --ambient 0.25 ";
  auto metresPerColumn = [&](int64_t row) {
    const double a = geo::wgs84EquatorialRadiusM(), e2 = geo::wgs84EccentricitySq(), d = std::numbers::pi / 180;
    const double latN = std::min(90.0, g.transform().y0 + double(row) * g.transform().dy);
    const double latS = std::max(-90.0, latN + g.transform().dy);
    auto nCos = [&](double lat) { return a * std::cos(lat * d) / std::sqrt(1 - e2 * std::pow(std::sin(lat * d), 2)); };
    return 0.5 * (nCos(latN) + nCos(latS)) * g.transform().dx * d;
  };
  renderTo(tmp, storePath, common + "--shade off", "flat");
  const Shading suns[] = {{90, 30}, {270, 30}};  // east and west; neither is the default (315, 40)
  for (size_t k = 0; k < 2; ++k)
    renderTo(
        tmp, storePath,
        common + "--shade on --sun " + std::to_string(int(suns[k].azDeg)) + "," + std::to_string(int(suns[k].elDeg)),
        "sun" + std::to_string(k));
  if (::testing::Test::HasFailure()) return;
  const test::ExrChannels hit = test::readExr(tmp / "flat.exr");
  const test::Rgba8 flat = test::readRgba8(tmp / "flat.png");
  const test::Rgba8 lit[2] = {test::readRgba8(tmp / "sun0.png"), test::readRgba8(tmp / "sun1.png")};
  ASSERT_EQ(flat.width, 96);
  int hits = 0, flatOk = 0, litOk[2] = {0, 0}, sunsDiffer = 0, sloped = 0, brighterTowardsTheSun = 0;
  for (int y = 0; y < 72; ++y)
    for (int x = 0; x < 96; ++x) {
      if (std::isnan(hit.at("col", x, y))) continue;
      ++hits;
      const int64_t cx = int64_t(std::floor(hit.at("col", x, y))), cy = int64_t(std::floor(hit.at("row", x, y)));
      const float hc = pyr.at(0, cx, cy);
      auto nb = [&](int64_t dx, int64_t dy) {
        const float v = pyr.at(0, cx + dx, cy + dy);
        return double(std::isnan(v) ? hc : v) * S;
      };
      const double gx = (nb(1, 0) - nb(-1, 0)) / (2 * metresPerColumn(cy));
      const double gy = (nb(0, -1) - nb(0, 1)) / (2 * g.metresPerRow());  // row - 1 is north
      const double len = std::sqrt(gx * gx + gy * gy + 1);
      const double n[3] = {-gx / len, -gy / len, 1 / len};
      const layers::Rgb albedo = cm.linearAt(hc);
      bool ok = true;
      for (int c = 0; c < 3; ++c) ok = ok && std::abs(flat.at(x, y)[c] - srgb8(albedo[size_t(c)])) <= 1;
      flatOk += ok;
      int want[2][3];
      for (size_t k = 0; k < 2; ++k) {
        const double az = suns[k].azDeg * std::numbers::pi / 180, el = suns[k].elDeg * std::numbers::pi / 180;
        const double lambert = std::max(
            n[0] * std::sin(az) * std::cos(el) + n[1] * std::cos(az) * std::cos(el) + n[2] * std::sin(el), 0.0);
        ok = true;
        for (int c = 0; c < 3; ++c) {
          want[k][c] = srgb8(float(albedo[size_t(c)] * (ambient + (1 - ambient) * lambert)));
          ok = ok && std::abs(lit[k].at(x, y)[c] - want[k][c]) <= 2;
        }
        litOk[k] += ok;
      }
      sunsDiffer += std::abs(want[0][1] - want[1][1]) > 4;
      if (std::abs(n[0]) > 0.05) {  // a slope facing east is brighter under the eastern sun, and so on
        ++sloped;
        brighterTowardsTheSun += (lit[0].at(x, y)[1] > lit[1].at(x, y)[1]) == (n[0] > 0);
      }
    }
  ASSERT_GT(hits, 96 * 72 / 2);  // (SRTM voids in the west are nodata: sky)
  EXPECT_GE(double(flatOk) / hits, 0.97) << flatOk << " of " << hits << " unshaded pixels are the colour map's";
  for (size_t k = 0; k < 2; ++k)
    EXPECT_GE(double(litOk[k]) / hits, 0.97) << litOk[k] << " of " << hits << " pixels shaded for sun " << k;
  EXPECT_GT(sunsDiffer, hits / 5);  // the two suns really light the view differently
  EXPECT_GT(sloped, hits / 10);
  EXPECT_GE(double(brighterTowardsTheSun) / sloped, 0.95) << brighterTowardsTheSun << " of " << sloped;
}

TEST(RenderOptions, ShadeAndSunGiveTheHillshadeOfTheStoresHeights) {
  expectHillshade(test::storeDir() + "/srtm3.tcs", "57.68,11.93,9000,0,-90", 3);
}

TEST(RenderOptions, OnTheGlobeTheHillshadeUsesTheParallelsCellSize) {
  // ETOPO5 over the Norwegian mountains, 62 N: 4.4 km per column there, 9.3 km at the equator.
  expectHillshade(test::storeDir() + "/etopo5.tcs", "62,8,700000,0,-90", 20);
}

// Over the flat sea west of Gothenburg, --goto P --range R at pitch -45: the centre ray meets the
// target R metres away, and every ray's distance to the sea grows with R (a plane seen from
// proportionally further away).
TEST(RenderOptions, GotoRangePlacesTheCameraThatFarFromTheTarget) {
  test::TempDir tmp;
  const std::string storePath = test::storeDir() + "/srtm3.tcs";
  const double ranges[] = {1500, 5000};
  for (const double r : ranges)
    renderTo(tmp, storePath,
             "--goto '57.45, 11.55' --range " + std::to_string(int(r)) + " --pitch -45 --size 65x49 --lod exact",
             "r" + std::to_string(int(r)));
  if (HasFailure()) return;
  const test::ExrChannels near = test::readExr(tmp / "r1500.exr"), far = test::readExr(tmp / "r5000.exr");
  EXPECT_NEAR(near.at("distance", 32, 24), 1500, 1500 * 0.002);
  EXPECT_NEAR(far.at("distance", 32, 24), 5000, 5000 * 0.002);
  EXPECT_NEAR(near.at("height", 32, 24), 0, 0.5);  // the sea
  int both = 0, proportional = 0;
  for (int y = 0; y < 49; ++y)
    for (int x = 0; x < 65; ++x) {
      const float a = near.at("distance", x, y), b = far.at("distance", x, y);
      if (std::isnan(a) || std::isnan(b)) continue;
      ++both;
      proportional += std::abs(b / a - 5000.0 / 1500.0) < 0.01 * 5000.0 / 1500.0;
    }
  EXPECT_GT(both, 65 * 49 / 2);
  EXPECT_GE(double(proportional) / both, 0.95) << proportional << " of " << both;
}

// Without a camera `render` shows the overview: for ETOPO5 (geographic: --earth auto is the
// globe) the whole disc straight down on 20 N 0 E with sky in the corners; the summary line says
// which earth model was used. --camera with --goto is one line, exit 1.
TEST(RenderOptions, WithoutACameraAGlobalStoreIsTheWholeGlobe) {
  test::TempDir tmp;
  const std::string storePath = test::storeDir() + "/etopo5.tcs";
  test::CmdResult r = test::runTerracast(
      "render '" + storePath + "' --size 65x37 -o o.png --exr o.exr --sidecar", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("o.png: 65x37, earth globe, "), std::string::npos) << r.out;
  const test::ExrChannels e = test::readExr(tmp / "o.exr");
  for (int x : {0, 64})
    for (int y : {0, 36}) EXPECT_TRUE(std::isnan(e.at("distance", x, y))) << x << "," << y << ": sky";
  EXPECT_NEAR(e.at("lat", 32, 18), 20, 0.5);
  EXPECT_NEAR(e.at("lon", 32, 18), 0, 0.5);
  int hits = 0;
  for (int y = 0; y < 37; ++y) hits += !std::isnan(e.at("distance", 32, y));
  EXPECT_GT(hits, 30);  // the disc fills ~90 % of the height
  r = test::runTerracast("render '" + storePath + "' --size 16x16 --earth flat -o f.png", tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("f.png: 16x16, earth flat, "), std::string::npos) << r.out;
  r = test::runTerracast("render '" + storePath + "' --camera 0,0,1e6,0,-90 --goto 10,10 -o g.png", tmp.path());
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("give --camera or --goto, not both"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}
