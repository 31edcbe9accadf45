#include "clipmap/Manifest.h"

#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string_view>

#include "geo/Error.h"

namespace tc::clipmap {

namespace {

/// Free text as serialize writes it: printable() (one line, nothing that drives a terminal),
/// cut to what parse reads back (kMaxManifestTextBytes) at a character's start, never inside a
/// UTF-8 sequence (a cut one would read back as \xNN escapes: not the text written).
std::string manifestText(std::string_view s) {
  std::string t = printable(s);
  if (t.size() <= kMaxManifestTextBytes) return t;
  size_t cut = kMaxManifestTextBytes;
  while (cut > 0 && (static_cast<unsigned char>(t[cut]) & 0xC0) == 0x80) --cut;
  t.resize(cut);
  return t;
}


/// ceil(v / 2^shift) for v >= 0, without the overflow of (v + 2^shift - 1) >> shift.
int64_t ceilShift(int64_t v, int shift) {
  if (shift >= 63) return v > 0 ? 1 : 0;
  const int64_t q = v >> shift;
  return q + ((v & ((int64_t(1) << shift) - 1)) != 0 ? 1 : 0);
}

}  // namespace

int levelCountFor(int64_t width, int64_t height, int tileW, int tileH) {
  int levels = 1;
  while (levels < 64 && (ceilShift(width, levels - 1) > tileW || ceilShift(height, levels - 1) > tileH)) ++levels;
  return levels;
}

LevelInfo levelInfoFor(int64_t width, int64_t height, int tileW, int tileH, int level) {
  LevelInfo li;
  li.width = ceilShift(width, level);
  li.height = ceilShift(height, level);
  li.tilesX = int((li.width + tileW - 1) / tileW);
  li.tilesY = int((li.height + tileH - 1) / tileH);
  return li;
}

const char* toString(Texel t) { return t == Texel::F32 ? "f32" : "rgba8-srgb"; }

std::string levelFileName(int level, Texel texel) {
  char b[40];
  std::snprintf(b, sizeof b, texel == Texel::F32 ? "level_%02d.f32" : "level_%02d.rgba", level);
  return b;
}

namespace {

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string crsToken(const geo::Crs& c) {
  switch (c.kind) {
    case geo::CrsKind::Geographic:
      return "geographic";
    case geo::CrsKind::Utm:
      return "utm " + std::to_string(c.zone) + (c.north ? " N" : " S");
    case geo::CrsKind::Ups:
      return std::string("ups ") + (c.north ? "N" : "S");
    case geo::CrsKind::Projected:
      return "projected";
  }
  return "?";
}

}  // namespace

std::string Manifest::serialize() const {
  std::ostringstream o;
  o << "terracast-store " << version << "\n";
  if (texel != Texel::F32) o << "texel " << toString(texel) << "\n";
  // Free text is written printable() and cut to what parse reads back: a source path with a
  // newline in it cannot break the record structure.
  o << "source " << manifestText(source) << "\n";
  o << "crs " << crsToken(crs) << "\n";
  o << "epsg " << crs.epsg << "\n";
  o << "crs-name " << manifestText(crs.name) << "\n";
  if (crs.kind == geo::CrsKind::Projected) o << "crs-definition " << crs.definition << "\n";  // checked at build: one printable line
  o << "geotransform " << fmt(transform.x0) << " " << fmt(transform.dx) << " " << fmt(transform.y0) << " "
    << fmt(transform.dy) << "\n";
  o << "size " << width << " " << height << "\n";
  o << "tile-size " << tileW << " " << tileH << "\n";
  o << "levels " << levels.size() << "\n";
  o << "height-range " << fmt(hMinM) << " " << fmt(hMaxM) << "\n";
  if (texel == Texel::F32) o << "vertical-datum " << geo::toString(datum) << "\n";
  if (texel != Texel::F32 && overlay) o << "layer-role overlay\n";
  if (codec == Codec::Lerc)
    o << "codec lerc " << fmt(codecMaxError) << "\n";
  else if (codec != Codec::Raw)
    o << "codec " << toString(codec) << "\n";
  for (size_t l = 0; l < levels.size(); ++l) {
    const LevelInfo& li = levels[l];
    o << "level " << l << " " << li.width << " " << li.height << " " << li.tilesX << " " << li.tilesY << " "
      << levelFileName(int(l), texel) << "\n";
    for (int ty = 0; ty < li.tilesY; ++ty)
      for (int tx = 0; tx < li.tilesX; ++tx) {
        const TileInfo& t = tile(int(l), tx, ty);
        char crcs[16];
        std::snprintf(crcs, sizeof crcs, "%08" PRIx32, t.crc);
        o << "t " << tx << " " << ty << " " << fmt(t.minM) << " " << fmt(t.maxM) << " " << crcs;
        if (codec != Codec::Raw) o << " " << t.offset << " " << t.length;
        o << "\n";
      }
  }
  o << "end\n";
  return o.str();
}


namespace {

// Bounds on the records (docs/STORE.md "Reading"): a record is at most kMaxLineBytes, a tile
// record at least kMinTileRecordBytes ("t 0 0 nan nan 00000000\n") and, as written, at most
// kMaxTileRecordBytes (two 10-digit indices, two %.17g floats, the CRC); a level record at most
// kMaxLevelRecordBytes.
constexpr size_t kMaxLineBytes = kMaxManifestTextBytes + 64;
constexpr uint64_t kMinTileRecordBytes = 23, kMaxTileRecordBytes = 100, kMaxLevelRecordBytes = 160;
constexpr int64_t kMaxGridSide = std::numeric_limits<int32_t>::max();  // what GDAL can address
constexpr int kMaxTileSize = 8192;

std::string quoted(std::string_view s) { return "'" + printable(s.substr(0, 64)) + (s.size() > 64 ? "...'" : "'"); }

/// The manifest's text a record (line) at a time, with the errors "PATH: line N: problem".
/// Reads nothing it has not checked; allocates nothing from a count the text has not yet proven.
class Records {
 public:
  Records(const std::string& path, std::string_view text) : path_(path), text_(text) {}

