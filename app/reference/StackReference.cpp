#include "app/reference/StackReference.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "geo/Error.h"

// Everything here comes from level 0 of each store and its georeference: no pyramid levels, no
// footprints or hole planes of the renderer. Block maxima (block sizes 4, 16, 64, ... level-0
// cells) only bound the ground for the march's skips; they never decide a hit.

namespace tc::reference {

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr float kNegInfF = -std::numeric_limits<float>::infinity();

/// The shortest metres one degree of latitude can be (the meridional radius at the equator).
double minMetresPerDegLat() { return geo::meridionalRadiusM(0.0) * kDeg; }

}  // namespace

struct StackReference::Layer {
  geo::Georef georef;
  int64_t W = 0, H = 0;
  bool geographic = false, wraps = false;
  int64_t wrapCols = 0;
  double cellMetres = 0;
  double dLonDeg = 0, dLatDeg = 0;  ///< geographic: the cell in degrees
  double dxM = 0, dyM = 0;          ///< projected: the cell in metres
  std::vector<float> h0;            ///< level 0, row-major, NaN = nodata
  struct Blocks {
    int64_t B = 1, nx = 0, ny = 0;
    std::vector<float> max;  ///< -inf where the block holds no data
  };
  std::vector<Blocks> blocks;  ///< B = 4, 16, 64, ... up to one block
  float hMax = kNegInfF;
  bool everywhere = false;                          ///< holds every longitude (and the latitudes below)
  double south = 0, north = 0, west = 0, east = 0;  ///< lat/lon bounds (degrees, east may pass 180)

  float height(int64_t c, int64_t r) const { return h0[size_t(r * W + c)]; }

  glm::dvec2 sides(double latDeg) const {
    if (!geographic) return {dxM, dyM};
    const double lat = std::clamp(latDeg, -90.0, 90.0);
    return {dLonDeg * kDeg * geo::primeVerticalRadiusM(lat) * std::cos(lat * kDeg),
            dLatDeg * kDeg * geo::meridionalRadiusM(lat)};
  }

  /// Grid position of p (may lie outside the grid); false where the CRS has none (far outside a UTM zone).
  bool grid(geo::LatLon p, glm::dvec2& q) const {
    try {
      q = georef.geoToGrid(p);
    } catch (const std::exception&) {
      return false;
    }
    return std::isfinite(q.x) && std::isfinite(q.y);
  }
  static bool holds(const Layer& l, glm::dvec2 q) { return q.x >= 0 && q.y >= 0 && q.x <= double(l.W) && q.y <= double(l.H); }
  /// The level-0 cell holding grid point q (inside): the east and south edges belong to the last cell.
  std::array<int64_t, 2> cell(glm::dvec2 q) const {
    const int64_t c = std::min<int64_t>(W - 1, int64_t(std::floor(q.x)));
    const int64_t r = std::min<int64_t>(H - 1, int64_t(std::floor(q.y)));
    return {std::max<int64_t>(0, c), std::max<int64_t>(0, r)};
  }

  /// A lower bound of the ground distance (metres) from (lat, lon) to the grid; 0 inside its bounds.
  double distanceM(double latDeg, double lonDeg) const {
    if (everywhere && latDeg >= south && latDeg <= north) return 0;
    const double dLat = std::max({0.0, south - latDeg, latDeg - north});
    double dLon = 0;
    if (!everywhere) {
      const double centre = 0.5 * (west + east), half = 0.5 * (east - west);
      dLon = std::max(0.0, std::abs(std::remainder(lonDeg - centre, 360.0)) - half);
    }
    const double maxAbsLat = std::min(89.999, std::max({std::abs(latDeg), std::abs(south), std::abs(north)}));
    const double eastM = dLon * kDeg * geo::wgs84EquatorialRadiusM() * std::cos(maxAbsLat * kDeg);
    return 0.9 * std::max(dLat * minMetresPerDegLat(), eastM);
  }

