#include "app/render/GlTileSink.h"

#include <algorithm>
#include <cstring>

#include "geo/Error.h"

namespace tc::render {

namespace {
constexpr size_t kPieceBytes = 256 * 1024;  // a tile is cut into pieces this large for the copy pool
}

GlTileSink::GlTileSink(GLuint heights, GLuint tileMap, int tileW, int tileH, int tileMapW, int tileMapH, int ringTiles,
                       int copyThreads, GLenum format, GLenum type)
    : heights_(heights),
      tileMap_(tileMap),
      format_(format),
      type_(type),
      tileW_(tileW),
      tileH_(tileH),
      mapW_(tileMapW),
      mapH_(tileMapH),
      chunkBytes_(size_t(tileW) * size_t(tileH) * sizeof(float)),
      fences_(size_t(std::max(ringTiles, 2)), nullptr) {
  glCreateBuffers(1, &pbo_);
  const GLbitfield flags = GL_MAP_WRITE_BIT | GL_MAP_PERSISTENT_BIT | GL_MAP_COHERENT_BIT;
  glNamedBufferStorage(pbo_, GLsizeiptr(chunkBytes_ * fences_.size()), nullptr, flags);
  mapped_ = static_cast<char*>(glMapNamedBufferRange(pbo_, 0, GLsizeiptr(chunkBytes_ * fences_.size()), flags));
  if (!mapped_) throw Error("GL: cannot map the tile upload buffer");
  for (int i = 1; i < copyThreads; ++i)
    helpers_.emplace_back([this] {
      uint64_t seen = 0;
      for (;;) {
        {
          std::unique_lock<std::mutex> lk(mu_);
          wake_.wait(lk, [&] { return stop_ || batch_ != seen; });
          if (stop_) return;
          seen = batch_;
        }
        copyPieces();
        std::lock_guard<std::mutex> lk(mu_);
        if (--busy_ == 0) done_.notify_one();
      }
    });
}

GlTileSink::~GlTileSink() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : helpers_) t.join();
  for (GLsync f : fences_)
    if (f) glDeleteSync(f);
  glUnmapNamedBuffer(pbo_);
  glDeleteBuffers(1, &pbo_);
}

void GlTileSink::uploadTile(int slot, const clipmap::TileKey&, const float* texels) {
  const size_t chunk = next_;
  next_ = (next_ + 1) % fences_.size();
  if (GLsync& f = fences_[chunk]) {
    // The chunk's previous transfer must have been consumed before it is overwritten.
    if (glClientWaitSync(f, 0, 0) == GL_TIMEOUT_EXPIRED) {
      ++ringWaits_;
      glClientWaitSync(f, GL_SYNC_FLUSH_COMMANDS_BIT, 1'000'000'000);
    }
    glDeleteSync(f);
    f = nullptr;
  }
  if (pending_.size() + 1 >= fences_.size()) flush();  // never lap the ring within one batch
  pending_.push_back({slot, chunk, texels});
}

void GlTileSink::copyPieces() {
  const size_t perTile = (chunkBytes_ + kPieceBytes - 1) / kPieceBytes;
  for (size_t i; (i = nextPiece_.fetch_add(1)) < pieceCount_;) {
    const Pending& p = pending_[i / perTile];
    const size_t off = (i % perTile) * kPieceBytes, n = std::min(kPieceBytes, chunkBytes_ - off);
    std::memcpy(mapped_ + p.chunk * chunkBytes_ + off, reinterpret_cast<const char*>(p.texels) + off, n);
  }
}

void GlTileSink::flush() {
  if (pending_.empty()) return;
  const size_t perTile = (chunkBytes_ + kPieceBytes - 1) / kPieceBytes;
  pieceCount_ = pending_.size() * perTile;
  nextPiece_ = 0;
  if (!helpers_.empty() && pieceCount_ > 1) {
    {
      std::lock_guard<std::mutex> lk(mu_);
      busy_ = int(helpers_.size());
      ++batch_;
    }
    wake_.notify_all();
    copyPieces();
    std::unique_lock<std::mutex> lk(mu_);
    done_.wait(lk, [&] { return busy_ == 0; });
  } else {
    copyPieces();
  }
  // The writes are complete (and coherent) before the commands that read them are issued.
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (const Pending& p : pending_) {
    glTextureSubImage3D(heights_, 0, 0, 0, p.slot, tileW_, tileH_, 1, format_, type_,
                        reinterpret_cast<const void*>(p.chunk * chunkBytes_));
    fences_[p.chunk] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
  }
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  pending_.clear();
}

void GlTileSink::releaseSlot(int) {}  // the slot's texels stay until overwritten; nothing refers to them

void GlTileSink::updateTileMap(const std::vector<uint8_t>& lLow) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(tileMap_, 0, 0, 0, mapW_, mapH_, GL_RED_INTEGER, GL_UNSIGNED_BYTE, lLow.data());
}

}  // namespace tc::render
