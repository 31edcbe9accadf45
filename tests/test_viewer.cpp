// The viewer (issue 6) under Xvfb (Mesa GLX): a command script drives `terracast view`, its
// screenshots are rendered again headless from their JSON sidecars and compared pixel by pixel;
// goto lands the target on the centre; bad input in the script is a message, never a crash.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>

#include "app/render/Sidecar.h"
#include "clipmap/Store.h"
#include "geo/Flight.h"
#include "geo/Globe.h"
#include "geo/Goto.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using namespace tc;

namespace {

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Max channel difference and the fraction of pixels differing by more than 2.
std::pair<int, double> compare(const std::string& a, const std::string& b) {
  OIIO::ImageBuf ia(a), ib(b);
  EXPECT_TRUE(ia.read(0, 0, true, OIIO::TypeDesc::UINT8)) << a;
  EXPECT_TRUE(ib.read(0, 0, true, OIIO::TypeDesc::UINT8)) << b;
  EXPECT_EQ(ia.spec().width, ib.spec().width);
  EXPECT_EQ(ia.spec().height, ib.spec().height);
  const size_t n = size_t(ia.spec().width) * size_t(ia.spec().height);
  std::vector<unsigned char> pa(n * 4), pb(n * 4);
  ia.get_pixels(ia.roi(), OIIO::TypeDesc::UINT8, pa.data());
  ib.get_pixels(ib.roi(), OIIO::TypeDesc::UINT8, pb.data());
  int mx = 0;
  size_t differing = 0;
  for (size_t i = 0; i < n; ++i) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(pa[4 * i + size_t(c)]) - int(pb[4 * i + size_t(c)])));
    mx = std::max(mx, d);
    differing += d > 2;
  }
  return {mx, double(differing) / double(n)};
}

}  // namespace

TEST(Viewer, ScriptedScreenshotsAreReproducedHeadlessAndGotoLandsOnTheCentre) {
  test::TempDir tmp;
  const std::string store = test::storeDir() + "/olinda.tcs";
  const std::string places[] = {"8°0'30\"S 34°52'30\"W", "25s 293500 9114500"};
  {
    std::ofstream s(tmp / "script.txt");
    s << "# two places, two modes\n"
      << "goto " << places[0] << " @ 3000\nmode textured\nframes 20\nscreenshot " << tmp / "a.png"
      << "\n"
      << "goto 91, 0\n"  // bad input: reported, the script goes on
      << "goto " << places[1] << " @ 1500\nmode split\nrefine linear\nframes 20\nscreenshot " << tmp / "b.png"
      << "\nquit\n";
  }
  const std::string log = tmp / "view.log";
  const int rc = sh(test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + store +
                    "' --size 320x180 --height-scale 5 --script '" + tmp / "script.txt" + "' > '" + log + "' 2>&1");
  std::ifstream lf(log);
  const std::string out((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 1) << out;  // the bad line makes the exit status non-zero, after finishing the script
  EXPECT_NE(out.find("script.txt: line 6: --goto: '91, 0' is not a position"), std::string::npos) << out;
  for (int k = 0; k < 2; ++k) {
    const std::string shot = tmp / (k == 0 ? "a.png" : "b.png");
    SCOPED_TRACE(shot);
    ASSERT_TRUE(fs::exists(shot)) << out;
    ASSERT_TRUE(fs::exists(shot + ".json"));
    ASSERT_EQ(sh(std::string(TC_TERRACAST) + " render --from-json '" + shot + ".json' -o '" + shot + ".again.png'"), 0);
    const auto [mx, frac] = compare(shot, shot + ".again.png");
    EXPECT_LE(mx, 8);
    EXPECT_LE(frac, 0.001);
    // The goto target on the centre of the screenshot's camera (within 0.5 px).
    const render::Sidecar sc = render::readSidecar(shot + ".json");
    const clipmap::Store st = clipmap::Store::open(store);
    const geo::Georef g = st.manifest().georef();
    const geo::LatLon ll = geo::parseGoto(places[k]);
    const glm::dvec2 gp = g.geoToGrid(ll);
    const float h = st.cellHeight(0, int64_t(gp.x), int64_t(gp.y));
    const geo::Camera cam = geo::makeCamera(g, sc.pose, sc.options.fovDeg, sc.options.width, sc.options.height);
    glm::dvec2 s;
    ASSERT_TRUE(cam.projectGrid({gp.x, gp.y, double(h) * sc.options.heightScale}, s));
    EXPECT_LT(std::abs(s.x - 0.5) * sc.options.width, 0.5);
    EXPECT_LT(std::abs(s.y - 0.5) * sc.options.height, 0.5);
    // ... seen from the script's "@ RANGE" metres away (in the local frame).
    const glm::dvec2 eye = g.geoToGrid({sc.pose.latDeg, sc.pose.lonDeg});
    const glm::dvec3 rel{(eye.x - gp.x) * g.metresPerColumn(), (gp.y - eye.y) * g.metresPerRow(),
                         sc.pose.altM - double(h) * sc.options.heightScale};
    EXPECT_NEAR(std::sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z), k == 0 ? 3000.0 : 1500.0, 0.5);
    EXPECT_EQ(render::toString(sc.options.mode), std::string(k == 0 ? "textured" : "split"));
  }
}

