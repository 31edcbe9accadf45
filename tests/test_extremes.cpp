// Extreme cameras (issue 11) on every kind of store: the first 50 cameras of `terracast bench
// extremes`'s set (seed 1) at 64 x 36 on the real stores (ETOPO5 global, SRTM3 regional, Olinda
// UTM), a SYNTHETIC city and the special DSMs (flat, 1 x 1, one 8 km spike, all below the datum,
// nodata holes): no camera refused, no NaN in the output, every camera where its pose puts it,
// hit masks >= 99.9 % equal to the CPU reference. The only refusal allowed: a camera further from
// a UTM zone than its frame reaches (bench::refusedAsDesigned).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "app/bench/Extremes.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "clipmap/PyramidBuilder.h"
#include "layers/SyntheticCity.h"
#include "tests/GpuSupport.h"
#include "tests/RefcastSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

constexpr int kCameras = 50, kW = 64, kH = 36;
constexpr uint64_t kSeed = 1;

class Extremes : public test::GlSuite<::testing::Test> {};

/// Runs the set on one store and checks the thresholds; returns the results for extra checks.
std::vector<bench::CameraResult> check(const std::string& name, const clipmap::Store& store,
                                       const reference::HeightPyramid& pyr) {
  render::RayCaster caster(store, {});
  const std::vector<bench::ExtremeCamera> cams = bench::extremeCameras(pyr, kCameras, kSeed);
  EXPECT_EQ(int(cams.size()), kCameras);
  const std::vector<bench::CameraResult> res = bench::runExtremeCameras(caster, store, pyr, cams, kW, kH);
  std::vector<bench::CameraResult> mine;
  for (const bench::CameraResult& r : res) {
    const bool bad = !r.error.empty() || r.nanPixels || r.misplaced || r.agreement() < bench::kMinMaskAgreement;
    if (bad)
      std::printf("  %s #%d %s lod %s fov %g --camera %s: mask %.4f gpu %d cpu %d nan %d%s %s\n", name.c_str(),
                  r.camera.index, r.camera.category.c_str(),
                  render::toString(r.camera.lod), r.camera.fovDeg, bench::poseText(r.camera.pose).c_str(),
                  r.agreement(), r.gpuHits, r.cpuHits, r.nanPixels, r.misplaced ? " misplaced" : "", r.error.c_str());
    if (!bench::refusedAsDesigned(r)) mine.push_back(r);
  }
  const bench::ExtremeSummary s = bench::summarise(mine);
  std::printf("%-9s %s: %d cameras (%zu more refused as designed), %lld pixels, mask min %.4f mean %.5f\n", name.c_str(),
              bench::toString(bench::storeKind(store.manifest().georef())), s.cameras, res.size() - mine.size(),
              (long long)s.pixels, s.minAgreement, s.meanAgreement());
  EXPECT_GT(s.cameras, kCameras / 2) << name;
  EXPECT_EQ(s.refused, 0) << name;
  EXPECT_EQ(s.nanPixels, 0) << name;
  EXPECT_EQ(s.misplaced, 0) << name;
  EXPECT_GE(s.meanAgreement(), bench::kMinMaskAgreement) << name;
  return res;
}

void checkStore(const std::string& name) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
  const reference::HeightPyramid pyr(store);
  const auto res = check(name, store, pyr);
  int hits = 0;
  for (const auto& r : res) hits += r.gpuHits;
  EXPECT_GT(hits, kCameras * kW * kH / 10) << name << ": the cameras must see terrain";
}

TEST_F(Extremes, GlobalEtopo5) { checkStore("etopo5"); }
TEST_F(Extremes, RegionalSrtm3) { checkStore("srtm3"); }
TEST_F(Extremes, UtmOlinda) { checkStore("olinda"); }

TEST_F(Extremes, SyntheticCity) {
  const test::TempDir dir;
  layers::CityParams p;
  p.width = 512, p.height = 512, p.cellM = 0.5, p.seed = 7, p.threads = 1;
  const auto src = layers::makeSyntheticCity(p);
  clipmap::BuildOptions bo;
  bo.tileSize = 64;
  clipmap::buildStore(*src, dir.path() + "/city.tcs", bo);
  const clipmap::Store store = clipmap::Store::open(dir.path() + "/city.tcs");
  const reference::HeightPyramid pyr(store);
  check("city", store, pyr);
}

