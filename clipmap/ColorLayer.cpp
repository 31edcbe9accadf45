#include "clipmap/ColorLayer.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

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
  if (tileSize < 16 || tileSize > 8192 || tileSize % 2) throw Error("--tile-size must be even and in 16..8192");
  std::error_code ec;
  fs::create_directories(fs::path(outDir).parent_path(), ec);
  return buildAtomically(outDir, force, [&](const std::string& tmp) {
    Manifest m;
    m.texel = Texel::Rgba8Srgb;
    m.source = img.source;
    m.crs = img.crs;
    m.transform = img.transform;
    m.width = img.width;
    m.height = img.height;
    m.tileW = m.tileH = tileSize;
    m.hMinM = m.hMaxM = 0;  // not heights
    BuildStats st;
    const int L = levelCountFor(img.width, img.height, tileSize, tileSize);
    std::vector<uint8_t> level = img.rgba, next;
    int64_t w = img.width, h = img.height;
    for (int l = 0; l < L; ++l) {
      if (cancel && cancel->load()) throw Error(outDir + ": build interrupted");
      const LevelInfo li = levelInfoFor(img.width, img.height, tileSize, tileSize, l);
      m.levels.push_back(li);
      std::vector<TileInfo> infos(size_t(li.tilesX) * size_t(li.tilesY));
      const size_t tileBytes = m.tileBytes();
      std::vector<uint8_t> file(tileBytes * infos.size(), 0);  // padding: transparent black
      for (int ty = 0; ty < li.tilesY; ++ty)
        for (int tx = 0; tx < li.tilesX; ++tx) {
          uint8_t* tile = file.data() + (size_t(ty) * size_t(li.tilesX) + size_t(tx)) * tileBytes;
          for (int r = 0; r < tileSize; ++r) {
            const int64_t y = int64_t(ty) * tileSize + r;
            if (y >= h) break;
            const int64_t x0 = int64_t(tx) * tileSize, n = std::min<int64_t>(tileSize, w - x0);
            std::memcpy(tile + size_t(r) * size_t(tileSize) * 4, level.data() + size_t(y * w + x0) * 4, size_t(n) * 4);
          }
          TileInfo& t = infos[size_t(ty) * size_t(li.tilesX) + size_t(tx)];
          t.minM = t.maxM = NAN;
          t.crc = crc32(tile, tileBytes);
        }
      geo::writeFileAtomically(tmp + "/" + levelFileName(l, m.texel),
                               std::string_view(reinterpret_cast<const char*>(file.data()), file.size()));
      m.tiles.push_back(std::move(infos));
      st.tiles += int64_t(li.tilesX) * li.tilesY;
      st.bytes += file.size();
      if (l + 1 < L) {
        next.assign(size_t((w + 1) / 2) * size_t((h + 1) / 2) * 4, 0);
        reduceLinear2x2(level.data(), w, h, next.data());
        level.swap(next);
        w = (w + 1) / 2;
        h = (h + 1) / 2;
      }
    }
    st.levels = L;
    const std::string text = m.serialize();
    geo::writeFileAtomically(tmp + "/" + kManifestName, text);
    return st;
  });
}

}  // namespace tc::clipmap
