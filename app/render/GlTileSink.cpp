#include "app/render/GlTileSink.h"

#include <cstring>

#include "geo/Error.h"

namespace tc::render {

GlTileSink::GlTileSink(GLuint heights, GLuint tileMap, int tileW, int tileH, int tileMapW, int tileMapH, int ringTiles)
    : heights_(heights),
      tileMap_(tileMap),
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
}

GlTileSink::~GlTileSink() {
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
  std::memcpy(mapped_ + chunk * chunkBytes_, texels, chunkBytes_);
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, pbo_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage3D(heights_, 0, 0, 0, slot, tileW_, tileH_, 1, GL_RED, GL_FLOAT,
                      reinterpret_cast<const void*>(chunk * chunkBytes_));
  glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
  fences_[chunk] = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
}

void GlTileSink::releaseSlot(int) {}  // the slot's texels stay until overwritten; nothing refers to them

void GlTileSink::updateTileMap(const std::vector<uint8_t>& lLow) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(tileMap_, 0, 0, 0, mapW_, mapH_, GL_RED_INTEGER, GL_UNSIGNED_BYTE, lLow.data());
}

}  // namespace tc::render
