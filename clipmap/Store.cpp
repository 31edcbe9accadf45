#include "clipmap/Store.h"

#include <algorithm>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>

#include "clipmap/Crc32.h"
#include "clipmap/StoreDirectory.h"
#include "geo/Error.h"
#include "geo/InputFile.h"

namespace tc::clipmap {

const char* toString(TileStatus s) {
  switch (s) {
    case TileStatus::Ok:
      return "ok";
    case TileStatus::Unreadable:
      return "unreadable";
    case TileStatus::ChecksumMismatch:
      return "checksum mismatch";
  }
  return "?";
}

namespace {

/// "open X and choose it with --layers NAME" for a colour layer's directory STORE/color/NAME.tcs.
std::string parentAdvice(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const size_t c = dir.rfind("/color/");
  const size_t slash = dir.rfind('/');
  if (c != std::string::npos && c + 6 == slash && dir.size() > 4 && dir.compare(dir.size() - 4, 4, ".tcs") == 0) {
    const std::string name = dir.substr(slash + 1, dir.size() - slash - 5);
    return "open the store it belongs to, " + (c == 0 ? std::string("/") : dir.substr(0, c)) +
           ", and choose it with --layers " + name;
  }
  return "open the height store it was built for (and choose the layer with --layers NAME)";
}

}  // namespace

/// What point queries (cellHeight, groundHeight) reuse: the georeference and the tiles they read
/// last, most recent first. A mutex, as readTile's callers may be on several threads.
struct Store::PointCache {
  static constexpr size_t kTiles = 8;
  struct Tile {
    int level, tx, ty;
    TileStatus status;
    std::vector<float> texels;
  };
  geo::Georef georef;
  std::mutex mutex;
  std::vector<Tile> tiles;
};

Store::Store() : points_(std::make_unique<PointCache>()) {}

const geo::Georef& Store::georef() const { return points_->georef; }

Store Store::open(const std::string& dir, Texel texel) {
  if (isPartialPath(dir)) throw fileError(dir, "is an unfinished build (*.partial-*), not a store; build it again");
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0) throw openError(dir, "store", errno);
  if (!S_ISDIR(st.st_mode)) throw fileError(dir, "not a terracast store (not a directory)");
  const std::string mpath = dir + "/" + kManifestName;
  if (::lstat(mpath.c_str(), &st) != 0 && errno == ENOENT)
    throw fileError(dir, std::string("not a terracast store (no ") + kManifestName + ")");
  // The manifest's size is checked against what its grid can hold before the rest is read:
  // a manifest that is a link to a huge file, or one padded past its records, is never read in.
  InputFile mf(mpath, "store manifest", kMaxManifestBytes);
  std::string text = mf.read(kManifestHeadBytes);
  const uint64_t limit = Manifest::sizeLimit(mpath, text);
  if (mf.size() > limit)
    throw fileError(mpath, "is " + std::to_string(mf.size()) + " bytes, more than the records of its grid take (at most " +
                               std::to_string(limit) + "): not a store's manifest");
  text += mf.read(mf.size() - text.size());
  Store s;
  s.dir_ = dir;
  s.manifest_ = Manifest::parse(mpath, text);
  s.points_->georef = s.manifest_.georef();  // Manifest::parse has checked that it makes one
  s.bytesOnDisk_ = uint64_t(text.size());
  const Manifest& m = s.manifest_;
  if (m.texel != texel) {
    if (m.texel == Texel::Rgba8Srgb)
      throw fileError(dir, "is a colour layer (rgba8-srgb texels), not a height store; " + parentAdvice(dir));
    throw fileError(dir, "is a height store (f32 texels), not a colour layer");
  }
  for (int l = 0; l < m.levelCount(); ++l) {
    const std::string p = dir + "/" + levelFileName(l, m.texel);
    uint64_t want = uint64_t(m.levels[size_t(l)].tilesX) * uint64_t(m.levels[size_t(l)].tilesY) * m.tileBytes();
    if (m.codec != Codec::Raw) {  // the encoded tiles, end to end: the file ends with the last
      want = 0;
      for (const TileInfo& t : m.tiles[size_t(l)]) want = std::max(want, t.offset + t.length);
    }
    InputFile lf(p, "level file");
    if (lf.size() != want)
      throw fileError(p, "truncated or wrong size (" + std::to_string(lf.size()) + " bytes, expected " +
                             std::to_string(want) + ")");
    s.fds_.push_back(lf.release());
    s.bytesOnDisk_ += want;
  }
  return s;
}

