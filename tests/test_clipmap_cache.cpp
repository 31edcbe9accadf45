// The residency state machine without a GPU: a counting fake upload sink drives transitions,
// cancellation when the clip centre moves on, stale results, budgets, eviction order, failures
// and slot accounting. Also built with ThreadSanitizer (TC_SANITIZE=thread).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <thread>

#include "clipmap/ClipmapCache.h"
#include "clipmap/PyramidBuilder.h"
#include "geo/Error.h"
#include "tests/TestSupport.h"

using namespace tc;
using clipmap::TileKey;
using clipmap::TileState;

namespace {

/// Counts what the cache asks of the GPU and checks the slot protocol: a slot is uploaded only
/// when free, released only when used, and every upload has the tile's own texels.
class FakeSink final : public clipmap::UploadSink {
 public:
  explicit FakeSink(const clipmap::Store* store) : store_(store) {}
  void uploadTile(int slot, const TileKey& key, const float* texels) override {
    EXPECT_EQ(live_.count(slot), 0u) << "slot " << slot << " uploaded while in use";
    const auto [pl, px, py] = key;
    bool parentLive = pl == store_->manifest().levelCount() - 1;
    for (const auto& [s, k] : live_) parentLive = parentLive || k == TileKey{pl + 1, px >> 1, py >> 1};
    orphanUploads += parentLive ? 0 : 1;
    live_[slot] = key;
    ++uploads;
    pending_.push_back({key, texels});  // checked at flush: the texels must stay valid until then
    order.push_back(key);
  }
  void flush() override {
    const clipmap::Manifest& m = store_->manifest();
    std::vector<float> want(size_t(m.tileW) * size_t(m.tileH));
    for (const auto& [key, texels] : pending_) {
      const auto [l, tx, ty] = key;
      ASSERT_EQ(store_->readTile(l, tx, ty, want.data()), clipmap::TileStatus::Ok);
      EXPECT_EQ(std::memcmp(want.data(), texels, m.tileBytes()), 0) << "wrong texels for tile";
    }
    pending_.clear();
  }
  void releaseSlot(int slot) override {
    EXPECT_EQ(live_.count(slot), 1u) << "slot " << slot << " released while free";
    live_.erase(slot);
    ++releases;
  }
  void updateTileMap(const std::vector<uint8_t>& l) override {
    EXPECT_TRUE(pending_.empty()) << "tile map changed before the frame's uploads were flushed";
    lLow = l;
    ++tileMapUpdates;
  }
  size_t liveSlots() const { return live_.size(); }
  bool holds(int slot, const TileKey& k) const {
    auto it = live_.find(slot);
    return it != live_.end() && it->second == k;
  }

  int uploads = 0, releases = 0, tileMapUpdates = 0, orphanUploads = 0;
  std::vector<uint8_t> lLow;
  std::vector<TileKey> order;

 private:
  const clipmap::Store* store_;
  std::map<int, TileKey> live_;
  std::vector<std::pair<TileKey, const float*>> pending_;
};

/// A 1024 x 640 grid in 32-texel tiles: 32 x 20 level-0 tiles, 6 levels.
struct Fixture {
  test::TempDir tmp;
  std::unique_ptr<clipmap::Store> store;
  Fixture() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0, 100);
    std::vector<float> g(1024 * 640);
    for (auto& v : g) v = u(rng);
    test::MemorySource src(1024, 640, g);
    clipmap::BuildOptions bo;
    bo.tileSize = 32;
    clipmap::buildStore(src, tmp / "s.tcs", bo);
    store = std::make_unique<clipmap::Store>(clipmap::Store::open(tmp / "s.tcs"));
  }
};