/// The special DSMs, 90 m cells on a UTM grid (tests/RefcastSupport.h).
void checkSpecial(const std::string& name, int64_t w, int64_t h, const std::function<float(int64_t, int64_t)>& f,
                  int tile) {
  const auto ts = test::makeStore(w, h, test::filled(w, h, f), tile, 90);
  check(name, *ts->store, *ts->pyramid);
}

TEST_F(Extremes, FlatDsm) {
  checkSpecial("flat", 64, 64, [](int64_t, int64_t) { return 100.0f; }, 16);
}
TEST_F(Extremes, OneCellDsm) {
  checkSpecial("one", 1, 1, [](int64_t, int64_t) { return 250.0f; }, 16);
}
TEST_F(Extremes, SpikyDsm) {
  checkSpecial("spiky", 64, 64, [](int64_t c, int64_t r) { return c == 21 && r == 37 ? 8000.0f : 0.0f; }, 16);
}
TEST_F(Extremes, AllNegativeDsm) {
  checkSpecial(
      "negative", 64, 64,
      [](int64_t c, int64_t r) { return float(-2100 + 2000 * std::sin(double(c) / 7) * std::cos(double(r) / 9)); }, 16);
}
TEST_F(Extremes, NodataHoledDsm) {
  checkSpecial(
      "holes", 64, 64,
      [](int64_t c, int64_t r) {
        const bool hole = (c >= 10 && c < 18 && r >= 20 && r < 30) || r == 45 || c == 50 || (c * 7 + r * 13) % 29 == 0;
        return hole ? test::kNaN : float(300 + 200 * std::sin(double(c) / 5) * std::cos(double(r) / 6));
      },
      16);
}

// A DSM with H_min == H_max is a box of no thickness: the reference used to miss it everywhere
// (sky over flat ground) where the shader hits it; both now hit the plane.
TEST(ExtremeReference, FlatDsmIsHitLikeTheShaderHitsIt) {
  const auto ts = test::makeStore(64, 64, test::filled(64, 64, [](int64_t, int64_t) { return 100.0f; }), 16, 90);
  ASSERT_EQ(ts->manifest().hMinM, ts->manifest().hMaxM);
  for (const glm::dvec3 fwd : {glm::dvec3(0, 0, -1), glm::dvec3(0.3, 0.2, -1), glm::dvec3(1, 0, -0.05)}) {
    const geo::Camera cam = test::lookCam({20.5, 30.25, 150}, fwd, 9, 7, 30, 90, 90);
    const reference::CastHit h = reference::castPixel(*ts->pyramid, cam, 4, 3, test::opts(reference::LodRule::Exact));
    EXPECT_TRUE(h.hit);
    EXPECT_NEAR(h.heightM, 100.0, 1e-9);
    EXPECT_EQ(h.level, 0);
  }
  // And the camera under the plane looking up meets it from below (the camera is in no box).
  const geo::Camera up = test::lookCam({20.5, 30.25, 50}, {0, 0, 1}, 9, 7, 30, 90, 90);
  EXPECT_TRUE(reference::castPixel(*ts->pyramid, up, 4, 3, test::opts(reference::LodRule::Exact)).hit);
}

// The set is a function of (seed, index) alone: a prefix of a larger set is the smaller set, and
// a run can be reproduced from the seed printed with it.
TEST(ExtremeCameras, DeterministicPrefixes) {
  const auto ts = test::makeStore(64, 64, test::filled(64, 64, [](int64_t c, int64_t) { return float(c); }), 16, 90);
  const auto a = bench::extremeCameras(*ts->pyramid, 40, 9), b = bench::extremeCameras(*ts->pyramid, 100, 9);
  const auto c = bench::extremeCameras(*ts->pyramid, 40, 10);
  int differ = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(bench::poseText(a[i].pose), bench::poseText(b[i].pose));
    EXPECT_EQ(a[i].category, b[i].category);
    differ += bench::poseText(a[i].pose) != bench::poseText(c[i].pose) ? 1 : 0;
  }
  EXPECT_GT(differ, 30);  // another seed, other cameras
}

}  // namespace
