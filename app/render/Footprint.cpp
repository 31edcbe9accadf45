#include "app/render/Footprint.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

#include "geo/Globe.h"

namespace tc::render {

std::shared_ptr<const Coverage> coverageOf(const clipmap::Store& store) {
  const clipmap::Manifest& m = store.manifest();
  int level = 0;
  while (level + 1 < m.levelCount() && (m.levels[size_t(level)].width > 1024 || m.levels[size_t(level)].height > 1024))
    ++level;
  const clipmap::LevelInfo& li = m.levels[size_t(level)];
  auto c = std::make_shared<Coverage>();
  c->level = level;
  c->width = int(li.width);
  c->height = int(li.height);
  c->bits.assign((size_t(li.width) * size_t(li.height) + 31) / 32, 0u);
  std::vector<float> texels(size_t(m.tileW) * size_t(m.tileH));
  bool holes = false;
  for (int ty = 0; ty < li.tilesY; ++ty)
    for (int tx = 0; tx < li.tilesX; ++tx) {
      const bool ok = store.readTile(level, tx, ty, texels.data()) == clipmap::TileStatus::Ok;
      for (int y = 0; y < m.tileH; ++y)
        for (int x = 0; x < m.tileW; ++x) {
          const int64_t col = int64_t(tx) * m.tileW + x, row = int64_t(ty) * m.tileH + y;
          if (col >= li.width || row >= li.height) continue;
          // An unreadable tile counts as data: the coarser store stays out of it, as before.
          const bool data = !ok || !std::isnan(texels[size_t(y) * size_t(m.tileW) + size_t(x)]);
          holes = holes || !data;
          if (data) {
            const size_t i = size_t(row) * size_t(li.width) + size_t(col);
            c->bits[i >> 5] |= 1u << (i & 31);
          }
        }
    }
  if (!holes) return nullptr;
  return c;
}

Footprint footprintOf(const clipmap::Store& store) {
  const geo::Georef g = store.georef();
  Footprint f;
  f.name = store.path();
  f.geographic = g.crs().kind == geo::CrsKind::Geographic;
  const double w = double(g.width()), h = double(g.height());
  const glm::dvec2 c[4] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  for (int i = 0; i < 4; ++i) f.corner[size_t(i)] = g.gridToGeo(c[i]);
  if (f.geographic) {
    const geo::GeoTransform& t = g.transform();
    f.west = t.x0;
    f.east = t.x0 + w * t.dx;
    f.north = std::min(90.0, t.y0);
    f.south = std::max(-90.0, t.y0 + h * t.dy);
  } else {
    f.west = f.south = 1e9;
    f.east = f.north = -1e9;
    for (const geo::LatLon& p : f.corner) {
      f.west = std::min(f.west, p.lonDeg);
      f.east = std::max(f.east, p.lonDeg);
      f.south = std::min(f.south, p.latDeg);
      f.north = std::max(f.north, p.latDeg);
    }
  }
  f.cellMetres = std::sqrt(g.metresPerColumn() * g.metresPerRow());
  f.width = g.width();
  f.height = g.height();
  return f;
}

bool contains(const Footprint& f, geo::LatLon p) {
  if (p.latDeg < f.south || p.latDeg > f.north) return false;
  if (f.east - f.west >= 360.0 - 1e-9) return true;
  const double lon = f.west + std::fmod(std::fmod(p.lonDeg - f.west, 360.0) + 360.0, 360.0);
  return lon <= f.east;
}

namespace {

constexpr double kDeg = M_PI / 180.0;

double footprintArea(const Footprint& f) {
  const double lat = std::sin(f.north * kDeg) - std::sin(f.south * kDeg);
  return std::abs(lat) * std::min(360.0, std::abs(f.east - f.west));
}

/// The meridian plane at lon: inside is east of it (sign +1) or west (-1).
glm::dvec4 meridian(double lonDeg, double sign) {
  const double s = std::sin(lonDeg * kDeg), c = std::cos(lonDeg * kDeg);
  return {-s * sign, c * sign, 0.0, 0.0};
}

/// The latitude cone of latDeg: inside is north of it (sign +1) or south (-1). A pole's cone is
/// the axis: no constraint (a zero plane, always inside, never left).
glm::dvec4 parallel(double latDeg, double sign) {
  if (std::abs(latDeg) >= 90.0 - 1e-12) return {0.0, 0.0, 0.0, 0.0};
  const double s = std::sin(latDeg * kDeg), c = std::cos(latDeg * kDeg);
  const double z0 = -geo::wgs84EccentricitySq() * geo::primeVerticalRadiusM(latDeg) * s;
  return {s, c, z0, sign};
}

}  // namespace

size_t largestFootprint(const std::vector<Footprint>& fs) {
  size_t best = 0;
  for (size_t i = 1; i < fs.size(); ++i) {
    const double ai = footprintArea(fs[i]), ab = footprintArea(fs[best]);
    if (ai > ab * (1 + 1e-9) || (ai >= ab * (1 - 1e-9) && fs[i].cellMetres > fs[best].cellMetres)) best = i;
  }
  return best;
}

int finestFootprintAt(const std::vector<Footprint>& fs, geo::LatLon p) {
  int best = -1;
  for (size_t i = 0; i < fs.size(); ++i)
    if (contains(fs[i], p) && (best < 0 || fs[i].cellMetres <= fs[size_t(best)].cellMetres)) best = int(i);
  return best;
}

std::vector<glm::dvec4> globeHoleTerms(const Footprint& f) {
  std::vector<glm::dvec4> out;
  if (f.geographic) {
    const double span = f.east - f.west;
    const glm::dvec4 n = parallel(f.north, -1.0), s = parallel(f.south, +1.0);
    if (span >= 360.0 - 1e-9) {
      if (n == glm::dvec4(0.0) && s == glm::dvec4(0.0)) return out;  // the whole earth
      out = {n, s, glm::dvec4(0.0), glm::dvec4(0.0)};
      return out;
    }
    // A wedge between two meridian half-planes is the intersection of two half-spaces only
    // while it is narrower than 180 degrees: a wider one is two holes.
    const int parts = span > 179.0 ? 2 : 1;
    for (int k = 0; k < parts; ++k) {
      const double w = f.west + span * k / parts, e = f.west + span * (k + 1) / parts;
      for (const glm::dvec4& c : {n, meridian(e, -1.0), s, meridian(w, +1.0)}) out.push_back(c);
    }
    return out;
  }
  // A projected grid: its edges as great circles through its corners (planes through the
  // earth's centre), the inside the side of its centre.
  glm::dvec3 p[4], centre(0.0);
  for (int i = 0; i < 4; ++i) {
    p[i] = geo::ecefFromGeodetic(f.corner[size_t(i)].latDeg, f.corner[size_t(i)].lonDeg, 0.0);
    centre += p[i];
  }
  for (int i = 0; i < 4; ++i) {
    glm::dvec3 n = glm::normalize(glm::cross(p[i], p[(i + 1) % 4]));
    if (glm::dot(n, centre) < 0.0) n = -n;
    out.emplace_back(n, 0.0);
  }
  return out;
}

std::vector<glm::dvec4> holeCoverageTerms(const Footprint& f, bool globe, size_t holes, int64_t wordOffset) {
  std::vector<glm::dvec4> out;
  const Coverage* c = f.coverage.get();
  // Through the ratios of the edge terms (north/south, west/east): nearly linear over a hole of
  // up to 20 degrees; a wider geographic one (and one of every longitude) has no lookup: it is a
  // hole wherever its grid is.
  const bool usable = c && (!globe || !f.geographic || f.east - f.west <= 20.0);
  for (size_t k = 0; k < holes; ++k) {
    const double span = double(f.width) / double(holes);
    out.emplace_back(usable ? double(wordOffset) : -1.0, c ? c->width : 0, c ? c->height : 0,
                     c ? std::ldexp(1.0, c->level) : 1.0);
    out.emplace_back(span * double(k), span, double(f.height), 0.0);
  }
  return out;
}

std::vector<glm::dvec4> gridHoleTerms(const Footprint& f, const geo::Georef& georef) {
  glm::dvec2 q[4], centre(0.0);
  try {
    for (int i = 0; i < 4; ++i) {
      q[i] = georef.geoToGrid(f.corner[size_t(i)]);
      if (!std::isfinite(q[i].x) || !std::isfinite(q[i].y)) return {};
      centre += 0.25 * q[i];
    }
  } catch (const std::exception&) {
    return {};
  }
  std::vector<glm::dvec4> out;
  for (int i = 0; i < 4; ++i) {
    const glm::dvec2 a = q[i], b = q[(i + 1) % 4];
    glm::dvec2 n(a.y - b.y, b.x - a.x);  // perpendicular to a -> b
    const double len = glm::length(n);
    if (!(len > 0)) return {};
    n /= len;
    double c = -glm::dot(n, a);
    if (glm::dot(n, centre) + c < 0.0) {
      n = -n;
      c = -c;
    }
    out.emplace_back(n.x, n.y, c, 2.0);
  }
  return out;
}

}  // namespace tc::render
