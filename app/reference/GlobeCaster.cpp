#include "app/reference/GlobeCaster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "app/reference/GlobeWedge.h"
#include "app/reference/Refine.h"

// ECEF throughout: the ray is o + t d, o the camera, d unit, t in metres. Heights are geodetic
// heights in scaled metres (store height * heightScale). Cells of level l cover level-0 columns
// [cx 2^l, (cx + 1) 2^l) and rows likewise, clipped to the grid; levels above the store's top
// join its cells into one root (their boxes reach H_max: they only order the walk).

namespace tc::reference {

namespace {

using globe::Footprint;
using globe::GlobeLine;
using globe::Interval;

/// A piece of the ray inside the store's shell H_min <= h <= H_max: h falls on it before
/// `turn` and rises after it. hA, hB: h at the ends, as the roots that made them (exact).
struct Segment {
  double a = 0, b = 0, turn = 0, hA = 0, hB = 0;
};

class GlobeCasterImpl {
 public:
  GlobeCasterImpl(const HeightPyramid& pyr, const geo::GlobeCamera& cam, const CastOptions& opt, glm::dvec3 d)
      : pyr_(pyr), m_(pyr.manifest()), g_(m_.georef()), cam_(cam), opt_(opt), line_(cam.posEcef, d) {
    cap_ = opt.stepCap > 0 ? opt.stepCap : 2 * std::max(m_.tileW, m_.tileH);
    L_ = m_.levelCount();
    root_ = L_ - 1;
    while (((m_.width - 1) >> root_) > 0 || ((m_.height - 1) >> root_) > 0) ++root_;
    hMin_ = m_.hMinM * opt.heightScale;
    hMax_ = m_.hMaxM * opt.heightScale;
  }

  CastHit run() {
    CastHit out;
    for (const Segment& s : segments()) {
      seg_ = s;
      std::vector<Interval> ivs;
      line_.footprint(footprintOf(root_, 0, 0), s.a, s.b, ivs);
      for (const Interval& iv : ivs)
        if (visit(root_, 0, 0, iv, out) || aborted_) break;
      if (out.hit || aborted_) break;
    }
    if (aborted_) out = CastHit{};
    out.steps = steps_;
    return out;
  }

 private:
  /// The ray's pieces inside the store's shell, t >= 0, in order (none, one or two: a ray that
  /// dips below H_min leaves the shell downwards and comes back up through it far beyond).
  std::vector<Segment> segments() const {
    std::vector<Segment> out;
    const double h0 = line_.heightAt(0);
    // Below H_min at the closest approach to the centre: the line goes deep (and may not be in
    // the convex region there); the lowest point needs no finding, the centre splits the sides.
    const double tc = line_.lowestTGuess();
    double split = tc;
    bool deep = line_.heightAt(tc) <= hMin_;
    if (!deep) {
      split = line_.lowestT();
      const double hLow = line_.heightAt(split);
      if (hLow > hMax_) return out;  // passes above the whole store
      deep = hLow < hMin_;
    }
    // Falling side [-inf, split]: from the camera (t = 0) if it is already below H, else the root.
    auto fallTo = [&](double H) { return h0 <= H ? 0.0 : line_.descendTo(H, 0, split); };
    const double s0 = std::max(split, 0.0);
    const double hs0 = split > 0 ? line_.heightAt(split) : h0;
    // Rising side [split, inf]: where it leaves h <= H; -inf if it has left before the camera.
    auto riseTo = [&](double H) {
      if (hs0 > H) return -std::numeric_limits<double>::infinity();
      return line_.ascendTo(H, s0, line_.beyond(H, s0));
    };
    if (!deep) {
      const double b = riseTo(hMax_);
      if (split > 0 || h0 <= hMax_) {
        const double a = split > 0 ? fallTo(hMax_) : 0.0;
        if (a <= b) out.push_back({a, b, s0, a == 0 ? h0 : hMax_, hMax_});
      }
      return out;
    }
    if (split > 0 && h0 >= hMin_) {
      const double a = fallTo(hMax_), b = fallTo(hMin_);
      out.push_back({a, b, b, a == 0 ? h0 : hMax_, b == 0 ? h0 : hMin_});
    }
    const double b = riseTo(hMax_);
    if (b >= s0) {
      const double a = hs0 >= hMin_ ? s0 : line_.ascendTo(hMin_, s0, b);
      out.push_back({a, b, a, a == s0 ? hs0 : hMin_, hMax_});
    }
    return out;
  }