/// Runs frames at a fixed centre until nothing is pending and nothing changes.
void settle(clipmap::ClipmapCache& c, double col, double row, int maxFrames = 2000) {
  // Settled: 10 quiet frames in a row (one quiet frame can fall between a reader finishing a tile
  // and posting it, which a slow sanitizer build on a loaded machine makes likely).
  for (int i = 0, quiet = 0; i < maxFrames; ++i) {
    const clipmap::FrameStats fs = c.update(col, row);
    quiet = fs.pending == 0 && fs.tilesUploaded == 0 && fs.tilesLoaded == 0 ? quiet + 1 : 0;
    if (quiet == 10) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  FAIL() << "did not settle";
}

}  // namespace

TEST(ClipmapCache, TopTileIsResidentBeforeTheFirstFrame) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 5;
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  const int top = f.store->manifest().levelCount() - 1;
  EXPECT_EQ(c.state({top, 0, 0}), TileState::Resident);
  EXPECT_EQ(sink.uploads, 1);
  ASSERT_FALSE(sink.lLow.empty());
  for (uint8_t v : sink.lLow) EXPECT_EQ(v, top);
}

TEST(ClipmapCache, SettlesToActiveAreaResidentAndClipAreaInRam) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 5;
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  const double col = 500, row = 300;  // level-0 tile (15, 9)
  settle(c, col, row);
  const clipmap::Manifest& m = f.store->manifest();
  size_t wantResident = 0, wantRam = 0;
  for (int l = 0; l < m.levelCount(); ++l) {
    const auto& li = m.levels[size_t(l)];
    wantResident += size_t(std::min(3, li.tilesX) * std::min(3, li.tilesY));
    wantRam += size_t(std::min(5, li.tilesX) * std::min(5, li.tilesY));
  }
  EXPECT_EQ(c.tilesResident(), wantResident);
  EXPECT_EQ(c.tilesInRam(), wantRam);
  EXPECT_EQ(sink.liveSlots(), wantResident);
  EXPECT_EQ(c.lowLevelAt(col, row), 0);  // full detail under the centre
  EXPECT_EQ(c.state({0, 15, 9}), TileState::Resident);
  EXPECT_EQ(c.state({0, 17, 9}), TileState::InRam);   // clip area, outside the active area
  EXPECT_EQ(c.state({0, 18, 9}), TileState::Absent);  // outside the clip area
  EXPECT_EQ(c.lowLevelAt(17 * 32 + 1, row), 1);       // level 1's active area covers it
  // Uploads went top-down: every tile's parent was on the GPU before it.
  EXPECT_EQ(sink.orphanUploads, 0);
}

TEST(ClipmapCache, ByteBudgetLimitsUploadsPerFrame) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 3;
  cfg.uploadBytesPerFrame = 2 * f.store->manifest().tileBytes();
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  int frames = 0;
  for (; frames < 3000; ++frames) {
    const clipmap::FrameStats fs = c.update(500, 300);
    EXPECT_LE(fs.tilesUploaded, 2);
    EXPECT_LE(fs.bytesUploaded, cfg.uploadBytesPerFrame);
    if (fs.pending == 0 && fs.tilesUploaded == 0 && fs.tilesLoaded == 0) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  EXPECT_GE(sink.uploads, 20);  // 3x3 on 4 levels, 3x2, 1 + the top: it took many frames
}

