// Several stores cast together (render::StoreStack, shaders/holes.glsl) against an independent
// CPU reference of the composite surface (app/reference/StackReference.h): the ground at a place
// is the level-0 cell of the finest store whose grid holds it; the reference marches each pixel's
// globe ray (ECEF, double) and bisects the first crossing. Real stores: SRTM3 (3", Gothenburg)
// and Olinda (UTM 25S, 90 m) inside ETOPO5 (5').
//
// Per pixel: the hit masks agree on >= 99.5 % of the pixels; where both hit, the owning store
// agrees on >= 99 % and the GPU's hit (col, row in its store's level-0 grid, through that grid's
// georef) lies within one level-0 cell of that store (east and north, in metres) of the
// reference's on >= 99 %. Olinda is cast in its own (flat or curved) frame, not on the globe:
// its hits may stand a few metres from the globe's, a slack on top of the cell.
//
// The comparison must be able to fail: with the rule reversed (the coarsest store owns the
// ground) the reference disagrees with the GPU on the owner (CoarsestWinsIsCaught).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "app/reference/StackReference.h"
#include "app/render/GlobeFrame.h"
#include "app/render/StoreStack.h"
#include "clipmap/Store.h"
#include "geo/Globe.h"
#include "tests/GlobeSupport.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

namespace tc {
namespace {

class StackReferenceGpu : public test::GlSuite<::testing::Test> {};

constexpr double kDeg = M_PI / 180.0;

const clipmap::Store& etopo() { return test::testStore("etopo5"); }
const clipmap::Store& srtm() { return test::testStore("srtm3"); }
const clipmap::Store& olinda() { return test::testStore("olinda"); }
const reference::StackReference& refSrtm() {
  static const reference::StackReference r({&etopo(), &srtm()});
  return r;
}
const reference::StackReference& refOlinda() {
  static const reference::StackReference r({&etopo(), &olinda()});
  return r;
}

struct Agreement {
  size_t pixels = 0, maskAgree = 0, gpuOnly = 0, refOnly = 0, both = 0, storeAgree = 0, within = 0;
  std::vector<size_t> byStore;  ///< both-hit pixels the GPU gives each store
  double pct(size_t k, size_t of) const { return of ? 100.0 * double(k) / double(of) : 100.0; }
  double maskPct() const { return pct(maskAgree, pixels); }
  double storePct() const { return pct(storeAgree, both); }
  double withinPct() const { return pct(within, both); }
};

/// Renders pose with the stack, casts every pixel with the reference, and compares.
/// slackM: metres allowed on top of one cell (a store cast off the globe).
Agreement compare(const std::vector<const clipmap::Store*>& stores, const reference::StackReference& ref,
                  const geo::CameraPose& pose, const std::string& what, double slackM,
                  const reference::StackMarch& march = {}, bool quiet = false) {
  render::RenderOptions o;
  o.lod = render::LodMode::Exact;
  o.width = 96;
  o.height = 54;
  o.fovDeg = 50;
  render::StoreStack stack(stores, o);
  std::vector<render::StoreStack::View> used;
  const render::Frame S = stack.render(pose, &used);
  std::string frames;
  for (size_t i = 0; i < used.size(); ++i) {
    EXPECT_TRUE(used[i].cam.has_value()) << what << ": " << used[i].skipped;
    if (used[i].cam) frames += std::string(i ? ", " : "") + render::toString(stack.caster(i).frameModel(*used[i].cam));
  }

  const auto c0 = std::chrono::steady_clock::now();
  const geo::GlobeCamera cam = geo::makeGlobeCamera(pose, o.fovDeg, o.width, o.height);
  const size_t n = size_t(o.width) * size_t(o.height);
  std::vector<reference::StackHit> R(n);
  const unsigned threads = std::max(2u, std::min(8u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (unsigned k = 0; k < threads; ++k)
    pool.emplace_back([&, k] {
      for (size_t p = k; p < n; p += threads) R[p] = ref.castPixel(cam, int(p % size_t(o.width)), int(p / size_t(o.width)), march);
    });
  for (std::thread& t : pool) t.join();
  const double cpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();

  Agreement a;
  a.pixels = n;
  a.byStore.assign(stores.size(), 0);
  std::vector<double> dist;
  size_t steps = 0, shown = 0;
  for (size_t p = 0; p < n; ++p) {
    const reference::StackHit& r = R[p];
    steps += size_t(r.steps);
    const bool g = S.store[p] != 255;
    const int x = int(p % size_t(o.width)), y = int(p / size_t(o.width));
    auto show = [&](const char* why, double dE = 0, double dN = 0) {
      if (quiet || ++shown > 12) return;
      std::printf("  %s pixel %d,%d: gpu store %d t %.1f m (col %.2f row %.2f h %.1f) | ref store %d t %.1f m at %.6f,%.6f "
                  "h %.1f ground %.1f | dE %.1f dN %.1f m\n",
                  why, x, y, g ? int(S.store[p]) : -1, double(S.hit[4 * p + 3]), double(S.hit[4 * p]),
                  double(S.hit[4 * p + 1]), double(S.hit[4 * p + 2]), r.hit ? r.store : -1, r.t, r.latDeg, r.lonDeg,
                  r.heightM, r.groundM, dE, dN);
    };
    if (g == r.hit) {
      ++a.maskAgree;
    } else {
      ++(g ? a.gpuOnly : a.refOnly);
      show(g ? "gpu only" : "ref only");
    }
    if (!(g && r.hit)) continue;
    ++a.both;
    const size_t s = S.store[p];
    ++a.byStore[s];
    if (int(s) == r.store) ++a.storeAgree;
    const geo::LatLon ll = stores[s]->manifest().georef().gridToGeo({double(S.hit[4 * p]), double(S.hit[4 * p + 1])});
    const double lat = r.latDeg;
    const double dN = (ll.latDeg - r.latDeg) * kDeg * geo::meridionalRadiusM(lat);
    const double dE = std::remainder(ll.lonDeg - r.lonDeg, 360.0) * kDeg * geo::primeVerticalRadiusM(lat) * std::cos(lat * kDeg);
    const glm::dvec2 cell = ref.cellSidesM(s, lat);
    const bool in = std::abs(dE) <= cell.x + slackM && std::abs(dN) <= cell.y + slackM;
    if (in) ++a.within;
    dist.push_back(std::hypot(dE, dN));
    if (int(s) != r.store)
      show("store", dE, dN);
    else if (!in)
      show("far", dE, dN);
  }
  std::sort(dist.begin(), dist.end());
  auto q = [&](double f) { return dist.empty() ? 0.0 : dist[std::min(dist.size() - 1, size_t(f * double(dist.size())))]; };
  std::string per;
  for (size_t i = 0; i < stores.size(); ++i) per += (i ? ", " : "") + std::to_string(a.byStore[i]);
  std::printf("%s (frames %s): %zu px; masks agree %.2f %% (gpu only %zu, ref only %zu); both hit %zu (per store %s): store agrees "
              "%.2f %%, within one cell %.2f %% (distance median %.1f m, 99th %.1f m, max %.1f m); reference %.0f ms on %u "
              "threads, %.0f samples a pixel\n",
              what.c_str(), frames.c_str(), a.pixels, a.maskPct(), a.gpuOnly, a.refOnly, a.both, per.c_str(), a.storePct(), a.withinPct(),
              q(0.5), q(0.99), dist.empty() ? 0.0 : dist.back(), cpuMs, threads, double(steps) / double(n));
  std::fflush(stdout);
  return a;
}

void expectAgreement(const Agreement& a, const std::string& what) {
  EXPECT_GE(a.maskPct(), 99.5) << what;
  EXPECT_GE(a.storePct(), 99.0) << what;
  EXPECT_GE(a.withinPct(), 99.0) << what;
}

const geo::CameraPose kAbove{57.6, 11.2, 40000, 60, -40, 0};
const geo::CameraPose kAcross{57.5, 10.4, 1500, 80, -2, 0};
const geo::CameraPose kOlinda{-8.06, -34.93, 12000, 45, -40, 0};

TEST(StackReference, GroundIsTheFinestStoresCell) {
  const reference::StackReference& ref = refSrtm();
  // Inside SRTM3's grid: its level-0 cell; outside it: ETOPO5's.
  const geo::LatLon in{57.7, 11.9}, out{57.7, 12.1};
  const reference::StackReference::Ground a = ref.groundAt(in), b = ref.groundAt(out);
  EXPECT_EQ(a.store, 1);
  EXPECT_EQ(b.store, 0);
  EXPECT_DOUBLE_EQ(a.heightM, srtm().groundHeight(in));
  EXPECT_DOUBLE_EQ(b.heightM, etopo().groundHeight(out));
  EXPECT_EQ(ref.groundAt(in, true).store, 0);  // reversed
  EXPECT_EQ(refOlinda().groundAt(olinda().manifest().georef().gridToGeo({55.5, 55.5})).store, 1);
  EXPECT_EQ(refOlinda().groundAt({-8.2, -34.9}).store, 0);
}

TEST_F(StackReferenceGpu, SrtmInEtopoFromAbove) {
  const Agreement a = compare({&etopo(), &srtm()}, refSrtm(), kAbove, "srtm in etopo, from above", 0);
  expectAgreement(a, "from above");
  EXPECT_GT(a.byStore[0], 300u);
  EXPECT_GT(a.byStore[1], 300u);
}

TEST_F(StackReferenceGpu, SrtmInEtopoLowAcrossTheFootprint) {
  // SRTM3 is 36 km away, near the horizon: ~120 of its pixels. Rays that come down over ETOPO5's
  // Kattegat floor (-36 m) reach SRTM3's west edge below its sea (0 m) and below its lowest cell
  // (H_min -6 m): they hit the side of SRTM3's edge cells (row 27, x 34..41). Before a stack's
  // boxes reached down to the lowest store's ground, the GPU passed under SRTM3 there and hit
  // ETOPO5's wall at the footprint's far edge, ~60 km beyond: the owners then agreed on 99.70 %.
  const Agreement a = compare({&etopo(), &srtm()}, refSrtm(), kAcross, "srtm in etopo, low across", 0);
  expectAgreement(a, "low across");
  EXPECT_GE(a.storePct(), 99.9);
  EXPECT_GT(a.byStore[0], 300u);
  EXPECT_GT(a.byStore[1], 80u);
}

TEST_F(StackReferenceGpu, UtmStoreInEtopo) {
  // Olinda in its own frame (flat at this image size: the frame's drop, ~18 m at 15 km, is under
  // half a pixel), not on the globe: a few metres of slack on top of its 90 m cell.
  const Agreement a = compare({&etopo(), &olinda()}, refOlinda(), kOlinda, "olinda in etopo", 10);
  expectAgreement(a, "olinda");
  EXPECT_GT(a.byStore[0], 300u);
  EXPECT_GT(a.byStore[1], 300u);
}

TEST_F(StackReferenceGpu, CoarsestWinsIsCaught) {
  // The reference with the rule reversed: ETOPO5 owns the SRTM3 footprint. The comparison must say so.
  reference::StackMarch reversed;
  reversed.coarsestWins = true;
  const Agreement a = compare({&etopo(), &srtm()}, refSrtm(), kAbove, "from above, reference reversed", 0, reversed, true);
  EXPECT_LT(a.storePct(), 99.0);
  EXPECT_LT(a.withinPct(), 99.0);
}

}  // namespace
}  // namespace tc
