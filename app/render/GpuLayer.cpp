#include "app/render/GpuLayer.h"

#include <algorithm>
#include <cstdio>

#include "app/render/GlTileSink.h"
#include "geo/Error.h"

namespace tc::render {

namespace {
// Integer textures with a linear filter are incomplete (texelFetch then reads 0); the arrays
// are read by texelFetch only.
void setNearest(const GlTexture& t) {
  glTextureParameteri(t.get(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t.get(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}
}  // namespace

TexelFormat texelFormatFor(clipmap::Texel t) {
  if (t == clipmap::Texel::Rgba8Srgb) return {GL_SRGB8_ALPHA8, GL_RGBA, GL_UNSIGNED_BYTE};
  return {GL_R32F, GL_RED, GL_FLOAT};
}

GpuLayer::GpuLayer(const clipmap::Store& store, TexelFormat format, int uploadThreads)
    : store_(store), format_(format), uploadThreads_(std::max(1, uploadThreads)) {
  const clipmap::Manifest& m = store.manifest();
  if (m.levelCount() > kMaxLevels) throw Error(store.path() + ": more than " + std::to_string(kMaxLevels) + " levels");
  tileMap_ = createTexture(GL_TEXTURE_2D);
  glTextureStorage2D(tileMap_.get(), 1, GL_R8UI, m.levels[0].tilesX, m.levels[0].tilesY);
  setNearest(tileMap_);
}

GpuLayer::~GpuLayer() {
  cache_.reset();  // joins the readers; releases its slots through the sink
  sink_.reset();
}

void GpuLayer::allocate(int slots, uint64_t perFrame, const std::string& need, const std::string& hint) {
  const clipmap::Manifest& m = store_.manifest();
  GLint maxLayers = 0;
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  if (slots > maxLayers)
    throw Error(store_.path() + ": " + need + " " + std::to_string(slots) + " array layers, this GPU has " +
                std::to_string(maxLayers) + "; " + hint);
  sink_.reset();  // it writes into the old array
  array_ = createTexture(GL_TEXTURE_2D_ARRAY);
  glTextureStorage3D(array_.get(), 1, format_.internalFormat, m.tileW, m.tileH, slots);
  setNearest(array_);
  slots_ = slots;
  // The ring holds three frames' uploads (a chunk is reused only once its fence has passed):
  // at least 16 tiles, at most what the slots hold or 4096.
  const uint64_t tile = m.tileBytes();
  const uint64_t bytes = std::min<uint64_t>(std::max<uint64_t>(perFrame, tile), uint64_t(slots) * tile);
  const int ring = int(std::min<uint64_t>(std::max<uint64_t>(16, 3 * bytes / tile), 4096));
  sink_ = std::make_unique<GlTileSink>(array_.get(), tileMap_.get(), m.tileW, m.tileH, m.levels[0].tilesX,
                                       m.levels[0].tilesY, ring, uploadThreads_, format_.format, format_.type);
}

void GpuLayer::stream(const clipmap::ClipmapConfig& cfg, const std::string& hint) {
  // The active areas' slots are fixed for the session; the cache fills them.
  const int slots = clipmap::planResidency(store_.manifest(), cfg.activeTiles, 0, 0).slotCount;
  allocate(slots, cfg.uploadBytesPerFrame, "the active areas need", hint);
  cache_ = std::make_unique<clipmap::ClipmapCache>(store_, cfg, *sink_);
}

clipmap::FrameStats GpuLayer::update(double col, double row) {
  const clipmap::FrameStats fs = cache_->update(col, row);
  bytesUploaded_ += fs.bytesUploaded;
  return fs;
}

void GpuLayer::makeResident(int activeTiles, double col, double row, const std::string& hint) {
  for (;;) {
    clipmap::ResidencyPlan plan = clipmap::planResidency(store_.manifest(), activeTiles, col, row, failed_);
    if (!array_.get() || int(slotKey_.size()) != plan.slotCount) {
      allocate(plan.slotCount, 0, "the resident tiles need", hint);
      slotKey_.assign(size_t(plan.slotCount), {-1, 0, 0});
    }
    if (!readSlots(plan)) continue;  // re-plan with the failure known
    plan_ = std::move(plan);
    break;
  }
  sink_->updateTileMap(plan_.lLow);
}

bool GpuLayer::readSlots(const clipmap::ResidencyPlan& plan) {
  const clipmap::Manifest& m = store_.manifest();
  std::vector<float> buf(size_t(m.tileW) * size_t(m.tileH));  // 4-byte texels of either kind
  bool newFailure = false;
  for (int l = 0; l < m.levelCount() && !newFailure; ++l) {
    const clipmap::LevelWindow& w = plan.levels[size_t(l)];
    for (int ty = w.y0; ty < w.y0 + w.ay; ++ty)
      for (int tx = w.x0; tx < w.x0 + w.ax; ++tx) {
        const clipmap::TileKey key{l, tx, ty};
        const int slot = w.slot(tx, ty);
        if (slotKey_[size_t(slot)] == key || failed_.count(key)) continue;
        const clipmap::TileStatus st = store_.readTile(l, tx, ty, buf.data());
        if (st != clipmap::TileStatus::Ok) {
          // Logged once; the tile map sends rays to the coarser level there (never a hole).
          std::fprintf(stderr, "terracast: %s: tile %d/%d/%d %s; using a coarser level there\n", store_.path().c_str(),
                       l, tx, ty, clipmap::toString(st));
          if (l == m.levelCount() - 1) throw Error(store_.path() + ": the top tile is damaged; nothing to render");
          failed_.insert(key);
          newFailure = true;
          continue;
        }
        sink_->uploadTile(slot, key, buf.data());
        sink_->flush();  // buf holds the next tile next
        slotKey_[size_t(slot)] = key;
        bytesUploaded_ += m.tileBytes();
      }
  }
  return !newFailure;
}

uint64_t GpuLayer::gpuBytes() const {
  const clipmap::Manifest& m = store_.manifest();
  return uint64_t(slots_) * m.tileBytes() + uint64_t(m.levels[0].tilesX) * uint64_t(m.levels[0].tilesY);
}

void GpuLayer::fillParams(LayerParams& p) const {
  const clipmap::Manifest& m = store_.manifest();
  const clipmap::ResidencyPlan& pl = plan();
  p.grid = {int(m.width), int(m.height)};
  p.tile = {m.tileW, m.tileH};
  p.levels = m.levelCount();
  p.allResident = pl.allResident ? 1 : 0;
  for (size_t l = 0; l < size_t(p.levels); ++l) {
    LevelParams& lp = p.level[l];
    lp.size = {int(m.levels[l].width), int(m.levels[l].height)};
    lp.area = {pl.levels[l].ax, pl.levels[l].ay};
    lp.slotBase = pl.levels[l].slotBase;
  }
}

void GpuLayer::bind(GLuint arrayUnit, GLuint mapUnit) const {
  glBindTextureUnit(arrayUnit, array_.get());
  glBindTextureUnit(mapUnit, tileMap_.get());
}

}  // namespace tc::render
