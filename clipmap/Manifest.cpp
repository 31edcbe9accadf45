#include "clipmap/Manifest.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "geo/Error.h"

namespace tc::clipmap {

int levelCountFor(int64_t width, int64_t height, int tileW, int tileH) {
  int levels = 1;
  while ((width + (int64_t(1) << (levels - 1)) - 1) >> (levels - 1) > tileW ||
         (height + (int64_t(1) << (levels - 1)) - 1) >> (levels - 1) > tileH)
    ++levels;
  return levels;
}

LevelInfo levelInfoFor(int64_t width, int64_t height, int tileW, int tileH, int level) {
  LevelInfo li;
  const int64_t s = int64_t(1) << level;
  li.width = (width + s - 1) / s;
  li.height = (height + s - 1) / s;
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
  }
  return "?";
}

}  // namespace

std::string Manifest::serialize() const {
  std::ostringstream o;
  o << "terracast-store " << version << "\n";
  if (texel != Texel::F32) o << "texel " << toString(texel) << "\n";
  o << "source " << source << "\n";
  o << "crs " << crsToken(crs) << "\n";
  o << "epsg " << crs.epsg << "\n";
  o << "crs-name " << crs.name << "\n";
  o << "geotransform " << fmt(transform.x0) << " " << fmt(transform.dx) << " " << fmt(transform.y0) << " "
    << fmt(transform.dy) << "\n";
  o << "size " << width << " " << height << "\n";
  o << "tile-size " << tileW << " " << tileH << "\n";
  o << "levels " << levels.size() << "\n";
  o << "height-range " << fmt(hMinM) << " " << fmt(hMaxM) << "\n";
  for (size_t l = 0; l < levels.size(); ++l) {
    const LevelInfo& li = levels[l];
    o << "level " << l << " " << li.width << " " << li.height << " " << li.tilesX << " " << li.tilesY << " "
      << levelFileName(int(l), texel) << "\n";
    for (int ty = 0; ty < li.tilesY; ++ty)
      for (int tx = 0; tx < li.tilesX; ++tx) {
        const TileInfo& t = tile(int(l), tx, ty);
        char crcs[16];
        std::snprintf(crcs, sizeof crcs, "%08" PRIx32, t.crc);
        o << "t " << tx << " " << ty << " " << fmt(t.minM) << " " << fmt(t.maxM) << " " << crcs << "\n";
      }
  }
  o << "end\n";
  return o.str();
}