  Footprint footprintOf(int l, int64_t cx, int64_t cy) const {
    const geo::GeoTransform& gt = m_.transform;
    const int64_t c0 = cx << l, c1 = std::min((cx + 1) << l, m_.width);
    const int64_t r0 = cy << l, r1 = std::min((cy + 1) << l, m_.height);
    Footprint f;
    f.lonWestDeg = gt.x0 + double(c0) * gt.dx;
    f.lonSpanDeg = double(c1 - c0) * gt.dx;
    f.latNorthDeg = std::clamp(gt.y0 + double(r0) * gt.dy, -90.0, 90.0);
    f.latSouthDeg = std::clamp(gt.y0 + double(r1) * gt.dy, -90.0, 90.0);
    return f;
  }

  bool exists(int l, int64_t cx, int64_t cy) const { return (cx << l) < m_.width && (cy << l) < m_.height; }

  double hAt(double t) const {
    if (t == seg_.a) return seg_.hA;
    if (t == seg_.b) return seg_.hB;
    return line_.heightAt(t);
  }

  /// One box (§3.3) over iv, the ray's interval inside its footprint and the current segment.
  bool visit(int l, int64_t cx, int64_t cy, Interval iv, CastHit& out) {
    const bool real = l < L_;
    if (real && ++steps_ > cap_) {
      aborted_ = true;
      return false;
    }
    const double H = real ? double(pyr_.at(l, cx, cy)) * opt_.heightScale : hMax_;
    if (std::isnan(H)) return false;  // nodata never hit
    // Entry into {h <= H} within iv: h falls before seg_.turn and rises after it.
    double te = iv.a, he = hAt(iv.a);
    if (!(he <= H)) {
      if (iv.a >= seg_.turn) return false;
      const double e = std::min(iv.b, seg_.turn);
      if (!(hAt(e) <= H)) return false;
      te = line_.descendTo(H, iv.a, e);
      he = H;
    }
    if (real) {
      const geo::Geodetic p = line_.geodeticAt(te);
      const geo::Geodetic pe{p.latDeg, p.lonDeg, he};
      const glm::dvec2 grid = g_.geoToGrid({pe.latDeg, pe.lonDeg});
      const int lMin = std::max(lowLevel(grid), lodOptimalGlobe(cam_, pe, m_, opt_));
      if (l <= lMin) {
        // §3.6 on the globe: linear refinement; no crossing of the refined surface here = no
        // hit, the walk goes on with the next box.
        Refine method = opt_.refine;
        if (method == Refine::Auto) method = refineFor(opt_, cellPixelsGlobe(cam_, {pe.latDeg, pe.lonDeg, H}, m_, l)).first;
        double tr = te;
        glm::dvec2 gr = grid;
        if (method == Refine::Linear && !refineLinear(l, H, te, pe, grid, tr, gr)) return false;
        // Never a refined hit off the grid (the samples outside it are stand-ins): there the box
        // hit, on the edge wall, stands.
        if (tr != te && (gr.y < 0 || gr.y > double(m_.height) ||
                         (g_.wrapColumns() == 0 && (gr.x < 0 || gr.x > double(m_.width))))) {
          tr = te;
          gr = grid;
        }
        out.hit = true;
        out.t = tr;
        out.col = std::clamp(gr.x, 0.0, double(m_.width));
        out.row = std::clamp(gr.y, 0.0, double(m_.height));
        out.heightM = (tr == te ? he : line_.heightAt(tr)) / opt_.heightScale;
        out.level = l;
        return true;
      }
    }
    // Children in entry order over [te, iv.b]; a child may be entered more than once (a band
    // of latitude is not convex), each piece is a visit of its own.
    std::vector<std::tuple<Interval, int64_t, int64_t>> kids;
    std::vector<Interval> pieces;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const int64_t kx = 2 * cx + i, ky = 2 * cy + j;
        if (!exists(l - 1, kx, ky)) continue;
        pieces.clear();
        line_.footprint(footprintOf(l - 1, kx, ky), te, iv.b, pieces);
        for (const Interval& k : pieces) kids.emplace_back(k, kx, ky);
      }
    std::sort(kids.begin(), kids.end(), [](const auto& x, const auto& y) {
      const Interval &a = std::get<0>(x), &b = std::get<0>(y);
      return a.a < b.a || (a.a == b.a && a.b < b.b);
    });
    for (const auto& [k, kx, ky] : kids) {
      if (visit(l - 1, kx, ky, k, out)) return true;
      if (aborted_) return false;
    }
    return false;
  }

