// Streaming on a real store through the GL sink (llvmpipe): a settled view agrees with the CPU
// reference given the cache's own tile map; tiles damaged on disk while a flight runs are failed
// once and rendered from a coarser level — no hole, no crash, no stall.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/reference/CpuRayCaster.h"
#include "app/render/EglContext.h"
#include "app/render/RayCaster.h"
#include "geo/Flight.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

render::RenderOptions streamingOptions() {
  render::RenderOptions ro;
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
    const geo::Camera cam = geo::makeCamera(g, {40, 20, 1500000, 90, -35, 0}, 50, 96, 64);
    settle(caster, cam);
    const render::Frame f = caster.render(cam);
    reference::CastOptions co;
    co.heightScale = ro.heightScale;
    co.lLow = caster.cache()->plan().lLow;
    int rays = 0, agree = 0, both = 0, within = 0, coarse = 0;
    for (int py = 0; py < cam.height; ++py)
      for (int px = 0; px < cam.width; ++px) {
        const size_t i = size_t(py * cam.width + px);
        const reference::CastHit c = reference::castPixel(pyr, cam, px, py, co);
        const bool gh = f.info[4 * i + 2] > 0.5f;
        ++rays;
        agree += gh == c.hit;
        if (!gh || !c.hit) continue;
        ++both;
        const double cell = std::ldexp(1.0, std::max(int(f.info[4 * i]), c.level));
        within += std::abs(f.hit[4 * i] - c.col) <= cell && std::abs(f.hit[4 * i + 1] - c.row) <= cell;
        coarse += f.info[4 * i] > 0;
      }
    EXPECT_GE(double(agree) / rays, 0.995);
    EXPECT_GT(both, rays / 3);
    EXPECT_GE(double(within) / both, 0.995);
    EXPECT_LT(caster.cache()->tilesResident(), size_t(caster.cache()->slotCount()) + 1);
    EXPECT_EQ(caster.cache()->lowLevelAt(caster.cache()->plan().levels[0].x0 * 512 + 1.0,
                                         caster.cache()->plan().levels[0].y0 * 512 + 1.0),
              0);
    (void)coarse;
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
  // West to east along 30 N: the clip area sweeps over every level-0 tile column.
  const geo::Flight flight =
      geo::Flight::fromKeyframes({{0, {30, -170, 2000000, 90, -40, 0}}, {10, {30, 170, 2000000, 90, -40, 0}}});
  int frames = 0, holes = 0, hitsRef = 0;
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
      }
    }
  }
  EXPECT_GT(frames, 150);
  EXPECT_GT(hitsRef, 1000);
  EXPECT_LE(holes, hitsRef / 200) << "holes where damaged tiles were";
  const auto& failed = caster.cache()->failedTiles();
  EXPECT_TRUE(failed.count({0, 5, 2}) || failed.count({0, 6, 2})) << failed.size() << " failed";
  EXPECT_GE(failed.size(), 2u);
  for (const auto& [l, tx, ty] : failed) EXPECT_LE(l, 1);
}
