// The one accuracy knob (issue 14): --max-error PX decides the stop level, the refinement and its
// steps per ray. On the real stores: a higher max-error never costs more steps per ray; the
// default's silhouettes lie within half a pixel of the dense reference (the exact crossing of
// the bilinear level-0 surface, CPU in double); max-error 0 is exact mode with linear
// refinement, pixel for pixel; auto refinement refines exactly the hits on cells larger than
// max-error on screen, as the independent CPU reference decides; and the silhouette metric
// itself measures what it says.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "app/bench/BenchViewSet.h"
#include "app/bench/RefineQuality.h"
#include "app/reference/CpuRayCaster.h"
#include "app/render/RayCaster.h"
#include "geo/Error.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

constexpr int kW = 240, kH = 135;

std::vector<bench::View> viewsOf(const std::string& name, const geo::Georef& g) {
  return bench::loadViews(std::string(TC_SOURCE_DIR) + "/assets/bench/views_" + name + ".csv", g);
}

double meanSteps(const render::Frame& f) {
  double s = 0;
  for (size_t i = 0; i < size_t(f.width) * size_t(f.height); ++i) s += f.info[4 * i + 1];
  return s / double(f.width * f.height);
}

render::RenderOptions flatDefaults(double heightScale) {
  render::RenderOptions o;  // lod auto, refine auto, max-error 1: the defaults
  o.earth = render::EarthModel::Flat;  // the flat frame, as the dense reference
  o.heightScale = heightScale;
  return o;
}

/// A mask of w x h with the pixels left of column x(row) set.
std::vector<uint8_t> leftOf(int w, int h, const std::function<double(int)>& x) {
  std::vector<uint8_t> m(size_t(w) * size_t(h));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) m[size_t(r) * size_t(w) + size_t(c)] = c < x(r);
  return m;
}

/// Equal value for value, NaN equal to NaN (a miss).
bool sameFloats(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

class Accuracy : public test::GlSuite<> {};

}  // namespace

TEST(Silhouette, DistancesBetweenMaskEdgesInPixels) {
  const int w = 64, h = 48;
  const auto ref = leftOf(w, h, [](int) { return 30.0; });
  EXPECT_EQ(bench::silhouetteError(ref, ref, w, h).meanPx, 0);
  // The edge moved by 3 columns: every silhouette pixel 3 px from the other's.
  const bench::SilhouetteError s3 = bench::silhouetteError(ref, leftOf(w, h, [](int) { return 33.0; }), w, h);
  EXPECT_NEAR(s3.meanPx, 3.0, 1e-9);
  EXPECT_NEAR(s3.maxPx, 3.0, 1e-9);
  EXPECT_EQ(s3.pixels, 2 * h);
  // One row in four moved by one column: a quarter of a pixel on average, 1 at most.
  const bench::SilhouetteError q = bench::silhouetteError(ref, leftOf(w, h, [](int r) { return r % 4 ? 30.0 : 31.0; }), w, h);
  EXPECT_GT(q.meanPx, 0.2);
  EXPECT_LT(q.meanPx, 0.5);
  EXPECT_NEAR(q.maxPx, 1.0, 1e-9);
  // A diagonal edge against a vertical one: the Euclidean distance, not the row's offset alone.
  const auto diag = leftOf(w, h, [](int r) { return 10.0 + r; });
  const bench::SilhouetteError d = bench::silhouetteError(ref, diag, w, h);
  EXPECT_GT(d.maxPx, 10);
  EXPECT_LT(d.maxPx, 40);
  // Nothing hit in either: no error; a silhouette against none: the diagonal.
  const std::vector<uint8_t> none(size_t(w) * size_t(h), 0);
  EXPECT_EQ(bench::silhouetteError(none, none, w, h).meanPx, 0);
  EXPECT_NEAR(bench::silhouetteError(ref, none, w, h).meanPx, std::hypot(w, h), 1e-9);
}