TEST(Viewer, BadStoreAndBadScriptAreOneLineErrors) {
  test::TempDir tmp;
  EXPECT_EQ(sh(std::string(TC_TERRACAST) + " view '" + tmp / "nope.tcs" + "' 2> '" + tmp / "e.txt" + "'"), 1);
  std::ifstream e(tmp / "e.txt");
  std::string line;
  std::getline(e, line);
  EXPECT_NE(line.find("nope.tcs: no such store"), std::string::npos) << line;
  EXPECT_EQ(sh(std::string(TC_TERRACAST) + " view '" + test::storeDir() + "/olinda.tcs' --script '" + tmp / "none.txt" +
               "' 2> '" + tmp / "e2.txt" + "'"),
            1);
  std::ifstream e2(tmp / "e2.txt");
  std::getline(e2, line);
  EXPECT_NE(line.find("none.txt: no such script"), std::string::npos) << line;
}

TEST(Viewer, AnimatedGotoRecordingAndPlayback) {
  // From the default view over ETOPO5 to Olinda's coordinates, animated along the geodesic and
  // recorded; when the animation is over the target is on the centre; the recorded flight plays
  // back to the same place.
  test::TempDir tmp;
  const std::string store = test::storeDir() + "/etopo5.tcs";
  {
    std::ofstream s(tmp / "fly.txt");
    s << "record " << tmp / "rec.csv"
      << "\nflyto -8.0084, -34.875 @ 300000\nframes 230\nrecord\nscreenshot " << tmp / "end.png"
      << "\nquit\n";
    std::ofstream p(tmp / "play.txt");
    p << "play " << tmp / "rec.csv"
      << "\nframes 230\nscreenshot " << tmp / "played.png"
      << "\nquit\n";
  }
  const std::string view = test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + store +
                           "' --size 120x72 --height-scale 20 --script ";
  ASSERT_EQ(sh(view + "'" + tmp / "fly.txt" + "' > /dev/null"), 0);
  const render::Sidecar end = render::readSidecar(tmp / "end.png.json");
  const clipmap::Store st = clipmap::Store::open(store);
  const geo::Georef g = st.manifest().georef();
  const glm::dvec2 gp = g.geoToGrid({-8.0084, -34.875});
  const float h = st.cellHeight(0, int64_t(gp.x), int64_t(gp.y));
  // ETOPO5 is geographic: the viewer is on the globe (--earth auto), and the target is the
  // ellipsoid point under the place at its scaled height.
  EXPECT_EQ(end.options.earth, render::EarthModel::Auto);
  const geo::GlobeCamera cam =
      geo::makeGlobeCamera(end.pose, end.options.fovDeg, end.options.width, end.options.height);
  glm::dvec2 s;
  ASSERT_TRUE(cam.project(geo::ecefFromGeodetic(-8.0084, -34.875, double(h) * 20), s));
  EXPECT_LT(std::abs(s.x - 0.5) * end.options.width, 0.5);
  EXPECT_LT(std::abs(s.y - 0.5) * end.options.height, 0.5);
  // The recording: a flight file that starts high over the globe, climbs no lower than the end,
  // and finishes where the animation did.
  const geo::Flight f = geo::Flight::load(tmp / "rec.csv");
  EXPECT_GE(f.keyframes().size(), 200u);
  EXPECT_GT(f.keyframes().front().pose.altM, 1e6);
  EXPECT_NEAR(f.keyframes().back().pose.latDeg, end.pose.latDeg, 1e-6);
  EXPECT_NEAR(f.keyframes().back().pose.lonDeg, end.pose.lonDeg, 1e-6);
  ASSERT_EQ(sh(view + "'" + tmp / "play.txt" + "' > /dev/null"), 0);
  const render::Sidecar played = render::readSidecar(tmp / "played.png.json");
  EXPECT_NEAR(played.pose.latDeg, end.pose.latDeg, 1e-6);
  EXPECT_NEAR(played.pose.lonDeg, end.pose.lonDeg, 1e-6);
  EXPECT_NEAR(played.pose.altM, end.pose.altM, 0.01);
}