  /// An upper bound of this store's level-0 heights within ground distance R of grid point q
  /// (at latitude latDeg); -inf where it has no data there.
  float localMax(glm::dvec2 q, double latDeg, double R) const {
    // Cell sides at the latitude nearest a pole within R (geographic columns narrow polewards).
    const double reach = R / minMetresPerDegLat();
    const double poleLat = std::min(89.9, std::abs(latDeg) + reach);
    const glm::dvec2 s = sides(poleLat);
    const double rcD = std::ceil(R / (0.9 * s.x)) + 1, rrD = std::ceil(R / (0.9 * std::min(s.y, sides(latDeg).y))) + 1;
    if (!(rcD < 1e12) || !(rrD < 1e12)) return hMax;
    const int64_t rc = int64_t(rcD), rr = int64_t(rrD);
    const int64_t c = int64_t(std::floor(q.x)), r = int64_t(std::floor(q.y));
    const int64_t r0 = std::max<int64_t>(0, r - rr), r1 = std::min<int64_t>(H - 1, r + rr);
    if (r0 > r1) return kNegInfF;
    // Column intervals (level 0, inclusive), wrapped on a global grid.
    std::array<std::array<int64_t, 2>, 2> cols{};
    int nCols = 0;
    if (wraps && wrapCols > 0) {
      if (2 * rc + 1 >= wrapCols) {
        cols[nCols++] = {0, W - 1};
      } else {
        const int64_t a = ((c - rc) % wrapCols + wrapCols) % wrapCols, b = a + 2 * rc;
        if (b < wrapCols) {
          cols[nCols++] = {a, std::min(b, W - 1)};
        } else {
          cols[nCols++] = {a, wrapCols - 1};
          cols[nCols++] = {0, b - wrapCols};
        }
      }
    } else {
      const int64_t a = std::max<int64_t>(0, c - rc), b = std::min<int64_t>(W - 1, c + rc);
      if (a > b) return kNegInfF;
      cols[nCols++] = {a, b};
    }
    const int64_t span = std::max(2 * rc + 1, r1 - r0 + 1);
    const Blocks* bl = nullptr;
    for (const Blocks& b : blocks)
      if (span <= 4 * b.B || (b.nx == 1 && b.ny == 1)) {
        bl = &b;
        break;
      }
    if (!bl) return hMax;
    float m = kNegInfF;
    for (int k = 0; k < nCols; ++k)
      for (int64_t by = r0 / bl->B; by <= r1 / bl->B; ++by)
        for (int64_t bx = cols[size_t(k)][0] / bl->B; bx <= cols[size_t(k)][1] / bl->B; ++bx)
          m = std::max(m, bl->max[size_t(by * bl->nx + bx)]);
    return m;
  }
};

namespace {

std::unique_ptr<StackReference::Layer> makeLayer(const clipmap::Store& store) {
  auto L = std::make_unique<StackReference::Layer>();
  const clipmap::Manifest& m = store.manifest();
  L->georef = m.georef();
  const geo::Georef& g = L->georef;
  L->W = g.width();
  L->H = g.height();
  L->geographic = g.crs().kind == geo::CrsKind::Geographic;
  L->wraps = g.wrapsLongitude();
  L->wrapCols = g.wrapColumns();
  L->cellMetres = std::sqrt(g.metresPerColumn() * g.metresPerRow());
  const geo::GeoTransform& t = g.transform();
  L->dLonDeg = std::abs(t.dx);
  L->dLatDeg = std::abs(t.dy);
  L->dxM = std::abs(t.dx);
  L->dyM = std::abs(t.dy);
  // Level 0, straight from its tiles.
  L->h0.assign(size_t(L->W * L->H), std::numeric_limits<float>::quiet_NaN());
  std::vector<float> tile(size_t(m.tileW) * size_t(m.tileH));
  const clipmap::LevelInfo& li = m.levels[0];
  for (int ty = 0; ty < li.tilesY; ++ty)
    for (int tx = 0; tx < li.tilesX; ++tx) {
      const clipmap::TileStatus st = store.readTile(0, tx, ty, tile.data());
      if (st != clipmap::TileStatus::Ok)
        throw Error(store.path() + ": tile 0/" + std::to_string(tx) + "/" + std::to_string(ty) + ": " + toString(st));
      const int64_t c0 = int64_t(tx) * m.tileW, r0 = int64_t(ty) * m.tileH;
      const int64_t cols = std::min<int64_t>(m.tileW, L->W - c0), rows = std::min<int64_t>(m.tileH, L->H - r0);
      for (int64_t r = 0; r < rows; ++r)
        std::copy_n(tile.data() + r * m.tileW, cols, L->h0.data() + (r0 + r) * L->W + c0);
    }
  // Block maxima of level 0 (nodata never counts).
  for (int64_t B = 4;; B *= 4) {
    StackReference::Layer::Blocks b;
    b.B = B;
    b.nx = (L->W + B - 1) / B;
    b.ny = (L->H + B - 1) / B;
    b.max.assign(size_t(b.nx * b.ny), kNegInfF);
    for (int64_t r = 0; r < L->H; ++r)
      for (int64_t c = 0; c < L->W; ++c) {
        const float h = L->height(c, r);
        if (std::isnan(h)) continue;
        float& x = b.max[size_t((r / B) * b.nx + c / B)];
        x = std::max(x, h);
      }
    const bool last = b.nx == 1 && b.ny == 1;
    L->blocks.push_back(std::move(b));
    if (last) break;
  }
  L->hMax = L->blocks.back().max[0];
  // Bounds in latitude and longitude.
  if (L->geographic) {
    L->west = t.x0;
    L->east = t.x0 + double(L->W) * t.dx;
    L->north = std::min(90.0, t.y0);
    L->south = std::max(-90.0, t.y0 + double(L->H) * t.dy);
    L->everywhere = L->east - L->west >= 360.0 - 1e-9;
    if (L->everywhere && L->north >= 90.0 - 1e-9 && L->south <= -90.0 + 1e-9) L->north = 90, L->south = -90;
  } else {
    // The grid's edges sampled, then one cell of margin (the edges curve in latitude/longitude).
    double s = kInf, n = -kInf, w = kInf, e = -kInf;
    const geo::LatLon mid = g.gridToGeo({0.5 * double(L->W), 0.5 * double(L->H)});
    constexpr int kSamples = 64;
    for (int i = 0; i <= kSamples; ++i) {
      const double f = double(i) / kSamples;
      for (const glm::dvec2 q : {glm::dvec2(f * double(L->W), 0), glm::dvec2(f * double(L->W), double(L->H)),
                                 glm::dvec2(0, f * double(L->H)), glm::dvec2(double(L->W), f * double(L->H))}) {
        const geo::LatLon p = g.gridToGeo(q);
        const double lon = mid.lonDeg + std::remainder(p.lonDeg - mid.lonDeg, 360.0);
        s = std::min(s, p.latDeg), n = std::max(n, p.latDeg), w = std::min(w, lon), e = std::max(e, lon);
      }
    }
    const double padLat = 2 * std::max(L->dxM, L->dyM) / minMetresPerDegLat();
    const double padLon = padLat / std::max(0.01, std::cos(std::min(89.0, std::max(std::abs(s), std::abs(n))) * kDeg));
    L->south = s - padLat, L->north = n + padLat, L->west = w - padLon, L->east = e + padLon;
  }
  return L;
}

/// Per sample: where the point lies in each store's grid.
struct Probe {
  bool ok = false;      ///< q is known
  bool inside = false;  ///< the grid holds the point
  glm::dvec2 q{0};
};

}  // namespace