TEST_F(Accuracy, AHigherMaxErrorNeverGivesMoreStepsPerRay) {
  const double errors[] = {0, 0.5, 1, 2, 4, 16};
  for (const char* name : {"olinda", "srtm3", "etopo5"}) {
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
    const geo::Georef g = store.manifest().georef();
    // In a fixed frame: flat, and the globe (UTM's Olinda: curved). With --earth auto the knob
    // also switches a projected store between the flat and the curved frame, another geometry.
    for (const render::EarthModel earth : {render::EarthModel::Flat, render::EarthModel::Globe}) {
      render::RayCaster caster(store, flatDefaults(1));
      for (const bench::View& v : viewsOf(name, g)) {
        SCOPED_TRACE(std::string(name) + " " + v.name + (earth == render::EarthModel::Flat ? " flat" : " globe"));
        const geo::Camera cam = geo::makeCamera(g, v.pose, 50, 160, 90);
        double prev = 1e300;
        std::vector<float> prevSteps;
        std::vector<double> levels;  // mean hit level per max-error
        for (double e : errors) {
          render::RenderOptions o = flatDefaults(v.heightScale);
          o.earth = earth;
          o.maxErrorPx = e;
          caster.setOptions(o);
          const render::Frame f = caster.render(cam);
          const double s = meanSteps(f);
          EXPECT_LE(s, prev + 1e-9) << "max-error " << e;
          // Per ray: more steps at the higher max-error in at most 0.2 % of the rays.
          if (!prevSteps.empty()) {
            int more = 0;
            for (size_t i = 0; i < prevSteps.size(); ++i) more += f.info[4 * i + 1] > prevSteps[i];
            EXPECT_LE(more, int(0.002 * double(prevSteps.size()))) << "max-error " << e;
          }
          prevSteps.resize(size_t(cam.width) * size_t(cam.height));
          for (size_t i = 0; i < prevSteps.size(); ++i) prevSteps[i] = f.info[4 * i + 1];
          prev = s;
          double lsum = 0, hits = 0;
          for (size_t i = 0; i < prevSteps.size(); ++i)
            if (f.info[4 * i + 2] > 0.5f) {
              lsum += f.info[4 * i];
              ++hits;
            }
          levels.push_back(hits > 0 ? lsum / hits : 0);
        }
        // On the multi-level stores, flat: the knob moves where rays stop (coarser at 16 px than at 1).
        const bool multiLevel = std::string(name) != "olinda" && v.name.find("down") == std::string::npos;
        if (multiLevel && earth == render::EarthModel::Flat) {
          EXPECT_GT(levels.back(), levels[2] + 0.05) << "mean hit level at 16 px against 1 px";
        }
      }
    }
  }
}

TEST_F(Accuracy, TheDefaultIsWithinHalfAPixelOfTheDenseReference) {
  for (const char* name : {"olinda", "srtm3", "etopo5"}) {
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
    const geo::Georef g = store.manifest().georef();
    const reference::HeightPyramid pyr(store);
    render::RayCaster caster(store, flatDefaults(1));
    double sum = 0, worst = 0;
    int n = 0;
    for (const bench::View& v : viewsOf(name, g)) {
      const geo::Camera cam = geo::makeCamera(g, v.pose, 50, kW, kH);
      caster.setOptions(flatDefaults(v.heightScale));
      const bench::RefineError e =
          bench::compareWithReference(caster.render(cam), bench::denseReference(pyr, cam, v.heightScale, 0), cam);
      std::printf("%-7s %-17s silhouette mean %.3f px, p95 %.1f, mask %.3f %%, depth p50 %.3f cells, image %.2f\n", name,
                  v.name.c_str(), e.silhouette.meanPx, e.silhouette.p95Px, e.hitMaskPct, e.depthP50, e.imageMeanAbs);
      sum += e.silhouette.meanPx;
      worst = std::max(worst, e.silhouette.meanPx);
      ++n;
      EXPECT_LE(e.silhouette.meanPx, 1.0) << name << " " << v.name;  // no single view more than a pixel off
    }
    EXPECT_LE(sum / n, 0.5) << name << ": mean silhouette error over the camera set";
  }
}

TEST_F(Accuracy, MaxErrorZeroIsExactModeWithLinearRefinement) {
  for (const char* name : {"olinda", "srtm3", "etopo5"}) {
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
    const geo::Georef g = store.manifest().georef();
    render::RayCaster caster(store, flatDefaults(1));
    for (const bench::View& v : viewsOf(name, g)) {
      SCOPED_TRACE(std::string(name) + " " + v.name);
      const geo::Camera cam = geo::makeCamera(g, v.pose, 50, kW, kH);
      render::RenderOptions zero = flatDefaults(v.heightScale);
      zero.maxErrorPx = 0;
      caster.setOptions(zero);
      const render::Frame a = caster.render(cam);
      render::RenderOptions exact = flatDefaults(v.heightScale);
      exact.lod = render::LodMode::Exact;
      exact.refine = render::RefineMode::Linear;
      caster.setOptions(exact);
      const render::Frame b = caster.render(cam);
      EXPECT_EQ(a.rgba, b.rgba);
      EXPECT_TRUE(sameFloats(a.info, b.info));
      EXPECT_TRUE(sameFloats(a.hit, b.hit));
    }
  }
}