TEST(Viewer, HudIsDrawnOverTheImageAndCanBeHidden) {
  test::TempDir tmp;
  {
    std::ofstream s(tmp / "hud.txt");
    s << "goto -8.0084, -34.875 @ 3000\nframes 40\nwindowshot " << tmp / "on.png"
      << "\nhud off\nframes 2\nwindowshot " << tmp / "off.png"
      << "\nquit\n";
  }
  ASSERT_EQ(sh(test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + test::storeDir() +
               "/olinda.tcs' --size 640x480 --height-scale 5 --script '" + tmp / "hud.txt" + "' > /dev/null 2>&1"),
            0);
  OIIO::ImageBuf on(tmp / "on.png"), off(tmp / "off.png");
  ASSERT_TRUE(on.read(0, 0, true, OIIO::TypeDesc::UINT8));
  ASSERT_TRUE(off.read(0, 0, true, OIIO::TypeDesc::UINT8));
  ASSERT_EQ(on.spec().width, 640);
  std::vector<unsigned char> a(640 * 480 * 4), b(a.size());
  on.get_pixels(on.roi(), OIIO::TypeDesc::UINT8, a.data());
  off.get_pixels(off.roi(), OIIO::TypeDesc::UINT8, b.data());
  // The HUD panel sits at the top left (about 270 x 250, its option sections closed); the bottom
  // right corner is the image alone in both.
  int hudDiff = 0, restDiff = 0, x1 = 0, y1 = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const size_t i = size_t(y * 640 + x) * 4;
      const bool differs = std::abs(int(a[i]) - int(b[i])) + std::abs(int(a[i + 1]) - int(b[i + 1])) > 8;
      if (x < 200 && y < 60) hudDiff += differs;
      if (x >= 520 && y >= 420) restDiff += differs;
      if (differs) x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
    }
  EXPECT_GT(hudDiff, 200 * 60 / 2);  // the panel's title, fps line and graph
  EXPECT_EQ(restDiff, 0);
  // At most a tenth of a 1280 x 720 window (the panel's size in pixels does not depend on the window's).
  EXPECT_LE(double(x1) * y1, 0.10 * 1280 * 720) << x1 << " x " << y1;
}

