// Streaming on a real store through the GL sink (llvmpipe): a settled view agrees with the CPU
// reference given the cache's own tile map (hits, positions, levels); tiles damaged on disk while a
// flight runs are failed once and rendered from a coarser level — no hole, no ground that the
// store does not have, no crash, no stall.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/reference/CpuRayCaster.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "geo/Flight.h"
#include "tests/GpuSupport.h"
#include "tests/ReferenceCompare.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

render::RenderOptions streamingOptions() {
  render::RenderOptions ro;
  ro.lod = render::LodMode::Paper;  // the traversal the CPU reference casts: the paper's rule,
  ro.refine = render::RefineMode::None;  // unrefined (not the --max-error defaults)
  ro.earth = render::EarthModel::Flat;  // the flat frame, as the reference it is checked against
  ro.streaming = true;
  ro.clip.activeTiles = 2;
  ro.clip.clipTiles = 3;
  ro.clip.workers = 2;
  ro.heightScale = 20;
  return ro;
}

void settle(render::RayCaster& caster, const geo::Camera& cam) {
  for (int i = 0; i < 2000; ++i) {
    const render::FrameTiming ft = caster.step(cam);
    if (i > 2 && ft.residency.pending == 0 && ft.residency.tilesUploaded == 0 && ft.residency.tilesLoaded == 0) return;
  }
  FAIL() << "the clipmap did not settle";
}

}  // namespace

TEST(Streaming, SettledViewMatchesTheReferenceWithTheCachesTileMap) {
  render::EglContext ctx;
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const geo::Georef g = store.manifest().georef();
  const reference::HeightPyramid pyr(store);
  // The upload ring filled by the GL thread alone, and by a pool of copy threads.
  for (const int copyThreads : {1, 3}) {
    SCOPED_TRACE("upload threads " + std::to_string(copyThreads));
    render::RenderOptions ro = streamingOptions();
    ro.uploadThreads = copyThreads;
    render::RayCaster caster(store, ro);
    const geo::CameraPose pose{40, 20, 1500000, 90, -35, 0};
    const geo::Camera cam = geo::makeCamera(g, pose, 50, 96, 64);
    settle(caster, cam);
    const render::Frame f = caster.render(cam);
    reference::CastOptions co;
    co.heightScale = ro.heightScale;
    co.lLow = caster.cache()->plan().lLow;
    const test::Agreement a = test::compareWithReference(f, pyr, reference::Pinhole::fromPose(g, pose, 50, 96, 64), co);
    std::printf("settled view: %d of %d hits at the reference's level, %d above level 0\n", a.levelEqual, a.bothHit,
                a.coarse);
    EXPECT_GE(a.maskFraction(), 0.995);
    EXPECT_GT(a.bothHit, a.rays / 3);
    EXPECT_GE(a.posFraction(), 0.995);
    // The levels the GPU stopped at are the reference's for the same tile map, and with 2 x 2
    // active tiles per level much of this wide view can only be served above level 0.
    EXPECT_GE(a.levelFraction(), 0.99) << a.levelEqual << " of " << a.bothHit;
    EXPECT_GT(a.coarse, a.bothHit / 10);
    EXPECT_LT(caster.cache()->tilesResident(), size_t(caster.cache()->slotCount()) + 1);
    EXPECT_EQ(caster.cache()->lowLevelAt(caster.cache()->plan().levels[0].x0 * 512 + 1.0,
                                         caster.cache()->plan().levels[0].y0 * 512 + 1.0),
              0);
  }
}