  Error fail(const std::string& why) const { return fileError(path_, "line " + std::to_string(line_) + ": " + why); }
  size_t consumed() const { return pos_; }
  size_t remaining() const { return text_.size() - pos_; }
  /// Whether the next record is "KEY" or starts with "KEY ".
  bool peek(std::string_view key) const {
    const std::string_view rest = text_.substr(pos_);
    return rest.size() > key.size() && rest.substr(0, key.size()) == key &&
           (rest[key.size()] == ' ' || rest[key.size()] == '\n');
  }

  /// The next record, which must be `key` followed by exactly `count` fields (single spaces).
  const std::vector<std::string_view>& next(std::string_view key, size_t count) {
    const std::string_view l = line(key);
    fields_.clear();
    size_t p = 0;
    while (true) {
      const size_t q = l.find(' ', p);
      fields_.push_back(l.substr(p, q == std::string_view::npos ? std::string_view::npos : q - p));
      if (q == std::string_view::npos) break;
      p = q + 1;
    }
    if (fields_[0] != key) throw fail("expected '" + std::string(key) + "', found " + quoted(fields_[0]));
    for (const std::string_view f : fields_)
      if (f.empty()) throw fail("fields must be separated by single spaces");
    if (fields_.size() != count + 1)
      throw fail("'" + std::string(key) + "' takes " + std::to_string(count) + " field" + (count == 1 ? "" : "s") +
                 ", found " + std::to_string(fields_.size() - 1));
    fields_.erase(fields_.begin());
    return fields_;
  }
  /// The next record, `key` and then free text (the rest of the line, possibly empty).
  std::string nextText(std::string_view key) {
    const std::string_view l = line(key);
    if (l == key) return {};
    if (l.size() <= key.size() || l.substr(0, key.size()) != key || l[key.size()] != ' ')
      throw fail("expected '" + std::string(key) + "', found " + quoted(l.substr(0, l.find(' '))));
    const std::string_view rest = l.substr(key.size() + 1);
    if (rest.size() > kMaxManifestTextBytes)
      throw fail("'" + std::string(key) + "' is longer than " + std::to_string(kMaxManifestTextBytes) + " bytes");
    return std::string(rest);
  }