TEST(Viewer, HudAndMapFurnitureCoverAtMostATenthOfTheWindowAndWaitSettles) {
  // The default view: the compact panel and every piece of map furniture (legend, scale bar,
  // north arrow, cursor read-out), against the same view with neither. `wait` draws until the
  // view has settled; a wait too short for a flyto fails its line.
  test::TempDir tmp;
  {
    std::ofstream s(tmp / "cover.txt");
    s << "goto 57.70, 11.97 @ 8000\nwait\nwindowshot " << tmp / "on.png" << "\nhud off\nset furniture none\nwait\nwindowshot "
      << tmp / "off.png" << "\nquit\n";
    std::ofstream w(tmp / "wait.txt");
    w << "goto 57.70, 11.97 @ 8000\nflyto 57.6, 11.8 @ 20000\nwait 2\nwait\nquit\n";
  }
  const std::string log = tmp / "view.log";
  const std::string view = test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + test::storeDir() + "/srtm3.tcs'";
  ASSERT_EQ(sh(view + " --size 1280x720 --script '" + tmp / "cover.txt" + "' > '" + log + "' 2>&1"), 0);
  // A small window for the flyto (llvmpipe draws each of its frames).
  const int rc = sh(view + " --size 160x90 --script '" + tmp / "wait.txt" + "' > '" + log + "' 2>&1");
  std::ifstream lf(log);
  const std::string out((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  EXPECT_EQ(rc, 1) << out;  // the short wait's line failed
  EXPECT_NE(out.find("line 3: wait: not settled after 2 frames (0 tiles pending, still moving)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("wait: settled after"), std::string::npos) << out;
  const auto [mx, frac] = compare(tmp / "on.png", tmp / "off.png");
  EXPECT_GT(mx, 100);
  EXPECT_GT(frac, 0.02) << "panel and furniture drawn";
  EXPECT_LE(frac, 0.10) << "the HUD covers at most a tenth of the window";
  std::printf("HUD panel + map furniture cover %.1f %% of a 1280 x 720 window\n", 100 * frac);
}

// The measuring tool (M; the script's measure): two places picked under pixels on one row are
// joined on the ground by the yellow path, drawn through its profile's samples, and its lengths
// printed; nothing else of the image changes but the path, its dots and the measure window.
TEST(Viewer, TheMeasuringToolDrawsItsPathOnTheGround) {
  test::TempDir tmp;
  {
    std::ofstream s(tmp / "m.txt");
    s << "goto 57.70, 11.80 @ 8000\nhud off\nset furniture none\nwait\nwindowshot " << tmp / "off.png"
      << "\nmeasure pick 60 120\nmeasure pick 260 120\nframes 2\nwindowshot " << tmp / "on.png"
      << "\nquit\n";
  }
  const std::string log = tmp / "view.log";
  ASSERT_EQ(sh(test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + test::storeDir() +
               "/srtm3.tcs' --size 320x180 --script '" + tmp / "m.txt" + "' > '" + log + "' 2>&1"),
            0);
  std::ifstream lf(log);
  const std::string out((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  EXPECT_NE(out.find("measure: 2 places, "), std::string::npos) << out;
  EXPECT_NE(out.find(" along the ground"), std::string::npos) << out;
  OIIO::ImageBuf on(tmp / "on.png"), off(tmp / "off.png");
  ASSERT_TRUE(on.read(0, 0, true, OIIO::TypeDesc::UINT8));
  ASSERT_TRUE(off.read(0, 0, true, OIIO::TypeDesc::UINT8));
  const int w = 320, h = 180;
  std::vector<unsigned char> a(size_t(w * h * 4)), b(a.size());
  on.get_pixels(on.roi(), OIIO::TypeDesc::UINT8, a.data());
  off.get_pixels(off.roi(), OIIO::TypeDesc::UINT8, b.data());
  // Every column between the two places has a new yellow pixel within 3 rows of row 120.
  int columns = 0, elsewhere = 0;
  for (int x = 64; x < 256; ++x) {
    bool yellow = false;
    for (int y = 117; y <= 123; ++y) {
      const unsigned char *p = &a[size_t(y * w + x) * 4], *q = &b[size_t(y * w + x) * 4];
      yellow = yellow || (p[0] > 200 && p[1] > 170 && p[2] < 110 && q[2] != p[2]);  // new, and yellow
    }
    columns += yellow;
  }
  for (int y = 140; y < h; ++y)  // below the path and the window: the image alone
    for (int x = 0; x < w; ++x) elsewhere += a[size_t(y * w + x) * 4 + 1] != b[size_t(y * w + x) * 4 + 1];
  EXPECT_GE(columns, 185) << "of 192 columns";
  EXPECT_EQ(elsewhere, 0);
}

TEST(Viewer, ScriptSetAndGetGoThroughTheOptionsModel) {
  // Through the binary: `set` and `get`, a bad value's one-line error (the options model's), the
  // script going on, exit status 1 at the end; the screenshot carries the good value only.
  test::TempDir tmp;
  {
    std::ofstream s(tmp / "set.txt");
    s << "set lod-bias 1.5\nget lod-bias\nset lod-bias nan\nmode fancy\nset sun 300,30\nframes 2\nscreenshot "
      << tmp / "a.png"
      << "\nquit\n";
  }
  const std::string out = tmp / "out.txt", err = tmp / "err.txt";
  EXPECT_EQ(sh(test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + test::storeDir() +
               "/olinda.tcs' --size 96x64 --script '" + tmp / "set.txt" + "' > '" + out + "' 2> '" + err + "'"),
            1);
  std::ifstream o(out), e(err);
  const std::string stdoutText((std::istreambuf_iterator<char>(o)), {}),
      stderrText((std::istreambuf_iterator<char>(e)), {});
  EXPECT_NE(stdoutText.find("lod-bias=1.5\n"), std::string::npos) << stdoutText;
  const std::string script = tmp / "set.txt";
  EXPECT_NE(
      stderrText.find("terracast view: " + script + ": line 3: --lod-bias: 'nan' is not a number in -16..16 levels\n"),
      std::string::npos)
      << stderrText;
  EXPECT_NE(stderrText.find(
                "terracast view: " + script +
                ": line 4: --mode: 'fancy' is not one of colormap, textured, split, l_low, l_opt, l_tex, steps\n"),
            std::string::npos)
      << stderrText;
  const render::Sidecar sc = render::readSidecar(tmp / "a.png.json");
  EXPECT_EQ(sc.options.lodBias, 1.5);
  EXPECT_EQ(sc.options.sunAzimuthDeg, 300);
  EXPECT_EQ(render::toString(sc.options.mode), std::string("colormap"));
}

TEST(Viewer, FlyZoomAndOrbitKeepTheirPointsAndNeverGoBelowTheSurface) {
  test::TempDir tmp;
  const std::string store = test::storeDir() + "/olinda.tcs";
  {
    std::ofstream s(tmp / "nav.txt");
    s << "goto -8.0084, -34.875 @ 3000\nframes 30\nscreenshot " << tmp / "0.png"
      << "\nzoom 0.5\nframes 30\nscreenshot " << tmp / "1.png"      // towards the centre point
      << "\norbit 60 -10\nframes 30\nscreenshot " << tmp / "2.png"  // about the centre point
      << "\nfly 0 0 -1 30\nframes 2\nscreenshot " << tmp / "3.png"  // straight down for 30 s
      << "\nquit\n";
  }
  ASSERT_EQ(sh(test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + store +
               "' --size 160x120 --height-scale 5 --script '" + tmp / "nav.txt" + "' > /dev/null 2>&1"),
            0);
  const clipmap::Store st = clipmap::Store::open(store);
  const geo::Georef g = st.manifest().georef();
  const glm::dvec2 gp = g.geoToGrid({-8.0084, -34.875});
  const glm::dvec3 target{gp.x, gp.y, double(st.cellHeight(0, int64_t(gp.x), int64_t(gp.y))) * 5};
  auto centreOf = [&](const std::string& shot, glm::dvec2& s) {
    const render::Sidecar sc = render::readSidecar(tmp / shot);
    const geo::Camera cam = geo::makeCamera(g, sc.pose, sc.options.fovDeg, sc.options.width, sc.options.height);
    return cam.projectGrid(target, s);
  };
  glm::dvec2 s0, s1;
  ASSERT_TRUE(centreOf("0.png.json", s0));
  ASSERT_TRUE(centreOf("1.png.json", s1));
  // Zoom keeps the point under the cursor (the centre) where it was, twice as close.
  const render::Sidecar v0 = render::readSidecar(tmp / "0.png.json"), v1 = render::readSidecar(tmp / "1.png.json");
  EXPECT_LT(glm::length((s1 - s0) * glm::dvec2(160, 120)), 1.0);
  EXPECT_NEAR(v1.pose.altM - target.z, 0.5 * (v0.pose.altM - target.z), 0.05 * (v0.pose.altM - target.z));
  // Orbit turned the heading by 60 degrees and kept the pivot near the centre.
  const render::Sidecar v2 = render::readSidecar(tmp / "2.png.json");
  EXPECT_NEAR(std::remainder(v2.pose.headingDeg - v1.pose.headingDeg, 360.0), 60.0, 1.0);
  glm::dvec2 s2;
  ASSERT_TRUE(centreOf("2.png.json", s2));
  EXPECT_LT(glm::length((s2 - glm::dvec2(0.5)) * glm::dvec2(160, 120)), 2.0);
  // Flying down for 30 s ends above the ground, not under it.
  const render::Sidecar v3 = render::readSidecar(tmp / "3.png.json");
  const glm::dvec2 c3 = g.geoToGrid({v3.pose.latDeg, v3.pose.lonDeg});
  const float ground = st.cellHeight(0, int64_t(c3.x), int64_t(c3.y));
  EXPECT_GE(v3.pose.altM, double(ground) * 5);
  EXPECT_LT(v3.pose.altM, double(ground) * 5 + 20);  // it did come down to the surface
}

TEST(Viewer, SeveralStoresOnOneGlobe) {
  // ETOPO5 and SRTM3 together (render::StoreStack): the viewer composites both on the GPU each
  // frame; its screenshot (settled, read back) is reproduced headless from the sidecar, which
  // names both stores; the goto's ground and the cursor come from the finer store there.
  test::TempDir tmp;
  const std::string world = test::storeDir() + "/etopo5.tcs", city = test::storeDir() + "/srtm3.tcs";
  {
    std::ofstream s(tmp / "script.txt");
    s << "goto 57.7, 11.9 @ 30000\nhud off\nset furniture none\nframes 60\nwindowshot " << tmp / "w.png" << "\nscreenshot " << tmp / "a.png"
      << "\nquit\n";
  }
  const std::string log = tmp / "view.log";
  // The regional store first: the larger (the global one) still leads.
  const int rc = sh(test::xvfbRun(tmp) + std::string(TC_TERRACAST) + " view '" + city + "' '" + world +
                    "' --size 320x180 --script '" + tmp / "script.txt" + "' > '" + log + "' 2>&1");
  std::ifstream lf(log);
  const std::string out((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  ASSERT_EQ(rc, 0) << out;
  const std::string shot = tmp / "a.png";
  ASSERT_TRUE(fs::exists(shot + ".json")) << out;
  const render::Sidecar sc = render::readSidecar(shot + ".json");
  EXPECT_EQ(fs::path(sc.store).filename(), "etopo5.tcs");
  ASSERT_EQ(sc.more.size(), 1u);
  EXPECT_EQ(fs::path(sc.more[0]).filename(), "srtm3.tcs");
  ASSERT_EQ(sh(std::string(TC_TERRACAST) + " render --from-json '" + shot + ".json' -o '" + shot + ".again.png' --quiet"), 0);
  const auto [mx, frac] = compare(shot, shot + ".again.png");
  EXPECT_LE(mx, 8);
  EXPECT_LE(frac, 0.001);
  // The window as shown (each store stepped, composited on the GPU) is the settled screenshot.
  const auto [wmx, wfrac] = compare(tmp / "w.png", shot);
  EXPECT_LE(wfrac, 0.002) << "max difference " << wmx;
  // The goto's range from SRTM3's ground (its level-0 cell under the target), not ETOPO5's.
  const clipmap::Store st = clipmap::Store::open(city);
  const geo::Georef g = st.manifest().georef();
  const glm::dvec2 gp = g.geoToGrid({57.7, 11.9});
  const double h = double(st.cellHeight(0, int64_t(gp.x), int64_t(gp.y)));
  const glm::dvec3 eye = geo::ecefFromGeodetic(sc.pose.latDeg, sc.pose.lonDeg, sc.pose.altM);
  const glm::dvec3 target = geo::ecefFromGeodetic(57.7, 11.9, h);
  EXPECT_NEAR(glm::length(eye - target), 30000.0, 1.0);
}
