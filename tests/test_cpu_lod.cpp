// The CPU reference's level of detail (app/reference, §3.4): l_opt in closed form, the levels a
// paper-rule cast stops at, the bias, l_low from a tile map. No GPU.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/RefcastSupport.h"

namespace {

using namespace tc::test;

TEST(CpuReference, LodOptimalClosedForm) {
  auto ts = hillsStore();
  const auto& m = ts->manifest();
  ASSERT_EQ(m.levelCount(), 5);
  // Straight down, fov 90, square image: a level-0 top face at depth D spans 1/(2D) of the
  // screen each way, A = 1/(4 D^2).
  auto camAt = [](double depth) { return lookCam({100.5, 100.5, depth}, {0, 0, -1}, 256, 256, 90); };
  const glm::dvec3 p{100.5, 100.5, 0};
  // Paper: l = -log2(A n m) = 2 log2(D) - 6; D = 2^4.25 gives 2.5.
  const Camera c1 = camAt(std::pow(2.0, 4.25));
  EXPECT_EQ(lodOptimal(c1, p, m, opts(LodRule::Paper)), 2);
  EXPECT_EQ(lodOptimal(c1, p, m, opts(LodRule::Paper, 0, 1, 1.0)), 3);
  EXPECT_EQ(lodOptimal(c1, p, m, opts(LodRule::Paper, 0, 1, -3.0)), 0);
  EXPECT_EQ(lodOptimal(c1, p, m, opts(LodRule::Paper, 0, 1, 10.0)), 4);
  EXPECT_EQ(lodOptimal(c1, p, m, opts(LodRule::Exact)), 0);
  // Pixel: l = 0.5 log2(1 / (A w h)) = log2(D) - 7; D = 2^9.5 gives 2.5.
  const Camera c2 = camAt(std::pow(2.0, 9.5));
  EXPECT_EQ(lodOptimal(c2, p, m, opts(LodRule::Pixel)), 2);
  EXPECT_EQ(lodOptimal(c2, p, m, opts(LodRule::Pixel, 0, 1, 0.75)), 3);
  // A corner behind the camera plane: 0.
  EXPECT_EQ(lodOptimal(c2, {100.5, 100.5, 2000}, m, opts(LodRule::Pixel, 0, 1, 10)), 0);
}

TEST(CpuReference, LodOptimalIsTheCellCornersForEveryPointOfTheCell) {
  // §3.4: kappa = (floor col, floor row, z), so l_opt is one value per cell, whatever the point
  // inside it. A camera 10 m above the hills looking north sees levels 0..4 within 120 cells, so
  // the continuous l_opt crosses several integers inside cells: a point's own projected box (no
  // floor) would give another level there.
  auto ts = hillsStore();
  const auto& m = ts->manifest();
  for (const LodRule rule : {LodRule::Paper, LodRule::Pixel}) {
    // (The pixel rule counts pixels: a small image makes its levels as coarse as the paper's.)
    const int w = rule == LodRule::Paper ? 64 : 8;
    const Camera cam = lookCam({128.3, 250.6, 16}, {0.1, 1, -0.4}, w, w * 3 / 4, 60);
    const CastOptions o = opts(rule);
    int cells = 0, same = 0, changes = 0, last = -1;
    for (int64_t cy = 246; cy > 120; --cy)
      for (int64_t cx = 127; cx <= 131; ++cx) {
        const int corner = lodOptimal(cam, {double(cx), double(cy), 6}, m, o);
        bool all = true;
        for (const double fx : {0.02, 0.5, 0.98})
          for (const double fy : {0.02, 0.5, 0.98})
            all = all && lodOptimal(cam, {double(cx) + fx, double(cy) + fy, 6}, m, o) == corner;
        ++cells;
        same += all;
        if (cx == 129) {
          changes += last >= 0 && corner != last;
          last = corner;
        }
      }
    EXPECT_EQ(same, cells) << (rule == LodRule::Paper ? "paper" : "pixel");
    EXPECT_GE(changes, 2) << "the sampled cells should span several levels";
  }
}

TEST(CpuReference, PaperLodLevelsFollowLodOptimal) {
  auto ts = hillsStore();
  const auto& m = ts->manifest();
  const Camera cam = lookCam({128, 250, 25}, {0, 1, -0.5}, 64, 48, 30);
  const CastOptions paper = opts(LodRule::Paper, kNoCap);
  const CastOptions exact = opts(LodRule::Exact, kNoCap);
  int hits = 0, equal = 0, coarse = 0, exactHits = 0;
  std::vector<int> levels(5, 0);
  double sumLevel = 0;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const CastHit h = castPixel(*ts->pyramid, cam, px, py, paper);
      const CastHit e = castPixel(*ts->pyramid, cam, px, py, exact);
      if (e.hit) {
        ++exactHits;
        // Coarser boxes contain the finer ones: a LOD hit exists and is no later.
        ASSERT_TRUE(h.hit) << px << "," << py;
        EXPECT_LE(h.t, e.t + 1e-9);
      }
      if (!h.hit) continue;
      ++hits;
      const int lOpt = lodOptimal(cam, {h.col, h.row, h.heightM}, m, paper);
      EXPECT_LE(h.level, lOpt) << px << "," << py;
      equal += h.level == lOpt;
      coarse += h.level > 0;
      levels[size_t(h.level)]++;
      sumLevel += h.level;
    }
  ASSERT_GT(exactHits, 1000);
  EXPECT_GE(equal, hits * 95 / 100);
  EXPECT_GT(coarse, hits / 2);
  int distinct = 0;
  for (int n : levels) distinct += n > 0;
  EXPECT_GE(distinct, 3) << "the view should span several levels";