StackReference::StackReference(const std::vector<const clipmap::Store*>& stores) {
  if (stores.empty()) throw std::invalid_argument("StackReference: no store");
  for (const clipmap::Store* s : stores) {
    layers_.push_back(makeLayer(*s));
    hMaxAll_ = std::max(hMaxAll_, double(layers_.back()->hMax));
  }
  minStep_ = kInf;
  for (const auto& L : layers_) minStep_ = std::min(minStep_, 0.01 * L->cellMetres);
}

StackReference::~StackReference() = default;
StackReference::StackReference(StackReference&&) noexcept = default;
StackReference& StackReference::operator=(StackReference&&) noexcept = default;

size_t StackReference::size() const { return layers_.size(); }
double StackReference::cellMetres(size_t i) const { return layers_.at(i)->cellMetres; }
glm::dvec2 StackReference::cellSidesM(size_t i, double latDeg) const { return layers_.at(i)->sides(latDeg); }

namespace {

/// The owner among the stores whose grid holds the point: the finest (smallest cell), at equal
/// cells the later; reversed, the coarsest.
int ownerOf(const std::vector<std::unique_ptr<StackReference::Layer>>& layers, const Probe* pr, bool coarsestWins) {
  int best = -1;
  for (size_t i = 0; i < layers.size(); ++i) {
    if (!pr[i].inside) continue;
    if (best < 0) {
      best = int(i);
      continue;
    }
    const double ci = layers[i]->cellMetres, cb = layers[size_t(best)]->cellMetres;
    const bool equal = std::abs(ci - cb) <= 1e-9 * std::max(ci, cb);
    if (equal || (coarsestWins ? ci > cb : ci < cb)) best = int(i);
  }
  return best;
}

constexpr size_t kMaxLayers = 16;

}  // namespace

