#include "clipmap/ColorLayer.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "clipmap/Crc32.h"
#include "clipmap/Manifest.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "geo/InputFile.h"
#include "layers/Colormap.h"

namespace fs = std::filesystem;

namespace tc::clipmap {

namespace {

const std::array<float, 256>& decodeLut() {
  static const std::array<float, 256> lut = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[size_t(i)] = layers::srgbToLinear(float(i) / 255.f);
    return t;
  }();
  return lut;
}

uint8_t encode(float linear) { return uint8_t(std::lround(layers::linearToSrgb(linear) * 255.f)); }

}  // namespace

std::string colorLayerDir(const std::string& storeDir, const std::string& name) {
  return storeDir + "/color/" + name + ".tcs";
}

std::vector<std::string> listColorLayers(const std::string& storeDir) {
  std::vector<std::string> out;
  const std::string dir = storeDir + "/color";
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return out;  // no colour layers (or STORE is not a directory)
    throw openError(dir, "directory of colour layers", errno);
  }
  if (!S_ISDIR(st.st_mode)) return out;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::directory_entry& e = *it;
    if (e.path().extension() != ".tcs") continue;
    // A layer is a directory with a manifest; a link loop (or an unreadable entry) where a layer
    // would be is an error, not an absent layer.
    const std::string p = e.path().string();
    if (::stat(p.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;  // a dangling link: no layer
      throw openError(p, "colour layer", errno);
    }
    if (!S_ISDIR(st.st_mode)) continue;
    const std::string mp = p + "/" + kManifestName;
    if (::stat(mp.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;  // not a layer (yet)
      throw openError(mp, "store manifest", errno);
    }
    out.push_back(e.path().stem().string());
  }
  if (ec) throw fileError(dir, "cannot list the colour layers: " + ec.message());
  std::sort(out.begin(), out.end());
  return out;
}

void reduceLinear2x2(const uint8_t* child, int64_t cw, int64_t rows, uint8_t* parent) {
  const auto& lut = decodeLut();
  const int64_t pw = (cw + 1) / 2, pr = (rows + 1) / 2;
  for (int64_t y = 0; y < pr; ++y)
    for (int64_t x = 0; x < pw; ++x) {
      float sum[3] = {0, 0, 0}, cover = 0;
      int n = 0;
      for (int64_t dy = 0; dy < 2; ++dy)
        for (int64_t dx = 0; dx < 2; ++dx) {
          const int64_t cx = 2 * x + dx, cy = 2 * y + dy;
          if (cx >= cw || cy >= rows) continue;
          const uint8_t* t = child + 4 * (cy * cw + cx);
          const float a = float(t[3]) / 255.f;
          for (int c = 0; c < 3; ++c) sum[c] += a * lut[t[c]];
          cover += a;
          ++n;
        }
      uint8_t* o = parent + 4 * (y * pw + x);
      for (int c = 0; c < 3; ++c) o[c] = cover > 0 ? encode(sum[c] / cover) : 0;
      o[3] = uint8_t(std::lround(255.f * cover / float(n)));
    }
}

BuildStats buildColorLayer(const layers::ColorImage& img, const std::string& outDir, int tileSize, bool force,
                           const std::atomic<bool>* cancel) {
  layers::ColorImageSource src(img);
  return buildColorLayer(src, outDir, tileSize, force, cancel);
}