TEST(ClipmapCache, MovingOnCancelsEvictsAndReusesToroidalSlots) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 5;
  cfg.workers = 1;
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  settle(c, 100, 100);  // tile (3, 3)
  ASSERT_EQ(c.state({0, 3, 3}), TileState::Resident);
  const int slot = c.plan().levels[0].slot(3, 3);
  // Into the next tile east, past the hysteresis: column 2 leaves the active area, column 5
  // enters it in column 2's slot.
  settle(c, 100 + 48, 100);
  EXPECT_EQ(c.state({0, 2, 3}), TileState::InRam);  // still in the clip area, no longer resident
  EXPECT_EQ(c.state({0, 5, 3}), TileState::Resident);
  EXPECT_TRUE(sink.holds(c.plan().levels[0].slot(5, 3), TileKey{0, 5, 3}));
  EXPECT_EQ(c.plan().levels[0].slot(5, 3), c.plan().levels[0].slot(2, 3));  // toroidal reuse
  EXPECT_TRUE(sink.holds(slot, TileKey{0, 3, 3}));
  // Far away in one jump: queued reads for the old area are cancelled or come back stale.
  int cancelled = 0, stale = 0, evicted = 0;
  for (int i = 0; i < 3; ++i) {
    const double col = i % 2 ? 100 : 900, row = i % 2 ? 100 : 560;
    const clipmap::FrameStats fs = c.update(col, row);
    cancelled += fs.cancelled;
    stale += fs.staleDropped;
    evicted += fs.evicted;
  }
  EXPECT_GT(evicted, 0);
  EXPECT_GT(cancelled + stale, 0);
  settle(c, 900, 560);
  EXPECT_EQ(c.state({0, 3, 3}), TileState::Absent);  // evicted
  EXPECT_EQ(c.lowLevelAt(900, 560), 0);
  EXPECT_EQ(c.lowLevelAt(100, 100), c.plan().lLow[3 * 32 + 3]);
  EXPECT_GT(c.lowLevelAt(100, 100), 0);  // only coarse levels there now
}

TEST(ClipmapCache, CentreWaveringOnATileBorderMovesNothing) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 5;
  cfg.workers = 1;
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  settle(c, 127, 100);  // level-0 tile (3, 3), one texel from its east border
  const int uploads = sink.uploads;
  // Back and forth across the border by up to 6 texels (0.19 tile, inside the 0.25 hysteresis).
  int evicted = 0, loaded = 0;
  for (int i = 0; i < 200; ++i) {
    const clipmap::FrameStats fs = c.update(i % 2 ? 122 : 134, 100);
    evicted += fs.evicted;
    loaded += fs.tilesLoaded;
  }
  EXPECT_EQ(evicted, 0);
  EXPECT_EQ(loaded, 0);
  EXPECT_EQ(sink.uploads, uploads);
  // Without hysteresis the same wavering moves the areas back and forth.
  FakeSink sink0(f.store.get());
  cfg.hysteresisTiles = 0;
  clipmap::ClipmapCache c0(*f.store, cfg, sink0);
  settle(c0, 127, 100);
  for (int i = 0; i < 200; ++i) evicted += c0.update(i % 2 ? 122 : 134, 100).evicted;
  EXPECT_GT(evicted, 0);
  // Past it, the areas follow.
  settle(c, 150, 100);
  EXPECT_EQ(c.plan().levels[0].x0, 3);  // centred on tile 4 of a 3-wide area
}

TEST(ClipmapCache, BudgetsAreCheckedWithAClearMessage) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 5;
  cfg.clipTiles = 7;
  cfg.ramBudgetBytes = 10 * f.store->manifest().tileBytes();
  try {
    clipmap::ClipmapCache c(*f.store, cfg, sink);
    FAIL() << "expected a budget error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--ram-budget"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("7x7 clip area"), std::string::npos) << e.what();
  }
  cfg.ramBudgetBytes = 0;
  cfg.vramBudgetBytes = 1;
  EXPECT_THROW(clipmap::ClipmapCache(*f.store, cfg, sink), Error);
  cfg.vramBudgetBytes = 0;
  cfg.clipTiles = 3;  // smaller than the active area
  EXPECT_THROW(clipmap::ClipmapCache(*f.store, cfg, sink), Error);
  EXPECT_EQ(sink.uploads, 0);
}

TEST(ClipmapCache, DamagedTileIsFailedOnceAndTheCoarserLevelServesThere) {
  Fixture f;
  // Damage level-0 tile (15, 9) on disk before it is read.
  const clipmap::Manifest& m = f.store->manifest();
  {
    std::fstream s(f.tmp / "s.tcs/level_00.f32", std::ios::in | std::ios::out | std::ios::binary);
    s.seekp(std::streamoff((9 * m.levels[0].tilesX + 15) * m.tileBytes() + 40));
    s.write("garbage!", 8);
  }
  FakeSink sink(f.store.get());
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 5;
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  settle(c, 500, 300);
  EXPECT_EQ(c.state({0, 15, 9}), TileState::Failed);
  EXPECT_EQ(c.failedTiles().size(), 1u);
  EXPECT_EQ(c.lowLevelAt(500, 300), 1);       // the coarser level, never a hole
  EXPECT_EQ(c.lowLevelAt(500 + 32, 300), 0);  // the neighbours are fine
  // Moving away and back does not retry it (logged once).
  settle(c, 100, 100);
  settle(c, 500, 300);
  EXPECT_EQ(c.failedTiles().size(), 1u);
  EXPECT_EQ(c.lowLevelAt(500, 300), 1);
}