TEST(Streaming, TilesDamagedDuringAFlightFallBackToACoarserLevel) {
  test::TempDir tmp;
  std::filesystem::copy(test::storeDir() + "/etopo5.tcs", tmp / "e.tcs", std::filesystem::copy_options::recursive);
  render::EglContext ctx;
  const clipmap::Store store = clipmap::Store::open(tmp / "e.tcs");
  const clipmap::Manifest& m = store.manifest();
  const geo::Georef g = m.georef();
  render::RayCaster caster(store, streamingOptions());
  render::RenderOptions allOpt = streamingOptions();
  allOpt.streaming = false;
  render::RayCaster reference(store, allOpt);  // every tile resident: what the view must show
  // West to east along 30 N: the clip area sweeps over every level-0 tile column (keyframes
  // less than 180 degrees apart: a flight takes the short way, and -170 -> 170 would be 20
  // degrees west across the antimeridian, where rays now wrap and the damaged tiles stay far).
  const geo::Flight flight = geo::Flight::fromKeyframes({{0, {30, -170, 2000000, 90, -40, 0}},
                                                         {10.0 / 3, {30, -56.67, 2000000, 90, -40, 0}},
                                                         {20.0 / 3, {30, 56.67, 2000000, 90, -40, 0}},
                                                         {10, {30, 170, 2000000, 90, -40, 0}}});
  int frames = 0, holes = 0, wrong = 0, hitsRef = 0, coarser = 0;
  bool damaged = false;
  for (double t = 0; t <= 10.0; t += 0.05, ++frames) {
    if (!damaged && t >= 2.0) {
      // While the flight runs: corrupt two level-0 tiles ahead of the camera, cut the level-1
      // file short (its later tiles become unreadable), and remove level 0's file (already open).
      std::fstream s(tmp / "e.tcs/level_00.f32", std::ios::in | std::ios::out | std::ios::binary);
      for (int tx : {5, 6}) {
        s.seekp(std::streamoff((2 * m.levels[0].tilesX + tx) * m.tileBytes() + 4096));
        s.write("\x7f\x7f\x7f\x7f\x7f\x7f\x7f\x7f", 8);
      }
      s.close();
      std::filesystem::resize_file(tmp / "e.tcs/level_01.f32", 8 * m.tileBytes());
      std::filesystem::remove(tmp / "e.tcs/level_00.f32");
      damaged = true;
    }
    const geo::Camera cam = geo::makeCamera(g, flight.at(t), 50, 48, 32);
    const render::FrameTiming ft = caster.step(cam);
    EXPECT_LT(ft.wallMs, 5000) << "a frame stalled";
    if (frames % 20 == 0) {
      const render::Frame got = caster.render(cam);
      const render::Frame want = reference.render(cam);
      for (size_t i = 0; i < size_t(cam.width * cam.height); ++i) {
        const bool wh = want.info[4 * i + 2] > 0.5f, gh = got.info[4 * i + 2] > 0.5f;
        hitsRef += wh;
        holes += wh && !gh;  // ground in the full store but sky in the streamed one: a hole
        if (!wh || !gh) continue;
        // Ground in both: the streamed frame stops at a coarser (or the same) box, which holds the
        // full store's: no later along the ray, within one of its cells. Garbage heights (a
        // damaged tile shown, a slot read that holds another tile) break one or the other.
        const int level = int(got.info[4 * i]);
        const float cell = std::ldexp(1.f, level);
        const bool consistent = level >= int(want.info[4 * i]) &&
                                got.hit[4 * i + 3] <= want.hit[4 * i + 3] * (1 + 1e-5f) + 1.f &&
                                std::abs(got.hit[4 * i] - want.hit[4 * i]) <= cell &&
                                std::abs(got.hit[4 * i + 1] - want.hit[4 * i + 1]) <= cell;
        wrong += !consistent;
        coarser += level > int(want.info[4 * i]);
      }
    }
  }
  EXPECT_GT(frames, 150);
  EXPECT_GT(hitsRef, 1000);
  EXPECT_LE(holes, hitsRef / 200) << "holes where damaged tiles were";
  EXPECT_LE(wrong, hitsRef / 200) << "ground shown that the store does not have";
  // Streaming did serve coarser levels (how many depends on the frames' timing against the readers:
  // 1469 of 15360 in a normal build, 720 under ASan): at least 1 %.
  EXPECT_GT(coarser, hitsRef / 100);
  std::printf("flight: %d hits in the full store, %d holes, %d inconsistent, %d at a coarser level\n", hitsRef, holes,
              wrong, coarser);
  const auto& failed = caster.cache()->failedTiles();
  EXPECT_TRUE(failed.count({0, 5, 2}) || failed.count({0, 6, 2})) << failed.size() << " failed";
  EXPECT_GE(failed.size(), 2u);
  for (const auto& [l, tx, ty] : failed) EXPECT_LE(l, 1);
}