Store::Store(Store&& o) noexcept { *this = std::move(o); }
Store& Store::operator=(Store&& o) noexcept {
  if (this != &o) {
    for (int fd : fds_) ::close(fd);
    dir_ = std::move(o.dir_);
    manifest_ = std::move(o.manifest_);
    fds_ = std::move(o.fds_);
    bytesOnDisk_ = o.bytesOnDisk_;
    points_ = std::move(o.points_);
    o.fds_.clear();
  }
  return *this;
}
Store::~Store() {
  for (int fd : fds_) ::close(fd);
}

TileStatus Store::readTile(int level, int tx, int ty, float* dst) const {
  const Manifest& m = manifest_;
  const LevelInfo& li = m.levels[size_t(level)];
  const size_t bytes = m.tileBytes();
  const TileInfo& ti = m.tile(level, tx, ty);
  auto readAt = [&](char* p, size_t n, off_t off) {
    size_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fds_[size_t(level)], p + done, n - done, off + off_t(done));
      if (r <= 0) return false;
      done += size_t(r);
    }
    return true;
  };
  if (m.codec == Codec::Raw) {
    if (!readAt(reinterpret_cast<char*>(dst), bytes, off_t((uint64_t(ty) * uint64_t(li.tilesX) + uint64_t(tx)) * bytes)))
      return TileStatus::Unreadable;
  } else {
    // Decoded by the caller's thread (the loader's workers, never the render thread).
    thread_local std::vector<char> encoded, scratch;
    encoded.resize(ti.length);
    if (!readAt(encoded.data(), ti.length, off_t(ti.offset))) return TileStatus::Unreadable;
    if (!decodeTile(m.codec, encoded.data(), ti.length, dst, bytes, scratch)) return TileStatus::ChecksumMismatch;
  }
  if (crc32(dst, bytes) != ti.crc) return TileStatus::ChecksumMismatch;
  return TileStatus::Ok;
}

template <class T>
std::vector<T> Store::readLevelAs(int level, T fill) const {
  static_assert(sizeof(T) == 4, "a texel is 4 bytes (f32 or rgba8)");
  const LevelInfo& li = manifest_.levels.at(size_t(level));
  const int tw = manifest_.tileW, th = manifest_.tileH;
  std::vector<T> out(size_t(li.width) * size_t(li.height), fill);
  std::vector<float> tile(size_t(tw) * size_t(th));
  for (int ty = 0; ty < li.tilesY; ++ty)
    for (int tx = 0; tx < li.tilesX; ++tx) {
      const TileStatus st = readTile(level, tx, ty, tile.data());
      if (st != TileStatus::Ok)
        throw fileError(dir_, "tile " + std::to_string(level) + "/" + std::to_string(tx) + "/" + std::to_string(ty) +
                                  ": " + toString(st) + " (rebuild the store with terracast build)");
      // The part inside the level's grid; the rest of an edge tile is padding.
      const int64_t c0 = int64_t(tx) * tw, r0 = int64_t(ty) * th;
      const int64_t cols = std::min<int64_t>(tw, li.width - c0), rows = std::min<int64_t>(th, li.height - r0);
      for (int64_t r = 0; r < rows; ++r)
        std::memcpy(out.data() + (r0 + r) * li.width + c0, tile.data() + r * tw, size_t(cols) * sizeof(T));
    }
  return out;
}