TEST(ClipmapCache, NoSlotLeakedAtTeardownUnderRandomFlights) {
  Fixture f;
  FakeSink sink(f.store.get());
  {
    clipmap::ClipmapConfig cfg;
    cfg.activeTiles = 3;
    cfg.clipTiles = 5;
    cfg.workers = 3;
    cfg.uploadBytesPerFrame = 3 * f.store->manifest().tileBytes();
    clipmap::ClipmapCache c(*f.store, cfg, sink);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(0, 1024), uy(0, 640);
    double col = 500, row = 300;
    for (int i = 0; i < 600; ++i) {
      if (i % 50 == 0) {  // a jump
        col = ux(rng);
        row = uy(rng);
      } else {  // a glide
        col = std::clamp(col + 7, 0.0, 1023.0);
        row = std::clamp(row + 3, 0.0, 639.0);
      }
      c.update(col, row);
      // Invariant: the tile map only claims what the sink holds.
      const clipmap::ResidencyPlan& p = c.plan();
      for (int ty = 0; ty < p.tileMapH; ty += 3)
        for (int tx = 0; tx < p.tileMapW; tx += 3) {
          const int low = p.lLow[size_t(ty * p.tileMapW + tx)];
          for (int l = low; l < int(p.levels.size()); ++l)
            ASSERT_TRUE(sink.holds(p.levels[size_t(l)].slot(tx >> l, ty >> l), TileKey{l, tx >> l, ty >> l}))
                << "tile map points at a tile the GPU does not hold";
        }
      EXPECT_LE(c.tilesResident(), size_t(c.slotCount()));
    }
  }
  EXPECT_EQ(sink.liveSlots(), 0u);
  EXPECT_EQ(sink.uploads, sink.releases);
}

namespace {

/// One frame's record of a run: what the cache did, and the tiles it uploaded.
struct FrameRecord {
  int loaded = 0, uploaded = 0, stale = 0, cancelled = 0;
  size_t pending = 0;
  std::vector<TileKey> uploads;
  bool operator==(const FrameRecord&) const = default;
};

/// A flight of glides and jumps over the fixture's grid (the same path every call).
std::vector<FrameRecord> flyRecorded(const Fixture& f, const clipmap::ClipmapConfig& cfg, int frames, bool jitter) {
  FakeSink sink(f.store.get());
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  std::mt19937 path(5), noise(unsigned(std::chrono::steady_clock::now().time_since_epoch().count()));
  std::uniform_real_distribution<double> ux(0, 1024), uy(0, 640);
  std::uniform_int_distribution<int> us(0, 400);
  double col = 500, row = 300;
  std::vector<FrameRecord> out;
  for (int i = 0; i < frames; ++i) {
    if (i % 60 == 0) {
      col = ux(path);
      row = uy(path);
    } else {
      col = std::clamp(col + 9, 0.0, 1023.0);
      row = std::clamp(row + 4, 0.0, 639.0);
    }
    const size_t before = sink.order.size();
    const clipmap::FrameStats fs = c.update(col, row);
    out.push_back({fs.tilesLoaded, fs.tilesUploaded, fs.staleDropped, fs.cancelled, fs.pending,
                   std::vector<TileKey>(sink.order.begin() + long(before), sink.order.end())});
    // The workers' timing varies from run to run (and here on purpose).
    if (jitter) std::this_thread::sleep_for(std::chrono::microseconds(us(noise)));
  }
  return out;
}

}  // namespace