Manifest Manifest::parse(const std::string& path, const std::string& text) {
  Manifest m;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  auto fail = [&](const std::string& why) -> Error {
    return fileError(path, "line " + std::to_string(lineNo) + ": " + why);
  };
  auto next = [&](const char* key) -> std::istringstream {
    if (!std::getline(in, line)) throw fail(std::string("unexpected end, expected '") + key + "'");
    ++lineNo;
    std::istringstream ls(line);
    std::string k;
    ls >> k;
    if (k != key) throw fail(std::string("expected '") + key + "', found '" + k + "'");
    return ls;
  };
  auto num = [&](std::istringstream& ls, auto& v, const char* what) {
    std::string tok;
    if (!(ls >> tok)) throw fail(std::string("missing ") + what);
    try {
      size_t used = 0;
      if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
        v = static_cast<std::decay_t<decltype(v)>>(tok == "nan" ? NAN : std::stod(tok, &used));
      else
        v = static_cast<std::decay_t<decltype(v)>>(std::stoll(tok, &used));
      if (tok != "nan" && used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw fail(std::string("bad ") + what + " '" + tok + "'");
    }
  };
  {
    auto ls = next("terracast-store");
    num(ls, m.version, "format version");
    if (m.version != kStoreFormatVersion)
      throw fail("format version " + std::to_string(m.version) + " is not supported (this build reads " +
                 std::to_string(kStoreFormatVersion) + ")");
  }
  {
    // Optional: "texel rgba8-srgb" (colour layers); absent = float32 heights.
    const auto pos = in.tellg();
    std::string peek;
    if (std::getline(in, peek) && peek.rfind("texel ", 0) == 0) {
      ++lineNo;
      const std::string t = peek.substr(6);
      if (t == "rgba8-srgb")
        m.texel = Texel::Rgba8Srgb;
      else if (t == "f32")
        m.texel = Texel::F32;
      else
        throw fail("unknown texel type '" + t + "'");
    } else {
      in.clear();
      in.seekg(pos);
    }
  }
  {
    auto ls = next("source");
    std::getline(ls >> std::ws, m.source);
  }
  {
    auto ls = next("crs");
    std::string kind;
    ls >> kind;
    if (kind == "geographic") {
      m.crs.kind = geo::CrsKind::Geographic;
    } else if (kind == "utm" || kind == "ups") {
      m.crs.kind = kind == "utm" ? geo::CrsKind::Utm : geo::CrsKind::Ups;
      if (kind == "utm") num(ls, m.crs.zone, "UTM zone");
      std::string h;
      ls >> h;
      if (h != "N" && h != "S") throw fail("bad hemisphere '" + h + "'");
      m.crs.north = h == "N";
      if (kind == "utm" && (m.crs.zone < 1 || m.crs.zone > 60)) throw fail("bad UTM zone");
    } else {
      throw fail("unknown crs '" + kind + "'");
    }
  }
  {
    auto ls = next("epsg");
    num(ls, m.crs.epsg, "EPSG code");
  }
  {
    auto ls = next("crs-name");
    std::getline(ls >> std::ws, m.crs.name);
  }
  {
    auto ls = next("geotransform");
    num(ls, m.transform.x0, "x0");
    num(ls, m.transform.dx, "dx");
    num(ls, m.transform.y0, "y0");
    num(ls, m.transform.dy, "dy");
  }
  {
    auto ls = next("size");
    num(ls, m.width, "width");
    num(ls, m.height, "height");
  }
  {
    auto ls = next("tile-size");
    num(ls, m.tileW, "tile width");
    num(ls, m.tileH, "tile height");
    if (m.tileW < 2 || m.tileH < 2 || m.tileW % 2 || m.tileH % 2 || m.tileW > 8192 || m.tileH > 8192)
      throw fail("bad tile size");
  }
  int levelCount = 0;
  {
    auto ls = next("levels");
    num(ls, levelCount, "level count");
  }
  if (m.width <= 0 || m.height <= 0) throw fail("empty grid");
  if (levelCount != levelCountFor(m.width, m.height, m.tileW, m.tileH))
    throw fail("level count does not match the grid and tile size");
  {
    auto ls = next("height-range");
    num(ls, m.hMinM, "H_min");
    num(ls, m.hMaxM, "H_max");
  }
  for (int l = 0; l < levelCount; ++l) {
    auto ls = next("level");
    int idx = -1;
    LevelInfo li;
    num(ls, idx, "level index");
    num(ls, li.width, "level width");
    num(ls, li.height, "level height");
    num(ls, li.tilesX, "tiles across");
    num(ls, li.tilesY, "tiles down");
    const LevelInfo want = levelInfoFor(m.width, m.height, m.tileW, m.tileH, l);
    if (idx != l || li.width != want.width || li.height != want.height || li.tilesX != want.tilesX ||
        li.tilesY != want.tilesY)
      throw fail("level " + std::to_string(l) + " does not match the grid");
    m.levels.push_back(li);
    std::vector<TileInfo> tiles(size_t(li.tilesX) * size_t(li.tilesY));
    for (int ty = 0; ty < li.tilesY; ++ty)
      for (int tx = 0; tx < li.tilesX; ++tx) {
        auto ts = next("t");
        int x = -1, y = -1;
        TileInfo& t = tiles[size_t(ty) * size_t(li.tilesX) + size_t(tx)];
        num(ts, x, "tile x");
        num(ts, y, "tile y");
        num(ts, t.minM, "tile min");
        num(ts, t.maxM, "tile max");
        std::string crc;
        ts >> crc;
        char* end = nullptr;
        t.crc = uint32_t(std::strtoul(crc.c_str(), &end, 16));
        if (x != tx || y != ty || crc.size() != 8 || *end) throw fail("bad tile entry");
      }
    m.tiles.push_back(std::move(tiles));
  }
  next("end");
  try {
    (void)m.georef();
  } catch (const std::exception& e) {
    throw fileError(path, std::string("bad georeference: ") + e.what());
  }
  return m;
}

}  // namespace tc::clipmap
