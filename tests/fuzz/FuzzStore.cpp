#include "tests/fuzz/FuzzStore.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "clipmap/Crc32.h"

namespace tc::fuzz {

namespace {

const std::string& tempDir() {
  // Never destroyed: the atexit handler (registered while this is being made) runs after the
  // static objects made before it are gone.
  static const std::string* dir = [] {
    const char* t = std::getenv("TMPDIR");
    auto* pattern = new std::string(std::string(t && *t ? t : "/tmp") + "/tc-fuzz-XXXXXX");
    if (!::mkdtemp(pattern->data())) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(tempDir(), ec);
    });
    return pattern;
  }();
  return *dir;
}

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), std::streamsize(bytes.size()));
  if (!f) std::abort();
}

}  // namespace

clipmap::Manifest storeManifest(int64_t width, int64_t height, int tileW, int tileH,
                                const std::vector<std::string>& levelBytes, bool rightCrcs, double lat0, double lon0) {
  clipmap::Manifest m;
  m.source = "fuzz";
  m.crs.name = "WGS 84";
  m.transform = {lon0, 0.01, lat0 + 0.01 * double(height), -0.01};
  m.width = width;
  m.height = height;
  m.tileW = tileW;
  m.tileH = tileH;
  m.hMinM = -100;
  m.hMaxM = 1000;
  const int levels = clipmap::levelCountFor(width, height, tileW, tileH);
  for (int l = 0; l < levels; ++l) {
    const clipmap::LevelInfo li = clipmap::levelInfoFor(width, height, tileW, tileH, l);
    m.levels.push_back(li);
    std::vector<clipmap::TileInfo> tiles(size_t(li.tilesX) * size_t(li.tilesY), clipmap::TileInfo{-100, 1000, 0});
    const std::string& bytes = size_t(l) < levelBytes.size() ? levelBytes[size_t(l)] : std::string();
    if (rightCrcs)
      for (size_t i = 0; i < tiles.size(); ++i)
        if ((i + 1) * m.tileBytes() <= bytes.size()) tiles[i].crc = clipmap::crc32(bytes.data() + i * m.tileBytes(), m.tileBytes());
    m.tiles.push_back(std::move(tiles));
  }
  return m;
}

std::string writeStore(int64_t width, int64_t height, int tileW, int tileH, const std::vector<std::string>& levelBytes,
                       bool rightCrcs, double lat0, double lon0) {
  const std::string& dir = tempDir();
  const clipmap::Manifest m = storeManifest(width, height, tileW, tileH, levelBytes, rightCrcs, lat0, lon0);
  for (int l = 0; l < m.levelCount(); ++l)
    writeFile(dir + "/" + clipmap::levelFileName(l),
              size_t(l) < levelBytes.size() ? levelBytes[size_t(l)] : std::string());
  writeFile(dir + "/" + clipmap::kManifestName, m.serialize());
  return dir;
}

}  // namespace tc::fuzz