  /// The level-0 grid point of the ray at t, its column taken in the turn of the globe nearest
  /// `near` (a sample beside the antimeridian stays beside the hit).
  glm::dvec2 gridAt(double t, glm::dvec2 near) const {
    const geo::Geodetic p = line_.geodeticAt(t);
    glm::dvec2 g = g_.geoToGrid({p.latDeg, p.lonDeg});
    const double wrap = double(g_.wrapColumns());
    if (wrap > 0) g.x -= wrap * std::round((g.x - near.x) / wrap);
    return g;
  }

  /// Linear refinement (Refine.h's rule on the globe) of the box hit at te (geodetic pe, grid
  /// point grid) on level-l cell (cx, cy) of scaled height H: the ray's geodetic height against
  /// the bilinear interpolant of the level's cell-centre samples, half a level-l cell before and
  /// after the hit along the ray (horizontally: the ray's east and north components over the
  /// cell's size there, (N + h) cos(phi) dLon and (M + h) dLat; no further than the store's
  /// height range takes vertically), crossed on the line between the two. Above at both: false.
  /// Already under half a cell before: the box hit stands.
  bool refineLinear(int l, double H, double te, const geo::Geodetic& pe, glm::dvec2 grid, double& tr,
                    glm::dvec2& gr) const {
    constexpr double kRad = 3.14159265358979323846 / 180.0;
    const geo::EnuBasis enu = geo::enuBasis(pe.latDeg, pe.lonDeg);
    const double N = geo::primeVerticalRadiusM(pe.latDeg), M = geo::meridionalRadiusM(pe.latDeg);
    const glm::dvec3 d = line_.direction();
    const double parallel = std::max((N + H) * std::cos(pe.latDeg * kRad), 1.0);
    const double cols = std::abs(glm::dot(d, enu.east)) / (parallel * std::abs(m_.transform.dx) * kRad);
    const double rows = std::abs(glm::dot(d, enu.north)) / ((M + H) * std::abs(m_.transform.dy) * kRad);
    const double s = std::ldexp(1.0, l), speed = std::hypot(cols, rows), climb = std::abs(glm::dot(d, enu.up));
    double dt = speed > 0 ? 0.5 * s / speed : std::numeric_limits<double>::infinity();
    if (climb > 0) dt = std::min(dt, (hMax_ - hMin_ + 1.0) / climb);
    tr = te;
    gr = grid;
    if (!std::isfinite(dt)) return true;
    const CellHeights heights = [this, l](int64_t x, int64_t y) {
      const float v = pyr_.at(l, x, y);
      if (std::isnan(v)) return double(v);
      if (lowLevel({std::ldexp(double(x), l), std::ldexp(double(y), l)}) > l) return std::numeric_limits<double>::quiet_NaN();
      return double(v) * opt_.heightScale;
    };
    auto f = [&](double t, glm::dvec2& g) {
      g = gridAt(t, grid);
      return line_.heightAt(t) - bilinearAt(heights, g.x / s, g.y / s, H);
    };
    glm::dvec2 g0, g1;
    const double t0 = te - dt, t1 = te + dt, f0 = f(t0, g0), f1 = f(t1, g1);
    if (f0 > 0 && f1 <= 0) {
      tr = t0 + f0 / (f0 - f1) * (t1 - t0);
      gr = gridAt(tr, grid);
      return true;
    }
    return f0 <= 0;
  }

  int lowLevel(glm::dvec2 grid) const {
    if (opt_.lLow.empty()) return 0;
    const int64_t col = std::clamp<int64_t>(int64_t(std::floor(grid.x)), 0, m_.width - 1);
    const int64_t row = std::clamp<int64_t>(int64_t(std::floor(grid.y)), 0, m_.height - 1);
    return opt_.lLow[size_t(row / m_.tileH) * size_t(m_.levels[0].tilesX) + size_t(col / m_.tileW)];
  }

