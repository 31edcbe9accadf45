#include "clipmap/ClipmapCache.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

#include "geo/Error.h"

namespace tc::clipmap {

const char* toString(TileState s) {
  switch (s) {
    case TileState::Absent:
      return "absent";
    case TileState::Loading:
      return "loading";
    case TileState::InRam:
      return "in RAM";
    case TileState::Resident:
      return "resident";
    case TileState::Failed:
      return "failed";
  }
  return "?";
}

namespace {
constexpr TileKey kNoTile{-1, 0, 0};
std::string mib(uint64_t b) {
  char s[32];
  std::snprintf(s, sizeof s, "%.1f MiB", double(b) / 1048576.0);
  return s;
}
}  // namespace

uint64_t ClipmapCache::pack(const TileKey& k) {
  const auto [l, x, y] = k;
  return uint64_t(l) << 56 | uint64_t(uint32_t(x) & 0xFFFFFFF) << 28 | uint64_t(uint32_t(y) & 0xFFFFFFF);
}

ClipmapCache::ClipmapCache(const Store& store, const ClipmapConfig& config, UploadSink& sink)
    : store_(store), cfg_(config), sink_(sink) {
  const Manifest& m = store.manifest();
  if (cfg_.activeTiles < 1 || cfg_.clipTiles < cfg_.activeTiles)
    throw Error("clipmap: need 1 <= active area <= clip area (got " + std::to_string(cfg_.activeTiles) + " and " +
                std::to_string(cfg_.clipTiles) + ")");
  // The active areas' slots are fixed for the session: toroidal addressing keeps each tile in
  // slot base + (ty mod ay) * ax + (tx mod ax) as the areas move.
  plan_ = planResidency(m, cfg_.activeTiles, 0, 0);
  plan_.allResident = false;
  slotOwner_.assign(size_t(plan_.slotCount), kNoTile);
  for (int l = 0; l < m.levelCount(); ++l) {
    const LevelInfo& li = m.levels[size_t(l)];
    const uint64_t clipTiles =
        uint64_t(std::min(cfg_.clipTiles, li.tilesX)) * uint64_t(std::min(cfg_.clipTiles, li.tilesY));
    ramNeeded_ += clipTiles * m.tileBytes();
  }
  vramNeeded_ = uint64_t(plan_.slotCount) * m.tileBytes() + plan_.lLow.size();
  if (cfg_.ramBudgetBytes && ramNeeded_ > cfg_.ramBudgetBytes)
    throw Error("--ram-budget " + mib(cfg_.ramBudgetBytes) + " is too small: a " + std::to_string(cfg_.clipTiles) +
                "x" + std::to_string(cfg_.clipTiles) + " clip area over " + std::to_string(m.levelCount()) +
                " levels of " + std::to_string(m.tileW) + "x" + std::to_string(m.tileH) + " tiles needs " +
                mib(ramNeeded_) + " (use a smaller --clip-area or a larger budget)");
  if (cfg_.vramBudgetBytes && vramNeeded_ > cfg_.vramBudgetBytes)
    throw Error("--vram-budget " + mib(cfg_.vramBudgetBytes) + " is too small: a " + std::to_string(cfg_.activeTiles) +
                "x" + std::to_string(cfg_.activeTiles) + " active area over " + std::to_string(m.levelCount()) +
                " levels needs " + mib(vramNeeded_) + " of tiles (use a smaller --active-area or a larger budget)");
  if (!(cfg_.hysteresisTiles >= 0 && cfg_.hysteresisTiles < 1))
    throw Error("clipmap: the hysteresis must be in [0, 1) tiles");
  clip_.resize(size_t(m.levelCount()));
  centreTile_.assign(size_t(m.levelCount()), {INT32_MIN, INT32_MIN});
  // Before the first frame: the top tile, synchronously (§3.4: a place always has a level).
  const int top = m.levelCount() - 1;
  auto texels = std::make_shared<std::vector<float>>(size_t(m.tileW) * size_t(m.tileH));
  const TileStatus st = store.readTile(top, 0, 0, texels->data());
  if (st != TileStatus::Ok) throw fileError(store.path(), std::string("the top tile is ") + toString(st));
  const TileKey topKey{top, 0, 0};
  const int slot = plan_.levels[size_t(top)].slot(0, 0);
  sink_.uploadTile(slot, topKey, texels->data());
  sink_.flush();
  slotOwner_[size_t(slot)] = topKey;
  entries_[pack(topKey)] = {TileState::Resident, 0, texels};
  top_ = texels;
  loader_ = std::make_unique<TileLoader>(store, cfg_.workers, cfg_.load);
  rebuildTileMap();
  sink_.updateTileMap(plan_.lLow);
}

ClipmapCache::~ClipmapCache() {
  loader_.reset();  // join the workers first: nothing may touch the entries afterwards
  for (size_t s = 0; s < slotOwner_.size(); ++s)
    if (std::get<0>(slotOwner_[s]) >= 0) sink_.releaseSlot(int(s));
}

void ClipmapCache::markFailed(const TileKey& key, TileStatus st, FrameStats& fs) {
  if (failed_.insert(key).second) {
    const auto [l, tx, ty] = key;
    std::fprintf(stderr, "terracast: %s: tile %d/%d/%d %s; using a coarser level there\n", store_.path().c_str(), l, tx,
                 ty, toString(st));
    ++fs.failedNew;
  }
  entries_[pack(key)] = {TileState::Failed, 0, nullptr};
}

FrameStats ClipmapCache::update(double centreCol, double centreRow) {
  const Manifest& m = store_.manifest();
  const int L = m.levelCount();
  FrameStats fs;
  bool changed = false;

  // 1. Move the areas.
  for (int l = 0; l < L; ++l) {
    // The centre tile follows the centre once it is more than the hysteresis beyond its border.
    const double s = std::ldexp(1.0, l);
    const double u = centreCol / s / m.tileW, v = centreRow / s / m.tileH;
    auto& [ctx, cty] = centreTile_[size_t(l)];
    if (ctx == INT32_MIN || std::abs(u - (ctx + 0.5)) > 0.5 + cfg_.hysteresisTiles) ctx = int(std::floor(u));
    if (cty == INT32_MIN || std::abs(v - (cty + 0.5)) > 0.5 + cfg_.hysteresisTiles) cty = int(std::floor(v));
    clip_[size_t(l)] = windowAround(m, l, cfg_.clipTiles, ctx, cty);
    const LevelWindow a = windowAround(m, l, cfg_.activeTiles, ctx, cty);
    plan_.levels[size_t(l)].x0 = a.x0;
    plan_.levels[size_t(l)].y0 = a.y0;
  }
  // 2. Evict what left the clip area (cancelling queued reads), free slots whose tile left the
  //    active area.
  for (auto it = entries_.begin(); it != entries_.end();) {
    const int l = int(it->first >> 56), tx = int((it->first >> 28) & 0xFFFFFFF), ty = int(it->first & 0xFFFFFFF);
    const TileKey key{l, tx, ty};
    Entry& e = it->second;
    if (e.state == TileState::Failed || clip_[size_t(l)].contains(tx, ty)) {
      ++it;
      continue;
    }
    if (e.state == TileState::Loading && loader_->cancel(key)) ++fs.cancelled;
    ++fs.evicted;
    it = entries_.erase(it);  // an in-flight read comes back stale and is dropped
  }
  for (size_t s = 0; s < slotOwner_.size(); ++s) {
    const TileKey owner = slotOwner_[s];
    const auto [l, tx, ty] = owner;
    if (l < 0 || plan_.levels[size_t(l)].contains(tx, ty)) continue;
    sink_.releaseSlot(int(s));
    slotOwner_[s] = kNoTile;
    auto it = entries_.find(pack(owner));
    if (it != entries_.end() && it->second.state == TileState::Resident) it->second.state = TileState::InRam;
    changed = true;
  }
  // 3. Take finished reads; drop the stale ones.
  for (TileResult& r : loader_->poll()) {
    auto it = entries_.find(pack(r.key));
    if (it == entries_.end() || it->second.state != TileState::Loading || it->second.generation != r.generation) {
      ++fs.staleDropped;
      continue;
    }
    if (r.status != TileStatus::Ok) {
      markFailed(r.key, r.status, fs);
      changed = true;
      continue;
    }
    it->second.state = TileState::InRam;
    it->second.texels = std::move(r.texels);
    ++fs.tilesLoaded;
  }
  // 4. Queue reads for the clip area, ring by ring around the centre tile of each level, and
  //    within a ring coarse levels first: the chain of tiles under the centre, top to level 0,
  //    comes first (what a frame after a jump needs), then the rings around it.
  for (int l = L - 1; l >= 0; --l) {
    const LevelWindow& c = clip_[size_t(l)];
    const double s = std::ldexp(1.0, l);
    const int ctx = int(std::floor(centreCol / s / m.tileW)), cty = int(std::floor(centreRow / s / m.tileH));
    for (int ty = c.y0; ty < c.y0 + c.ay; ++ty)
      for (int tx = c.x0; tx < c.x0 + c.ax; ++tx) {
        const TileKey key{l, tx, ty};
        Entry& e = entries_[pack(key)];
        if (e.state != TileState::Absent) continue;
        e.state = TileState::Loading;
        e.generation = nextGeneration_++;
        const int ring = std::max(std::abs(tx - ctx), std::abs(ty - cty));
        const double dx = (tx + 0.5) * m.tileW * s - centreCol, dy = (ty + 0.5) * m.tileH * s - centreRow;
        loader_->submit({key, e.generation, double(ring) * 1e15 + double(L - 1 - l) * 1e12 + std::hypot(dx, dy)});
      }
  }
  // 5. Upload into the active areas, top-down and nearest first, within the byte budget.
  const uint64_t tileBytes = m.tileBytes();
  for (int l = L - 1; l >= 0; --l) {
    const LevelWindow& a = plan_.levels[size_t(l)];
    std::vector<std::pair<double, TileKey>> order;
    const double s = std::ldexp(1.0, l);
    for (int ty = a.y0; ty < a.y0 + a.ay; ++ty)
      for (int tx = a.x0; tx < a.x0 + a.ax; ++tx) {
        const double dx = (tx + 0.5) * m.tileW * s - centreCol, dy = (ty + 0.5) * m.tileH * s - centreRow;
        order.push_back({std::hypot(dx, dy), {l, tx, ty}});
      }
    std::sort(order.begin(), order.end());
    for (const auto& [d, key] : order) {
      auto it = entries_.find(pack(key));
      if (it == entries_.end() || it->second.state != TileState::InRam) continue;
      const auto [kl0, ktx, kty] = key;
      if (kl0 < L - 1) {  // top-down: never ahead of the parent (a child alone is of no use)
        const LevelWindow& pa = plan_.levels[size_t(kl0 + 1)];
        const TileKey parent{kl0 + 1, ktx >> 1, kty >> 1};
        if (pa.contains(ktx >> 1, kty >> 1) && slotOwner_[size_t(pa.slot(ktx >> 1, kty >> 1))] != parent) continue;
      }
      if (fs.tilesUploaded > 0 && fs.bytesUploaded + tileBytes > cfg_.uploadBytesPerFrame) break;
      const auto [kl, tx, ty] = key;
      const int slot = a.slot(tx, ty);
      if (std::get<0>(slotOwner_[size_t(slot)]) >= 0) {  // cannot happen after step 2; kept safe
        auto old = entries_.find(pack(slotOwner_[size_t(slot)]));
        if (old != entries_.end()) old->second.state = TileState::InRam;
        sink_.releaseSlot(slot);
      }
      sink_.uploadTile(slot, key, it->second.texels->data());
      slotOwner_[size_t(slot)] = key;
      it->second.state = TileState::Resident;
      ++fs.tilesUploaded;
      fs.bytesUploaded += tileBytes;
      changed = true;
    }
  }
  if (fs.tilesUploaded > 0) sink_.flush();
  if (changed) {
    rebuildTileMap();
    sink_.updateTileMap(plan_.lLow);
    fs.tileMapChanged = true;
  }
  fs.pending = loader_->pending();
  return fs;
}

void ClipmapCache::rebuildTileMap() {
  computeLowLevels(plan_, [&](int l, int tx, int ty) {
    return slotOwner_[size_t(plan_.levels[size_t(l)].slot(tx, ty))] == TileKey{l, tx, ty};
  });
}

bool ClipmapCache::coarseCast(const double o[3], const double d[3], double S, double& col, double& row) const {
  const Manifest& m = store_.manifest();
  const int top = m.levelCount() - 1;
  const LevelInfo& li = m.levels[size_t(top)];
  const double s = std::ldexp(1.0, top);
  const double lo[3] = {0, 0, m.hMinM * S}, hi[3] = {double(m.width), double(m.height), m.hMaxM * S};
  double tIn = 0, tOut = 1e300;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0) {
      if (o[i] < lo[i] || o[i] > hi[i]) return false;
      continue;
    }
    const double a = (lo[i] - o[i]) / d[i], b = (hi[i] - o[i]) / d[i];
    tIn = std::max(tIn, std::min(a, b));
    tOut = std::min(tOut, std::max(a, b));
  }
  if (tIn > tOut) return false;
  int64_t cx = std::clamp<int64_t>(int64_t(std::floor((o[0] + tIn * d[0]) / s)), 0, li.width - 1);
  int64_t cy = std::clamp<int64_t>(int64_t(std::floor((o[1] + tIn * d[1]) / s)), 0, li.height - 1);
  double t = tIn;
  for (int step = 0; step < 4 * (m.tileW + m.tileH); ++step) {
    const double tx = d[0] > 0   ? ((double(cx) + 1) * s - o[0]) / d[0]
                      : d[0] < 0 ? (double(cx) * s - o[0]) / d[0]
                                 : 1e300;
    const double ty = d[1] > 0   ? ((double(cy) + 1) * s - o[1]) / d[1]
                      : d[1] < 0 ? (double(cy) * s - o[1]) / d[1]
                                 : 1e300;
    const double te = std::min({tx, ty, tOut});
    const float hv = (*top_)[size_t(cy) * size_t(m.tileW) + size_t(cx)];
    if (!std::isnan(hv)) {
      const double h = double(hv) * S, zen = o[2] + t * d[2], zex = o[2] + te * d[2];
      if (std::min(zen, zex) <= h) {
        const double th = zen > h ? t + (h - zen) / d[2] : t;
        col = o[0] + th * d[0];
        row = o[1] + th * d[1];
        return true;
      }
    }
    t = te;
    if (t >= tOut) return false;
    if (tx <= ty) cx += d[0] > 0 ? 1 : -1;
    if (ty <= tx) cy += d[1] > 0 ? 1 : -1;
    if (cx < 0 || cy < 0 || cx >= li.width || cy >= li.height) return false;
  }
  return false;
}

int ClipmapCache::lowLevelAt(double col, double row) const {
  const Manifest& m = store_.manifest();
  const int tx = std::clamp(int(std::floor(col / m.tileW)), 0, plan_.tileMapW - 1);
  const int ty = std::clamp(int(std::floor(row / m.tileH)), 0, plan_.tileMapH - 1);
  return plan_.lLow[size_t(ty) * size_t(plan_.tileMapW) + size_t(tx)];
}

TileState ClipmapCache::state(const TileKey& key) const {
  auto it = entries_.find(pack(key));
  return it == entries_.end() ? TileState::Absent : it->second.state;
}

size_t ClipmapCache::tilesInRam() const {
  size_t n = 0;
  for (const auto& [k, e] : entries_) n += (e.state == TileState::InRam || e.state == TileState::Resident) ? 1 : 0;
  return n;
}

size_t ClipmapCache::tilesResident() const {
  size_t n = 0;
  for (const TileKey& k : slotOwner_) n += std::get<0>(k) >= 0 ? 1 : 0;
  return n;
}

}  // namespace tc::clipmap