StackReference::Ground StackReference::groundAt(geo::LatLon p, bool coarsestWins) const {
  std::array<Probe, kMaxLayers> pr{};
  const size_t n = std::min(layers_.size(), kMaxLayers);
  for (size_t i = 0; i < n; ++i) {
    pr[i].ok = layers_[i]->grid(p, pr[i].q);
    pr[i].inside = pr[i].ok && Layer::holds(*layers_[i], pr[i].q);
    if (pr[i].inside) {  // a store owns only the ground it has: its nodata is the next store's
      const auto c = layers_[i]->cell(pr[i].q);
      pr[i].inside = !std::isnan(layers_[i]->height(c[0], c[1]));
    }
  }
  Ground g;
  g.store = ownerOf(layers_, pr.data(), coarsestWins);
  if (g.store >= 0) {
    const Layer& L = *layers_[size_t(g.store)];
    const auto c = L.cell(pr[size_t(g.store)].q);
    const float h = L.height(c[0], c[1]);
    g.heightM = std::isnan(h) ? kNaN : double(h);
  }
  return g;
}

double StackReference::stepAt(const geo::Geodetic& g, const StackMarch& march) const {
  const geo::LatLon p{g.latDeg, g.lonDeg};
  const size_t n = std::min(layers_.size(), kMaxLayers);
  std::array<double, kMaxLayers> dist{};
  // Near the ground: a fraction of the cell of the finest store at the point or within reach.
  double fine = kInf;
  for (size_t i = 0; i < n; ++i) {
    const Layer& L = *layers_[i];
    dist[i] = L.distanceM(g.latDeg, g.lonDeg);
    const glm::dvec2 s = L.sides(g.latDeg);
    fine = std::min(fine, std::max(dist[i], march.stepFraction * std::min(s.x, s.y)));
  }
  fine = std::max(fine, minStep_);  // a geographic cell's east side is 0 at a pole
  // Above the ground: skips that cannot pass under it.
  double skip = 0;
  if (g.heightM > hMaxAll_) skip = g.heightM - hMaxAll_;
  std::array<Probe, kMaxLayers> pr{};
  bool probed = false;
  for (const double R : {256e3, 64e3, 16e3, 4e3, 1e3, 250.0}) {
    if (R <= skip) break;
    if (!probed) {
      for (size_t i = 0; i < n; ++i) pr[i].ok = layers_[i]->grid(p, pr[i].q);
      probed = true;
    }
    float m = kNegInfF;
    for (size_t i = 0; i < n; ++i) {
      if (dist[i] > R) continue;
      m = std::max(m, pr[i].ok ? layers_[i]->localMax(pr[i].q, g.latDeg, R) : layers_[i]->hMax);
    }
    const double room = 0.95 * (g.heightM - double(m));  // -inf m: no ground within R
    if (room > 0) skip = std::max(skip, std::min(R, room));
  }
  return std::max(skip, fine);
}

StackHit StackReference::castRay(glm::dvec3 o, glm::dvec3 d, const StackMarch& march) const {
  d = glm::normalize(d);
  StackHit out;
  // Under the composite ground at distance t: the sample's geodetic point and its ground.
  auto sample = [&](double t, geo::Geodetic& g, Ground& gr) {
    g = geo::geodeticFromEcef(o + t * d);
    gr = groundAt({g.latDeg, g.lonDeg}, march.coarsestWins);
    return std::isfinite(gr.heightM) && g.heightM < gr.heightM;
  };
  double t = 0, tPrev = 0;
  for (int step = 0; step < march.maxSteps; ++step) {
    geo::Geodetic g;
    Ground gr;
    const bool under = sample(t, g, gr);
    out.steps = step + 1;
    if (under) {
      double lo = tPrev, hi = t;
      geo::Geodetic gh = g;
      Ground grh = gr;
      for (int k = 0; k < 80 && step > 0 && hi - lo > 1e-4; ++k) {
        const double mid = 0.5 * (lo + hi);
        geo::Geodetic gm;
        Ground grm;
        if (sample(mid, gm, grm)) {
          hi = mid;
          gh = gm;
          grh = grm;
        } else {
          lo = mid;
        }
      }
      out.hit = true;
      out.t = hi;
      out.latDeg = gh.latDeg;
      out.lonDeg = gh.lonDeg;
      out.heightM = gh.heightM;
      out.groundM = grh.heightM;
      out.store = grh.store;
      return out;
    }
    // Above every store and rising (d . the ellipsoid normal at the foot point > 0): never down again.
    if (g.heightM > hMaxAll_) {
      const double la = g.latDeg * kDeg, lo = g.lonDeg * kDeg;
      const glm::dvec3 up{std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la)};
      if (glm::dot(d, up) >= 0) return out;
    }
    tPrev = t;
    t += stepAt(g, march);
    if (t > march.maxDistanceM) return out;
  }
  return out;
}

StackHit StackReference::castPixel(const geo::GlobeCamera& cam, int px, int py, const StackMarch& march) const {
  return castRay(cam.posEcef, cam.ray(double(px) + 0.5, double(py) + 0.5), march);
}

}  // namespace tc::reference