TEST_F(Accuracy, AutoRefinesTheHitsOnCellsLargerThanMaxErrorAsTheCpuReferenceDoes) {
  struct Case {
    const char* store;
    geo::CameraPose pose;
    double scale, maxError;
  };
  // Close-ups where level-0 cells go from many pixels (near) to under one (far): the knob at 1
  // and at 4 px splits the hits between refined and not.
  const Case cases[] = {{"olinda", {-8.02, -34.90, 300, 45, -10, 0}, 5, 1},
                        {"olinda", {-8.02, -34.90, 300, 45, -10, 0}, 5, 4},
                        {"srtm3", {57.72, 11.80, 400, 90, -8, 0}, 3, 1},
                        {"srtm3", {57.72, 11.80, 400, 90, -8, 0}, 3, 4}};
  for (const Case& k : cases) {
    SCOPED_TRACE(std::string(k.store) + " max-error " + std::to_string(k.maxError));
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + k.store + ".tcs");
    const reference::HeightPyramid pyr(store);
    const geo::Camera cam = geo::makeCamera(store.manifest().georef(), k.pose, 50, 96, 64);
    render::RenderOptions o = flatDefaults(k.scale);
    o.maxErrorPx = k.maxError;
    render::RayCaster caster(store, o);
    const render::Frame f = caster.render(cam);
    // The same rule on both sides, from the options as a user gives them.
    reference::CastOptions co;
    co.lod = reference::LodRule::Pixel;
    co.lodBias = render::effectiveLodBias(o);
    co.heightScale = k.scale;
    co.refine = reference::Refine::Auto;
    co.refineSteps = 0;
    co.maxErrorPx = k.maxError;
    reference::CastOptions none = co, linear = co;
    none.refine = reference::Refine::None;
    linear.refine = reference::Refine::Linear;
    int rays = 0, agree = 0, both = 0, depthClose = 0, asNone = 0, asLinear = 0, differ = 0;
    for (int py = 0; py < cam.height; ++py)
      for (int px = 0; px < cam.width; ++px) {
        const size_t i = size_t(py * cam.width + px);
        const reference::CastHit c = reference::castPixel(pyr, cam, px, py, co);
        const bool gh = !std::isnan(f.hit[4 * i]);
        ++rays;
        agree += gh == c.hit;
        if (!gh || !c.hit) continue;
        ++both;
        depthClose += std::abs(double(f.hit[4 * i + 3]) - c.t) <= 1e-5 * c.t + 0.01;
        // Which of the two fixed methods the reference's auto hit equals, where they differ.
        const reference::CastHit n = reference::castPixel(pyr, cam, px, py, none);
        const reference::CastHit l = reference::castPixel(pyr, cam, px, py, linear);
        if (!n.hit || !l.hit || std::abs(n.t - l.t) <= 1e-6 * n.t) continue;
        ++differ;
        asNone += std::abs(c.t - n.t) <= 1e-9 * n.t;
        asLinear += std::abs(c.t - l.t) <= 1e-9 * l.t;
      }
    EXPECT_GE(double(agree) / rays, 0.995) << agree << " of " << rays;
    EXPECT_GE(double(depthClose) / std::max(both, 1), 0.99) << depthClose << " of " << both;
    // Auto is a per-hit choice: some hits refined, some left on the box, and each one of the two.
    EXPECT_GT(asNone, differ / 50) << asNone << " of " << differ;
    EXPECT_GT(asLinear, differ / 50) << asLinear << " of " << differ;
    // (A ray whose refinement found no crossing walks on to a box it may or may not refine.)
    EXPECT_GE(asNone + asLinear, 0.9 * differ);
    std::printf("%-7s max-error %g: %d of %d hits where the methods differ left on the box, %d refined\n", k.store,
                k.maxError, asNone, differ, asLinear);
  }
}