  template <class T>
  T integer(std::string_view tok, const char* what, T lo, T hi) const {
    T v{};
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec == std::errc::result_out_of_range || (ec == std::errc() && end == tok.data() + tok.size() && (v < lo || v > hi)))
      throw fail(std::string(what) + " " + quoted(tok) + " is out of range " + std::to_string(lo) + " .. " +
                 std::to_string(hi));
    if (ec != std::errc() || end != tok.data() + tok.size()) throw fail(std::string("bad ") + what + " " + quoted(tok));
    return v;
  }
  /// A number as written by %.17g, or nan; finite unless allowNan (then finite or NaN).
  double real(std::string_view tok, const char* what, bool allowNan = false) const {
    double v = 0;
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || end != tok.data() + tok.size()) throw fail(std::string("bad ") + what + " " + quoted(tok));
    if (!(std::isfinite(v) || (allowNan && std::isnan(v))))
      throw fail(std::string(what) + " " + quoted(tok) + " is not a finite number");
    return v;
  }

 private:
  /// The next line without its '\n'; throws at the end of the text.
  std::string_view line(std::string_view key) {
    if (pos_ >= text_.size()) throw fail("unexpected end, expected '" + std::string(key) + "'");
    ++line_;
    size_t e = text_.find('\n', pos_);
    if (e == std::string_view::npos) e = text_.size();
    if (e - pos_ > kMaxLineBytes) throw fail("longer than " + std::to_string(kMaxLineBytes) + " bytes");
    const std::string_view l = text_.substr(pos_, e - pos_);
    pos_ = std::min(e + 1, text_.size());
    return l;
  }

  const std::string& path_;
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
  std::vector<std::string_view> fields_;
};

/// The records before the first `level`, each checked on its own and against the others.
void parseHeader(Records& r, Manifest& m) {
  {
    const auto& f = r.next("terracast-store", 1);
    m.version = r.integer(f[0], "format version", 0, std::numeric_limits<int>::max());
    if (m.version != kStoreFormatVersion)
      throw r.fail("format version " + std::to_string(m.version) + " is not supported (this build reads " +
                   std::to_string(kStoreFormatVersion) + ")");
  }
  if (r.peek("texel")) {  // optional: "texel rgba8-srgb" (colour layers); absent = float32 heights
    const auto& f = r.next("texel", 1);
    if (f[0] == "rgba8-srgb")
      m.texel = Texel::Rgba8Srgb;
    else if (f[0] == "f32")
      m.texel = Texel::F32;
    else
      throw r.fail("unknown texel type " + quoted(f[0]));
  }
  m.source = r.nextText("source");
  {
    const std::string kind = r.peek("crs utm")         ? "utm"
                             : r.peek("crs ups")       ? "ups"
                             : r.peek("crs projected") ? "projected"
                                                       : "geographic";
    const auto& f = r.next("crs", kind == "utm" ? 3 : kind == "ups" ? 2 : 1);
    if (f[0] != kind) throw r.fail("unknown crs " + quoted(f[0]) + " (geographic, utm ZONE N|S, ups N|S or projected)");
    m.crs.kind = kind == "utm"         ? geo::CrsKind::Utm
                 : kind == "ups"       ? geo::CrsKind::Ups
                 : kind == "projected" ? geo::CrsKind::Projected
                                       : geo::CrsKind::Geographic;
    if (kind == "utm") m.crs.zone = r.integer(f[1], "UTM zone", 1, 60);
    if (kind == "utm" || kind == "ups") {
      const std::string_view h = f.back();
      if (h != "N" && h != "S") throw r.fail("bad hemisphere " + quoted(h) + " (N or S)");
      m.crs.north = h == "N";
    }
  }
  m.crs.epsg = r.integer(r.next("epsg", 1)[0], "EPSG code", 0, std::numeric_limits<int>::max());
  m.crs.name = r.nextText("crs-name");
  if (m.crs.kind == geo::CrsKind::Projected) {
    std::string def = r.nextText("crs-definition");
    try {
      m.crs = geo::Crs::projected(std::move(def), m.crs.name, m.crs.epsg);
    } catch (const Error& e) {
      throw r.fail(std::string("crs-definition: ") + e.what());
    }
  }
  {
    const auto& f = r.next("geotransform", 4);
    m.transform = {r.real(f[0], "x0"), r.real(f[1], "dx"), r.real(f[2], "y0"), r.real(f[3], "dy")};
  }
  {
    const auto& f = r.next("size", 2);
    m.width = r.integer(f[0], "width", int64_t(1), kMaxGridSide);
    m.height = r.integer(f[1], "height", int64_t(1), kMaxGridSide);
    try {
      (void)m.georef();
    } catch (const std::exception& e) {
      throw r.fail(std::string("bad georeference: ") + e.what());
    }
  }
  {
    const auto& f = r.next("tile-size", 2);
    m.tileW = r.integer(f[0], "tile width", 2, kMaxTileSize);
    m.tileH = r.integer(f[1], "tile height", 2, kMaxTileSize);
    if (m.tileW % 2 || m.tileH % 2) throw r.fail("tile sizes must be even");
  }
  {
    const int levels = r.integer(r.next("levels", 1)[0], "level count", 1, 64);
    if (levels != levelCountFor(m.width, m.height, m.tileW, m.tileH))
      throw r.fail("level count " + std::to_string(levels) + " does not match the grid and tile size (" +
                   std::to_string(levelCountFor(m.width, m.height, m.tileW, m.tileH)) + ")");
    // The level grids follow from the size and the tile size; the level records must repeat them.
    for (int l = 0; l < levels; ++l) m.levels.push_back(levelInfoFor(m.width, m.height, m.tileW, m.tileH, l));
  }
  {
    const auto& f = r.next("height-range", 2);
    m.hMinM = r.real(f[0], "H_min");
    m.hMaxM = r.real(f[1], "H_max");
    constexpr double kFloatMax = std::numeric_limits<float>::max();
    if (std::abs(m.hMinM) > kFloatMax || std::abs(m.hMaxM) > kFloatMax)
      throw r.fail("height range beyond float32 (the texels' type)");
    if (!(m.hMinM <= m.hMaxM)) throw r.fail("H_min " + quoted(f[0]) + " is above H_max " + quoted(f[1]));
  }
  if (r.peek("vertical-datum")) {
    const auto& f = r.next("vertical-datum", 1);
    if (f[0] == "ellipsoid")
      m.datum = geo::HeightDatum::Ellipsoid;
    else if (f[0] != "geoid")
      throw r.fail("unknown vertical-datum " + quoted(f[0]) + " (geoid or ellipsoid)");
  }
  if (r.peek("layer-role")) {
    const auto& f = r.next("layer-role", 1);
    if (m.texel == Texel::F32) throw r.fail("layer-role in a height store (only colour layers have one)");
    if (f[0] == "overlay")
      m.overlay = true;
    else if (f[0] != "imagery")
      throw r.fail("unknown layer-role " + quoted(f[0]) + " (imagery or overlay)");
  }
  if (r.peek("codec lerc")) {
    const auto& f = r.next("codec", 2);
    m.codec = Codec::Lerc;
    m.codecMaxError = r.real(f[1], "lerc max error");
    if (!(m.codecMaxError >= 0) || m.codecMaxError > 1e6) throw r.fail("lerc max error " + quoted(f[1]) + " is not 0..1e6 m");
  } else if (r.peek("codec")) {
    const auto& f = r.next("codec", 1);
    const std::optional<Codec> c = codecFromString(std::string(f[0]));
    if (!c || *c == Codec::Lerc) throw r.fail("unknown codec " + quoted(f[0]) + " (raw, zstd or lerc MAXERR)");
    m.codec = *c;
  }
}