std::vector<float> Store::readLevel(int level) const {
  return readLevelAs<float>(level, std::numeric_limits<float>::quiet_NaN());
}

std::vector<uint32_t> Store::readLevelRgba8(int level) const { return readLevelAs<uint32_t>(level, 0u); }

float Store::cellHeight(int level, int64_t col, int64_t row) const {
  const Manifest& m = manifest_;
  if (level < 0 || level >= m.levelCount()) return NAN;
  const LevelInfo& li = m.levels[size_t(level)];
  if (col < 0 || row < 0 || col >= li.width || row >= li.height) return NAN;
  const int tx = int(col / m.tileW), ty = int(row / m.tileH);
  const size_t at = size_t(row % m.tileH) * size_t(m.tileW) + size_t(col % m.tileW);
  PointCache& c = *points_;
  std::lock_guard<std::mutex> lock(c.mutex);
  auto hit = std::find_if(c.tiles.begin(), c.tiles.end(),
                          [&](const PointCache::Tile& t) { return t.level == level && t.tx == tx && t.ty == ty; });
  if (hit == c.tiles.end()) {
    PointCache::Tile t{level, tx, ty, TileStatus::Ok, {}};
    if (c.tiles.size() == PointCache::kTiles) {  // the least recent one's buffer is reused
      t.texels = std::move(c.tiles.back().texels);
      c.tiles.pop_back();
    }
    t.texels.resize(size_t(m.tileW) * size_t(m.tileH));
    t.status = readTile(level, tx, ty, t.texels.data());
    c.tiles.insert(c.tiles.begin(), std::move(t));
    hit = c.tiles.begin();
  } else if (hit != c.tiles.begin()) {
    std::rotate(c.tiles.begin(), hit, hit + 1);
    hit = c.tiles.begin();
  }
  return hit->status == TileStatus::Ok ? hit->texels[at] : NAN;
}

bool Store::gridOf(const geo::LatLon& ll, glm::dvec2& g) const {
  try {
    g = georef().geoToGrid(ll);
  } catch (const std::exception&) {  // far outside a UTM zone: no grid position at all
    g = glm::dvec2(-1);
    return false;
  }
  // The grid's closed extent: a global store's poles (row H) and a regional one's east and south
  // edges are on it.
  return g.x >= 0 && g.y >= 0 && g.x <= double(georef().width()) && g.y <= double(georef().height());
}

double Store::groundHeightAt(glm::dvec2 g) const {
  // On the grid's east or south edge (a pole of a global store): the cell inside.
  const auto cell = [](double v, int64_t n) { return v == double(n) ? n - 1 : int64_t(std::floor(v)); };
  const float h = cellHeight(0, cell(g.x, georef().width()), cell(g.y, georef().height()));
  return std::isnan(h) ? manifest_.hMinM : double(h);
}

double Store::groundHeight(const geo::LatLon& ll) const {
  glm::dvec2 g;
  gridOf(ll, g);
  return groundHeightAt(g);  // off the grid: cellHeight's NaN, the minimum
}

bool Store::holds(const geo::LatLon& ll) const {
  glm::dvec2 g;
  return gridOf(ll, g);
}

glm::dvec3 Store::placeOnGround(const geo::LatLon& ll, double heightScale, const std::string& what) const {
  glm::dvec2 g;
  if (!gridOf(ll, g)) {
    char b[96];
    std::snprintf(b, sizeof b, "%.6f, %.6f", ll.latDeg, ll.lonDeg);
    throw Error(what + ": " + b + " is outside " + dir_);
  }
  const double w = double(georef().width()), h = double(georef().height());
  const double col = g.x < w ? g.x : std::nextafter(w, 0.0);
  const double row = g.y < h ? g.y : std::nextafter(h, 0.0);
  return {col, row, groundHeightAt(g) * heightScale};
}

}  // namespace tc::clipmap