  const HeightPyramid& pyr_;
  const clipmap::Manifest& m_;
  geo::Georef g_;
  const geo::GlobeCamera& cam_;
  const CastOptions& opt_;
  GlobeLine line_;
  Segment seg_;
  int cap_ = 0, L_ = 1, root_ = 0, steps_ = 0;
  double hMin_ = 0, hMax_ = 0;
  bool aborted_ = false;
};

}  // namespace

CastHit castGlobeRay(const HeightPyramid& pyramid, const geo::GlobeCamera& cam, glm::dvec3 dirEcef,
                     const CastOptions& options) {
  const clipmap::Manifest& m = pyramid.manifest();
  if (m.crs.kind != geo::CrsKind::Geographic)
    throw std::invalid_argument("the globe caster needs a geographic store (EPSG:4326), not " + m.crs.describe());
  if (!options.lLow.empty() && options.lLow.size() != size_t(m.levels[0].tilesX) * size_t(m.levels[0].tilesY))
    throw std::invalid_argument("CastOptions::lLow must have one entry per level-0 tile");
  if (!(options.heightScale > 0)) throw std::invalid_argument("heightScale must be positive");
  if (options.refine == Refine::Bicubic) throw std::invalid_argument("the globe caster refines linear only, not bicubic");
  return GlobeCasterImpl(pyramid, cam, options, dirEcef).run();
}

CastHit castGlobePixel(const HeightPyramid& pyramid, const geo::GlobeCamera& cam, int px, int py,
                       const CastOptions& options) {
  return castGlobeRay(pyramid, cam, cam.ray(double(px) + 0.5, double(py) + 0.5), options);
}

namespace {

/// The level-0 wedge at p projected: its south-west corner at p's height (a), the corners one
/// cell east (b) and one cell north (c), and one metre up (f); false behind the camera.
bool projectWedge(const geo::GlobeCamera& cam, const geo::Geodetic& p, const clipmap::Manifest& m, glm::dvec2& a,
                  glm::dvec2& b, glm::dvec2& c, glm::dvec2& f) {
  const geo::Georef g = m.georef();
  const glm::dvec2 grid = g.geoToGrid({p.latDeg, p.lonDeg});
  const double col = std::floor(grid.x), row = std::floor(grid.y) + 1;  // row + 1: the south edge
  const geo::GeoTransform& gt = m.transform;
  auto corner = [&](double cc, double r, double dh) {
    const double lat = std::clamp(gt.y0 + r * gt.dy, -90.0, 90.0);
    return geo::ecefFromGeodetic(lat, gt.x0 + cc * gt.dx, p.heightM + dh);
  };
  return cam.project(corner(col, row, 0), a) && cam.project(corner(col + 1, row, 0), b) &&
         cam.project(corner(col, row - 1, 0), c) && cam.project(corner(col, row, 1), f);
}

}  // namespace

double cellPixelsGlobe(const geo::GlobeCamera& cam, const geo::Geodetic& p, const clipmap::Manifest& m, int level) {
  glm::dvec2 a, b, c, f;
  if (!projectWedge(cam, p, m, a, b, c, f)) return std::numeric_limits<double>::infinity();
  auto cross = [](glm::dvec2 u, glm::dvec2 v) { return std::abs(u.x * v.y - u.y * v.x); };
  const glm::dvec2 u = b - a, v = c - a, w = f - a;
  const double area = std::max({cross(u, v), cross(u, w), cross(v, w)});
  return std::ldexp(std::sqrt(area * double(cam.width) * double(cam.height)), level);
}

int lodOptimalGlobe(const geo::GlobeCamera& cam, const geo::Geodetic& p, const clipmap::Manifest& m,
                    const CastOptions& options) {
  // §3.4 l_opt, lodOptimal's rule on the level-0 wedge at the point: its south-west corner at the
  // point's height, the corners one cell east and one cell north, and one metre up.
  if (options.lod == LodRule::Exact) return 0;
  glm::dvec2 a, b, c, f;
  if (!projectWedge(cam, p, m, a, b, c, f)) return 0;
  return lodFromProjectedCorners(a, b, c, f, cam.width, cam.height, m, options);
}

}  // namespace tc::reference
