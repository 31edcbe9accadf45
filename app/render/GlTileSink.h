#pragma once
// The GL side of clipmap residency: tiles go into the height texture array through a
// persistently mapped pixel-unpack ring buffer (the copy into the ring is the only CPU work;
// the transfer is asynchronous), the tile map into its R8UI texture. GL thread only.

#include <vector>

#include "app/render/GlObjects.h"
#include "clipmap/ClipmapCache.h"

namespace tc::render {

class GlTileSink final : public clipmap::UploadSink {
 public:
  /// heights: R32F array of tileW x tileH layers; tileMap: R8UI tilesX0 x tilesY0. ringTiles:
  /// tiles the ring holds (each chunk is reused only after its fence has passed).
  GlTileSink(GLuint heights, GLuint tileMap, int tileW, int tileH, int tileMapW, int tileMapH, int ringTiles);
  ~GlTileSink() override;

  void uploadTile(int slot, const clipmap::TileKey& key, const float* texels) override;
  void releaseSlot(int slot) override;
  void updateTileMap(const std::vector<uint8_t>& lLow) override;

  /// Times a chunk was still in flight and the CPU had to wait for it (should stay 0).
  int ringWaits() const { return ringWaits_; }

 private:
  GLuint heights_, tileMap_;
  int tileW_, tileH_, mapW_, mapH_;
  size_t chunkBytes_;
  GLuint pbo_ = 0;
  char* mapped_ = nullptr;
  std::vector<GLsync> fences_;
  size_t next_ = 0;
  int ringWaits_ = 0;
};

}  // namespace tc::render