  // A positive bias coarsens; a huge one stops at the top; a huge negative one is exact.
  double sumBiased = 0;
  int biasedHits = 0;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const CastHit b = castPixel(*ts->pyramid, cam, px, py, opts(LodRule::Paper, kNoCap, 1, 1.5));
      if (b.hit) {
        ++biasedHits;
        sumBiased += b.level;
      }
      const CastHit top = castPixel(*ts->pyramid, cam, px, py, opts(LodRule::Paper, kNoCap, 1, 100));
      if (top.hit) {
        EXPECT_EQ(top.level, 4);
      }
      const CastHit fine = castPixel(*ts->pyramid, cam, px, py, opts(LodRule::Paper, kNoCap, 1, -100));
      const CastHit e = castPixel(*ts->pyramid, cam, px, py, exact);
      ASSERT_EQ(fine.hit, e.hit);
      if (e.hit) {
        EXPECT_EQ(fine.level, 0);
        EXPECT_EQ(fine.t, e.t);
      }
    }
  EXPECT_GT(sumBiased / biasedHits, sumLevel / hits + 0.5);
}

TEST(CpuReference, LowLevelFromTileMap) {
  auto ts = hillsStore();
  const auto& m = ts->manifest();
  const int tilesX0 = m.levels[0].tilesX, tilesY0 = m.levels[0].tilesY;
  const Camera cam = lookCam({128, 128, 200}, {0.2, 0.1, -1}, 40, 40, 60);
  CastOptions o = opts(LodRule::Exact, kNoCap);
  o.lLow.assign(size_t(tilesX0 * tilesY0), 0);
  for (int ty = 0; ty < tilesY0; ++ty)
    for (int tx = 0; tx < tilesX0; ++tx) o.lLow[size_t(ty * tilesX0 + tx)] = uint8_t((tx + ty) % 4);
  int hits = 0, equal = 0;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const CastHit h = castPixel(*ts->pyramid, cam, px, py, o);
      if (!h.hit) continue;
      ++hits;
      const int64_t c = std::clamp<int64_t>(int64_t(std::floor(h.col)), 0, 255);
      const int64_t r = std::clamp<int64_t>(int64_t(std::floor(h.row)), 0, 255);
      const int lLow = o.lLow[size_t((r / 16) * tilesX0 + c / 16)];
      EXPECT_LE(h.level, lLow);
      equal += h.level == lLow;
    }
  ASSERT_GT(hits, 1000);
  EXPECT_GE(equal, hits * 90 / 100);
  // A uniform l_low is the level of every hit in exact mode.
  std::fill(o.lLow.begin(), o.lLow.end(), uint8_t(3));
  for (int px = 0; px < cam.width; ++px) {
    const CastHit h = castPixel(*ts->pyramid, cam, px, 20, o);
    if (h.hit) {
      EXPECT_EQ(h.level, 3);
    }
  }
  o.lLow.resize(3);
  EXPECT_THROW(castPixel(*ts->pyramid, cam, 0, 0, o), std::invalid_argument);
}

}  // namespace