namespace {

/// One level of the colour pyramid being built: its file, and the band of tile rows in hand.
struct ColorLevel {
  LevelInfo info;
  std::vector<uint8_t> band;  ///< info.width x tileSize texels, RGBA8
  int64_t rowsInBand = 0;
  int nextTileRow = 0;
  int fd = -1;
  std::string path;
  ~ColorLevel() {
    if (fd >= 0) ::close(fd);
  }
};

void pwriteAll(int fd, const uint8_t* p, size_t n, off_t off, const std::string& path) {
  size_t done = 0;
  while (done < n) {
    const ssize_t w = ::pwrite(fd, p + done, n - done, off + off_t(done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw fileError(path, std::string("write failed: ") + std::strerror(errno));
    done += size_t(w);
  }
}

}  // namespace

namespace {

/// The pyramid of `src` (draw null: level 0 read, each parent reduced from its children) or of
/// `draw` (every level drawn afresh).
BuildStats buildLayer(layers::ColorSource& src, const DrawLevelRows* draw, const std::string& outDir, int tileSize,
                      bool force, const std::atomic<bool>* cancel) {
  if (tileSize < 16 || tileSize > 8192 || tileSize % 2) throw Error("--tile-size must be even and in 16..8192");
  std::error_code ec;
  fs::create_directories(fs::path(outDir).parent_path(), ec);
  return buildAtomically(outDir, force, [&](const std::string& tmp) {
    Manifest m;
    m.texel = Texel::Rgba8Srgb;
    m.source = src.source;
    m.crs = src.crs;
    m.transform = src.transform;
    m.width = src.width;
    m.height = src.height;
    m.tileW = m.tileH = tileSize;
    m.hMinM = m.hMaxM = 0;  // not heights
    m.overlay = draw != nullptr;
    const int L = levelCountFor(src.width, src.height, tileSize, tileSize);
    const size_t tileBytes = m.tileBytes();
    // Out of core (issue 13): each level holds one band of tile rows; a full band becomes its
    // tiles (written at their index) and, reduced 2x2 in linear light, half a band of the level
    // above. Memory: about 2 x width x tileSize x 4 bytes, whatever the image's height.
    std::vector<std::unique_ptr<ColorLevel>> levels;
    for (int l = 0; l < L; ++l) {
      auto lv = std::make_unique<ColorLevel>();
      lv->info = levelInfoFor(src.width, src.height, tileSize, tileSize, l);
      lv->band.assign(size_t(lv->info.width) * size_t(tileSize) * 4, 0);
      lv->path = tmp + "/" + levelFileName(l, m.texel);
      lv->fd = ::open(lv->path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (lv->fd < 0) throw fileError(lv->path, std::string("cannot create: ") + std::strerror(errno));
      const off_t size = off_t(uint64_t(lv->info.tilesX) * uint64_t(lv->info.tilesY) * tileBytes);
      if (::ftruncate(lv->fd, size) != 0) throw fileError(lv->path, std::string("cannot size: ") + std::strerror(errno));
      m.levels.push_back(lv->info);
      m.tiles.emplace_back(size_t(lv->info.tilesX) * size_t(lv->info.tilesY));
      levels.push_back(std::move(lv));
    }
    BuildStats st;
    std::vector<uint8_t> tile(tileBytes);
    std::function<void(int)> emit = [&](int l) {
      ColorLevel& lv = *levels[size_t(l)];
      const int ty = lv.nextTileRow;
      const int64_t rows = lv.rowsInBand, w = lv.info.width;
      for (int tx = 0; tx < lv.info.tilesX; ++tx) {
        std::fill(tile.begin(), tile.end(), uint8_t(0));  // padding: transparent black
        const int64_t x0 = int64_t(tx) * tileSize, n = std::min<int64_t>(tileSize, w - x0);
        for (int64_t r = 0; r < rows; ++r)
          std::memcpy(tile.data() + size_t(r) * size_t(tileSize) * 4, lv.band.data() + size_t(r * w + x0) * 4,
                      size_t(n) * 4);
        TileInfo& t = m.tiles[size_t(l)][size_t(ty) * size_t(lv.info.tilesX) + size_t(tx)];
        t.minM = t.maxM = NAN;
        t.crc = crc32(tile.data(), tileBytes);
        // A drawn layer's empty tile stays a hole in the sized file (reads as zeros): a sparse
        // overlay takes the disk its features cover.
        ++st.tiles;
        if (draw && std::all_of(tile.begin(), tile.end(), [](uint8_t b) { return b == 0; })) continue;
        pwriteAll(lv.fd, tile.data(), tileBytes, off_t((uint64_t(ty) * uint64_t(lv.info.tilesX) + uint64_t(tx)) * tileBytes),
                  lv.path);
      }
      if (!draw && size_t(l) + 1 < levels.size()) {
        ColorLevel& up = *levels[size_t(l) + 1];
        // tileSize is even and every band but a level's last is full: band ty fills rows
        // [(ty % 2) * tileSize / 2, ...) of the parent band.
        reduceLinear2x2(lv.band.data(), w, rows, up.band.data() + size_t(up.rowsInBand * up.info.width) * 4);
        up.rowsInBand += (rows + 1) / 2;
        const int64_t upDone = int64_t(up.nextTileRow) * tileSize + up.rowsInBand;
        if (up.rowsInBand == tileSize || upDone == up.info.height) emit(l + 1);
      }
      lv.rowsInBand = 0;
      lv.nextTileRow++;
    };
    for (int l = 0; l < (draw ? L : 1); ++l) {
      ColorLevel& lv = *levels[size_t(l)];
      for (int ty = 0; ty < lv.info.tilesY; ++ty) {
        if (cancel && cancel->load()) throw Error(outDir + ": build interrupted");
        const int64_t row0 = int64_t(ty) * tileSize, rows = std::min<int64_t>(tileSize, lv.info.height - row0);
        if (draw) {
          std::fill(lv.band.begin(), lv.band.end(), uint8_t(0));
          (*draw)(l, row0, rows, lv.band.data());
        } else {
          src.readRows(row0, rows, lv.band.data());
        }
        lv.rowsInBand = rows;
        emit(l);
      }
    }
    for (const auto& lv : levels) {
      if (::fsync(lv->fd) != 0) throw fileError(lv->path, "fsync failed");
      st.bytes += uint64_t(lv->info.tilesX) * uint64_t(lv->info.tilesY) * tileBytes;
    }
    st.levels = L;
    const std::string text = m.serialize();
    geo::writeFileAtomically(tmp + "/" + kManifestName, text);
    return st;
  });
}

}  // namespace

BuildStats buildColorLayer(layers::ColorSource& src, const std::string& outDir, int tileSize, bool force,
                           const std::atomic<bool>* cancel) {
  return buildLayer(src, nullptr, outDir, tileSize, force, cancel);
}

BuildStats buildDrawnLayer(layers::ColorSource& grid, const DrawLevelRows& draw, const std::string& outDir,
                           int tileSize, bool force, const std::atomic<bool>* cancel) {
  return buildLayer(grid, &draw, outDir, tileSize, force, cancel);
}

}  // namespace tc::clipmap