TEST(ClipmapCache, FrameLoadModelLoadsTheSameTilesInTheSameFramesEveryRun) {
  Fixture f;
  clipmap::ClipmapConfig cfg;
  cfg.activeTiles = 3;
  cfg.clipTiles = 5;
  cfg.workers = 3;
  cfg.uploadBytesPerFrame = 4 * f.store->manifest().tileBytes();
  cfg.load.frameLocked = true;
  cfg.load.latencyFrames = 3;
  cfg.load.tilesPerFrame = 5;
  const std::vector<FrameRecord> a = flyRecorded(f, cfg, 240, false), b = flyRecorded(f, cfg, 240, true);
  ASSERT_EQ(a.size(), b.size());
  int loaded = 0, stale = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i], b[i]) << "frame " << i << ": loaded " << a[i].loaded << " vs " << b[i].loaded << ", uploaded "
                          << a[i].uploaded << " vs " << b[i].uploaded;
    // The model's bandwidth: at most tilesPerFrame results a frame, none before the latency.
    EXPECT_LE(a[i].loaded + a[i].stale, cfg.load.tilesPerFrame);
    if (i < size_t(cfg.load.latencyFrames)) {
      EXPECT_EQ(a[i].loaded + a[i].stale, 0) << "frame " << i;
    }
    loaded += a[i].loaded;
    stale += a[i].stale;
  }
  EXPECT_GT(loaded, 100);  // the flight moved a lot of tiles (and some came back for a centre gone by)
  EXPECT_GT(stale, 0);
  // It still settles: everything wanted arrives, at the model's pace.
  FakeSink sink(f.store.get());
  clipmap::ClipmapCache c(*f.store, cfg, sink);
  int frames = 0;
  for (int quiet = 0; frames < 400 && quiet < 5; ++frames) {
    const clipmap::FrameStats fs = c.update(500, 300);
    quiet = fs.pending == 0 && fs.tilesUploaded == 0 && fs.tilesLoaded == 0 ? quiet + 1 : 0;
  }
  EXPECT_LT(frames, 400);
  EXPECT_EQ(c.lowLevelAt(500, 300), 0);
}

TEST(ClipmapCache, CoarseCastFindsTheTopLevelBoxUnderTheRay) {
  Fixture f;
  FakeSink sink(f.store.get());
  clipmap::ClipmapCache c(*f.store, {}, sink);
  const clipmap::Manifest& m = f.store->manifest();
  double col = 0, row = 0;
  // Straight down onto (300.5, 200.5): the top box there is hit right below.
  const double o[3] = {300.5, 200.5, 1000}, down[3] = {0, 0, -1};
  ASSERT_TRUE(c.coarseCast(o, down, 1.0, col, row));
  EXPECT_DOUBLE_EQ(col, 300.5);
  EXPECT_DOUBLE_EQ(row, 200.5);
  // A level ray above every box misses; one aimed down across the grid lands inside it.
  const double level[3] = {1, 0, 0};
  const double high[3] = {-10, 100, m.hMaxM + 5};
  EXPECT_FALSE(c.coarseCast(high, level, 1.0, col, row));
  const double slant[3] = {0.7071, 0.0, -0.7071};
  const double from[3] = {-50, 320, 150};
  ASSERT_TRUE(c.coarseCast(from, slant, 1.0, col, row));
  EXPECT_GT(col, 0);
  EXPECT_LT(col, 1024);
  EXPECT_NEAR(row, 320, 1e-9);
}