/// A tile record's most bytes: two offsets of up to 20 digits more with a codec.
uint64_t maxTileRecordBytes(const Manifest& m) { return kMaxTileRecordBytes + (m.codec == Codec::Raw ? 0 : 42); }

uint64_t tileCount(const Manifest& m) {
  uint64_t n = 0;
  for (const LevelInfo& li : m.levels) n += uint64_t(li.tilesX) * uint64_t(li.tilesY);
  return n;
}

}  // namespace

uint64_t Manifest::sizeLimit(const std::string& path, const std::string& head) {
  Records r(path, head);
  Manifest m;
  parseHeader(r, m);
  const uint64_t tiles = tileCount(m);  // < 2^61 (W, H < 2^31, tiles >= 2 x 2)
  if (tiles > (kMaxManifestBytes - r.consumed()) / maxTileRecordBytes(m)) return kMaxManifestBytes;
  return std::min(kMaxManifestBytes, r.consumed() + m.levels.size() * kMaxLevelRecordBytes +
                                         tiles * maxTileRecordBytes(m) + sizeof("end\n"));
}

Manifest Manifest::parse(const std::string& path, const std::string& text) {
  if (text.size() > kMaxManifestBytes)
    throw fileError(path, "is " + std::to_string(text.size()) + " bytes, more than any store's manifest (at most " +
                              std::to_string(kMaxManifestBytes) + ")");
  Records r(path, text);
  Manifest m;
  parseHeader(r, m);
  const bool heights = m.texel == Texel::F32;
  for (int l = 0; l < m.levelCount(); ++l) {
    const LevelInfo& want = m.levels[size_t(l)];
    const auto& f = r.next("level", 6);
    const int idx = r.integer(f[0], "level index", 0, 63);
    const int64_t w = r.integer(f[1], "level width", int64_t(0), kMaxGridSide);
    const int64_t h = r.integer(f[2], "level height", int64_t(0), kMaxGridSide);
    const int tx = r.integer(f[3], "tiles across", 0, std::numeric_limits<int>::max());
    const int ty = r.integer(f[4], "tiles down", 0, std::numeric_limits<int>::max());
    if (idx != l || w != want.width || h != want.height || tx != want.tilesX || ty != want.tilesY)
      throw r.fail("level " + std::to_string(l) + " does not match the grid (expected level " + std::to_string(l) +
                   " " + std::to_string(want.width) + " " + std::to_string(want.height) + " " +
                   std::to_string(want.tilesX) + " " + std::to_string(want.tilesY) + ")");
    if (f[5] != levelFileName(l, m.texel))
      throw r.fail("level file " + quoted(f[5]) + " is not " + levelFileName(l, m.texel));
    // Never allocate from a count before the text proves it: the tile records must be there.
    const uint64_t n = uint64_t(want.tilesX) * uint64_t(want.tilesY);
    if (n > r.remaining() / kMinTileRecordBytes)
      throw r.fail("level " + std::to_string(l) + " has " + std::to_string(n) + " tiles, but the manifest ends " +
                   std::to_string(r.remaining()) + " bytes later (truncated or not a store's manifest)");
    std::vector<TileInfo> tiles(static_cast<size_t>(n));
    for (int y = 0; y < want.tilesY; ++y)
      for (int x = 0; x < want.tilesX; ++x) {
        const auto& t = r.next("t", m.codec == Codec::Raw ? 5 : 7);
        if (r.integer(t[0], "tile x", 0, std::numeric_limits<int>::max()) != x ||
            r.integer(t[1], "tile y", 0, std::numeric_limits<int>::max()) != y)
          throw r.fail("expected the record of tile " + std::to_string(x) + " " + std::to_string(y) + " of level " +
                       std::to_string(l));
        const double lo = r.real(t[2], "tile min", true), hi = r.real(t[3], "tile max", true);
        if (std::isnan(lo) != std::isnan(hi)) throw r.fail("tile min and max must both be nan (an empty tile) or not");
        if (!std::isnan(lo) && !(m.hMinM <= lo && lo <= hi && hi <= m.hMaxM))
          throw r.fail("tile min/max " + quoted(t[2]) + " / " + quoted(t[3]) + " are not within the height range");
        const std::string_view crc = t[4];
        if (crc.size() != 8 || crc.find_first_not_of("0123456789abcdefABCDEF") != std::string_view::npos)
          throw r.fail("bad CRC " + quoted(crc) + " (8 hex digits)");
        TileInfo& ti = tiles[size_t(y) * size_t(want.tilesX) + size_t(x)];
        ti.minM = float(lo);  // exact: within the float32 height range (or NaN)
        ti.maxM = float(hi);
        std::from_chars(crc.data(), crc.data() + crc.size(), ti.crc, 16);
        if (m.codec != Codec::Raw) {
          ti.offset = r.integer(t[5], "tile offset", uint64_t(0), uint64_t(1) << 62);
          ti.length = r.integer(t[6], "tile length", uint32_t(1), uint32_t(maxEncodedBytes(m.tileBytes())));
        }
      }
    m.tiles.push_back(std::move(tiles));
  }
  r.next("end", 0);
  if (r.remaining() > 0) throw r.fail("text after 'end'");
  if (heights) {
    // H_min is the minimum of level 0, H_max the top tile's max (docs/STORE.md).
    double lo = std::numeric_limits<double>::infinity();
    for (const TileInfo& t : m.tiles[0])
      if (!std::isnan(t.minM)) lo = std::min(lo, double(t.minM));
    const double top = double(m.tiles.back()[0].maxM);
    if (lo != m.hMinM || top != m.hMaxM)
      throw fileError(path, "height-range " + fmt(m.hMinM) + " " + fmt(m.hMaxM) + " does not match the tiles' " +
                                fmt(lo) + " " + fmt(top));
  }
  return m;
}

}  // namespace tc::clipmap
