#pragma once
// The GL side of clipmap residency: tiles go into the height texture array through a
// persistently mapped pixel-unpack ring buffer, the tile map into its R8UI texture. A frame's
// uploads are batched: flush() copies them into the ring on several threads at once (the copy
// into write-combined memory is what a burst of uploads costs the render thread), then issues
// the transfers, which run asynchronously. GL calls on the GL thread only.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "app/render/GlObjects.h"
#include "clipmap/ClipmapCache.h"

namespace tc::render {

class GlTileSink final : public clipmap::UploadSink {
 public:
  /// heights: R32F array of tileW x tileH layers; tileMap: R8UI tilesX0 x tilesY0. ringTiles:
  /// tiles the ring holds (each chunk is reused only after its fence has passed). copyThreads:
  /// threads copying a frame's tiles into the ring, the GL thread included (1 = it alone).
  /// format/type: how a tile's 4-byte texels are given (GL_RED/GL_FLOAT heights, GL_RGBA/
  /// GL_UNSIGNED_BYTE sRGB colour).
  GlTileSink(GLuint heights, GLuint tileMap, int tileW, int tileH, int tileMapW, int tileMapH, int ringTiles,
             int copyThreads, GLenum format = GL_RED, GLenum type = GL_FLOAT);
  ~GlTileSink() override;

  void uploadTile(int slot, const clipmap::TileKey& key, const float* texels) override;
  void releaseSlot(int slot) override;
  void updateTileMap(const std::vector<uint8_t>& lLow) override;
  void flush() override;

  /// Times a chunk was still in flight and the CPU had to wait for it (should stay 0).
  int ringWaits() const { return ringWaits_; }

 private:
  struct Pending {
    int slot;
    size_t chunk;
    const float* texels;
  };
  void copyPieces();  ///< takes pieces of the current batch until none is left

  GLuint heights_, tileMap_;
  GLenum format_, type_;
  int tileW_, tileH_, mapW_, mapH_;
  size_t chunkBytes_;
  GLuint pbo_ = 0;
  char* mapped_ = nullptr;
  std::vector<GLsync> fences_;
  size_t next_ = 0;
  int ringWaits_ = 0;
  std::vector<Pending> pending_;
  // The copy pool: a batch is cut into pieces; the helpers and the GL thread take them in turn.
  std::vector<std::thread> helpers_;
  std::mutex mu_;
  std::condition_variable wake_, done_;
  uint64_t batch_ = 0;  ///< bumped per flush; helpers run once per batch
  int busy_ = 0;        ///< helpers still copying the current batch
  bool stop_ = false;
  std::atomic<size_t> nextPiece_{0};
  size_t pieceCount_ = 0;
};

}  // namespace tc::render