TEST_F(Accuracy, TheDepthTestIsNeverCoarserThanTheFacesTest) {
  // --lod-test depth bounds the faces' area from above, so a ray descends at least as far: per
  // ray the hit level is at most the faces test's (a first-order bound: 0.2 % of rays may differ),
  // and the mean steps per ray are no fewer. The globe has no depth test (an error).
  for (const char* name : {"srtm3", "etopo5"}) {
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
    const geo::Georef g = store.manifest().georef();
    render::RayCaster caster(store, flatDefaults(1));
    int coarser = 0, rays = 0, finer = 0;
    for (const bench::View& v : viewsOf(name, g)) {
      SCOPED_TRACE(std::string(name) + " " + v.name);
      const geo::Camera cam = geo::makeCamera(g, v.pose, 50, 160, 90);
      render::RenderOptions faces = flatDefaults(v.heightScale);
      caster.setOptions(faces);
      const render::Frame a = caster.render(cam);
      render::RenderOptions depth = faces;
      depth.lodTest = render::LodTest::Depth;
      caster.setOptions(depth);
      const render::Frame b = caster.render(cam);
      EXPECT_GE(meanSteps(b), meanSteps(a) - 1e-9);
      for (size_t i = 0; i < size_t(cam.width) * size_t(cam.height); ++i) {
        if (!(a.info[4 * i + 2] > 0.5f && b.info[4 * i + 2] > 0.5f)) continue;
        ++rays;
        coarser += b.info[4 * i] > a.info[4 * i];
        finer += b.info[4 * i] < a.info[4 * i];
      }
    }
    EXPECT_LE(coarser, int(0.002 * rays)) << name;
    EXPECT_GT(finer, 0) << name << ": the bound should be looser than the faces somewhere";
  }
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  render::RenderOptions globe;
  globe.lodTest = render::LodTest::Depth;
  globe.earth = render::EarthModel::Globe;
  render::RayCaster caster(store, globe);
  const geo::Camera cam = geo::makeCamera(store.manifest().georef(), {45, 10, 2e6, 0, -60, 0}, 50, 32, 18);
  EXPECT_THROW(caster.render(cam), tc::Error);
}

namespace {
std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}
std::string tableLines(const std::string& text) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| ", 0) == 0) out += line + "\n";
  return out;
}
}  // namespace

// `bench sweep --from-csv`: a device run's CSV (terracast-device writes no images) gives the same
// tables again and the Pareto plots; a damaged CSV is one line naming the file and the line.
TEST(SweepFromCsv, PrintsTheSweepsTablesAgainAndPlotsThem) {
  test::TempDir d;
  const std::string tc = std::string("'") + TC_TERRACAST + "' bench sweep ";
  const std::string csv = d / "s.csv", out1 = d / "out1.txt", out2 = d / "out2.txt", err = d / "err.txt";
  ASSERT_EQ(std::system((tc + "--size 48x27 --grid knob --max-errors 0,1,4 --repeats 1 --warmup 0 --csv '" + csv +
                         "' olinda='" + test::storeDir() + "/olinda.tcs' > '" + out1 + "'")
                            .c_str()),
            0);
  ASSERT_EQ(std::system((tc + "--from-csv '" + csv + "' --plot '" + d / "p" + "' > '" + out2 + "'").c_str()), 0);
  const std::string t1 = tableLines(slurp(out1)), t2 = tableLines(slurp(out2));
  EXPECT_GT(std::count(t1.begin(), t1.end(), '\n'), 5) << t1;
  EXPECT_EQ(t1, t2);
  for (const char* png : {"p_olinda_time.png", "p_olinda_fetches.png"}) {
    const std::string bytes = slurp(d / png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
  }
  // A row cut short: the file and the line, exit 1.
  std::string text = slurp(csv);
  const size_t second = text.find('\n') + 1;
  text.insert(text.find('\n', second), "\n1,2,3");
  std::ofstream(d / "bad.csv") << text;
  const int st = std::system((tc + "--from-csv '" + d / "bad.csv" + "' > /dev/null 2> '" + err + "'").c_str());
  EXPECT_EQ(WEXITSTATUS(st), 1);
  const std::string e = slurp(err);
  EXPECT_NE(e.find("bad.csv: line 3: 3 fields"), std::string::npos) << e;
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
}