TEST(ClipmapCache, CoarseCastWalksTheTopLevelToTheFirstBoxItMeets) {
  // Flat ground at 0 m but for a 500 m wall over columns 640..671 (top-level cell 20 of 32): rays
  // over the ground must walk cell after cell of the top level and stop at the wall's face.
  test::TempDir tmp;
  std::vector<float> g(1024 * 640, 0.f);
  for (int r = 0; r < 640; ++r)
    for (int c = 640; c < 672; ++c) g[size_t(r * 1024 + c)] = 500.f;
  test::MemorySource src(1024, 640, g);
  clipmap::BuildOptions bo;
  bo.tileSize = 32;
  clipmap::buildStore(src, tmp / "wall.tcs", bo);
  const clipmap::Store store = clipmap::Store::open(tmp / "wall.tcs");
  ASSERT_EQ(store.manifest().levelCount(), 6);
  FakeSink sink(&store);
  clipmap::ClipmapCache c(store, {}, sink);
  double col = 0, row = 0;
  const double east[3] = {1, 0, 0}, west[3] = {-1, 0, 0}, slant[3] = {1, 0.3, 0};
  const double low[3] = {10, 300.5, 100}, fromEast[3] = {1000, 50.25, 100};
  ASSERT_TRUE(c.coarseCast(low, east, 1.0, col, row));
  EXPECT_DOUBLE_EQ(col, 640);
  EXPECT_DOUBLE_EQ(row, 300.5);
  ASSERT_TRUE(c.coarseCast(fromEast, west, 1.0, col, row));
  EXPECT_DOUBLE_EQ(col, 672);
  EXPECT_DOUBLE_EQ(row, 50.25);
  ASSERT_TRUE(c.coarseCast(low, slant, 1.0, col, row));  // across rows of top cells too
  EXPECT_NEAR(col, 640, 1e-9);
  EXPECT_NEAR(row, 300.5 + 0.3 * 630, 1e-9);
  // From outside the grid, coming down: over 690 columns of ground, then the wall at 381 m.
  const double high[3] = {-50, 100.5, 450}, down[3] = {1, 0, -0.1};
  ASSERT_TRUE(c.coarseCast(high, down, 1.0, col, row));
  EXPECT_NEAR(col, 640, 1e-9);
  // Above the wall: nothing to meet. With heights scaled by 0.1 the wall is 50 m: passed over.
  const double over[3] = {10, 300.5, 600};
  EXPECT_FALSE(c.coarseCast(over, east, 1.0, col, row));
  EXPECT_FALSE(c.coarseCast(low, east, 0.1, col, row));
}

// The tile map's definition, per level-0 tile: the lowest level whose covering tile and every
// coarser one are inside their windows and resident. The fast block fill must match it exactly.
TEST(Residency, LowLevelsMatchThePerTileDefinition) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const int W = 1 + int(rng() % 90), H = 1 + int(rng() % 70);
    clipmap::ResidencyPlan plan;
    plan.tileMapW = W;
    plan.tileMapH = H;
    int tw = W, th = H;
    for (int l = 0;; ++l) {
      clipmap::LevelWindow w;
      w.ax = std::min(tw, 1 + int(rng() % 6));
      w.ay = std::min(th, 1 + int(rng() % 6));
      w.x0 = int(rng() % unsigned(tw - w.ax + 1));
      w.y0 = int(rng() % unsigned(th - w.ay + 1));
      plan.levels.push_back(w);
      if (tw == 1 && th == 1) break;
      tw = (tw + 1) / 2;
      th = (th + 1) / 2;
    }
    const unsigned salt = unsigned(rng());
    auto resident = [&](int l, int tx, int ty) {
      return ((unsigned(l) * 73856093u ^ unsigned(tx) * 19349663u ^ unsigned(ty) * 83492791u) ^ salt) % 5 != 0;
    };
    clipmap::computeLowLevels(plan, resident);
    const int top = int(plan.levels.size()) - 1;
    for (int ty = 0; ty < H; ++ty)
      for (int tx = 0; tx < W; ++tx) {
        int low = top;
        for (int l = top - 1; l >= 0; --l) {
          if (!plan.levels[size_t(l)].contains(tx >> l, ty >> l) || !resident(l, tx >> l, ty >> l)) break;
          low = l;
        }
        ASSERT_EQ(int(plan.lLow[size_t(ty) * size_t(W) + size_t(tx)]), low)
            << "trial " << trial << " tile " << tx << "," << ty;
      }
  }
}
