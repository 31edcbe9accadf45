#include "app/reference/CpuRayCaster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "geo/Error.h"

// Grid space throughout: x = column, y = row (level-0 samples, row grows southward), z = height
// in metres * heightScale. The ray is o + t * d with t in metres travelled along the unit local
// direction. Everything is double; the only floats are the stored heights.

namespace tc::reference {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

struct Interval {
  double a = 0, b = 0;
};

/// Index of the cell of size s (n cells) that a ray at coordinate x with direction sign d is in
/// or entering: on a border the ray belongs to the cell ahead of it; a zero direction counts as
/// positive (the cell whose half-open span [c*s, (c+1)*s) holds x). Clamped to [0, n-1] so that
/// rounding just outside the grid, and x == W, land in the edge cells.
int64_t cellEntering(double x, double d, double s, int64_t n) {
  const double u = x / s;  // s is a power of two: exact
  const double c = d < 0 ? std::ceil(u) - 1 : std::floor(u);
  if (!(c > 0)) return 0;
  if (c >= double(n - 1)) return n - 1;
  return int64_t(c);
}

/// t-range where the ray is inside [lo, hi] along one axis. A zero component has no boundary:
/// the whole line if the ray's fixed coordinate belongs to this cell (cellEntering's rule with
/// `mine` = that cell's index == the ray's), else nothing.
Interval slab(double o, double d, double lo, double hi, bool mine) {
  if (d == 0) return mine ? Interval{-kInf, kInf} : Interval{kInf, -kInf};
  const double t1 = (lo - o) / d, t2 = (hi - o) / d;
  return d > 0 ? Interval{t1, t2} : Interval{t2, t1};
}

class Caster {
 public:
  Caster(const HeightPyramid& pyr, const Pinhole& cam, const CastOptions& opt, glm::dvec3 o, glm::dvec3 d)
      : pyr_(pyr), m_(pyr.manifest()), cam_(cam), opt_(opt), o_(o), d_(d) {
    cap_ = opt.stepCap > 0 ? opt.stepCap : 2 * std::max(m_.tileW, m_.tileH);
    L_ = m_.levelCount();
    W_ = double(m_.width);
    H_ = double(m_.height);
    S_ = opt.heightScale;
  }

  /// The first hit along the ray. On a grid that wraps in longitude (Georef::wrapColumns() = C
  /// columns make 360 degrees) a ray leaving through the east edge goes on at x - C (the west
  /// edge at x + C), from the top level again, at most kMaxWraps times: the origin moves by
  /// -+C, so hits land in the grid, and lodOptimal gets the ray's own position back.
  CastHit run() {
    CastHit out;
    const int64_t wrapCols = m_.georef().wrapColumns();
    double tStart = 0;
    for (int wrap = 0;; ++wrap) {
      const bool acrossX = runCopy(tStart, out);
      if (out.hit || aborted_ || !acrossX || wrapCols == 0 || wrap >= kMaxWraps) break;
      const double c = d_.x > 0 ? double(wrapCols) : -double(wrapCols);
      o_.x -= c;
      shiftX_ += c;
    }
    if (aborted_) return missAfterCap();
    out.steps = steps_;
    return out;
  }

 private:
  static constexpr int kMaxWraps = 2;  // as traversal.glsl's MAX_WRAPS

  /// One copy of the grid, from t = tStart on. Returns true when the ray left it through its
  /// west or east edge without a hit (tStart = there).
  bool runCopy(double& tStart, CastHit& out) {
    // DSM box [0,W] x [0,H] x [H_min*S, H_max*S]: slabs. A zero component misses if the origin
    // is outside that slab (closed).
    const Interval bx = axisBox(o_.x, d_.x, 0, W_);
    const Interval by = axisBox(o_.y, d_.y, 0, H_);
    zLo_ = m_.hMinM * S_;
    zHi_ = m_.hMaxM * S_;
    const Interval bz = axisBox(o_.z, d_.z, zLo_, zHi_);
    tIn_ = std::max({bx.a, by.a, bz.a, tStart});
    tOut_ = std::min({bx.b, by.b, bz.b});
    zInExact_ = zOutExact_ = false;
    if (d_.z != 0) {
      zInExact_ = tIn_ == bz.a && tIn_ > 0;
      zIn_ = d_.z > 0 ? zLo_ : zHi_;
      zOutExact_ = tOut_ == bz.b;
      zOut_ = d_.z > 0 ? zHi_ : zLo_;
    }
    // A DSM with H_min == H_max (flat) is a box of zero thickness: the ray meets it in one
    // point, where it crosses the plane, and that point is a hit like any other (as in the shader).
    const bool flat = zLo_ == zHi_;
    const bool exitsX = bx.b <= std::min(by.b, bz.b);  // leaves through the west or east face
    if (!(tIn_ < tOut_ || (flat && tIn_ == tOut_)) || !(tOut_ > 0)) {
      // Not into this copy's box (above it, say, coming down beyond its edge): on to the next
      // copy if the ray leaves the x slab first.
      tStart = bx.b;
      return exitsX;
    }

    // Top level L-1: walk its cells in ray order (2D DDA over the top grid). The DDA only
    // enumerates candidates; each cell's interval comes from the same slab arithmetic as every
    // other level, so a cell the DDA names by rounding error just gets an empty interval.
    const int top = L_ - 1;
    const double s = std::ldexp(1.0, top);
    const clipmap::LevelInfo& li = m_.levels[size_t(top)];
    const glm::dvec3 p = o_ + tIn_ * d_;
    int64_t ix = cellEntering(p.x, d_.x, s, li.width);
    int64_t iy = cellEntering(p.y, d_.y, s, li.height);
    const int64_t sx = d_.x > 0 ? 1 : -1, sy = d_.y > 0 ? 1 : -1;
    for (;;) {
      const Interval iv = footprint(top, ix, iy, tIn_, tOut_);
      if (iv.a < iv.b || (flat && iv.a == iv.b)) {
        const bool hit = visit(top, ix, iy, iv, out);
        if (aborted_ || hit) return false;
      }
      const double tnx = d_.x == 0 ? kInf : (border(top, ix + (d_.x > 0), W_) - o_.x) / d_.x;
      const double tny = d_.y == 0 ? kInf : (border(top, iy + (d_.y > 0), H_) - o_.y) / d_.y;
      const double tn = std::min(tnx, tny);
      if (!(tn < tOut_)) break;
      if (tnx <= tn) ix += sx;  // both on a corner: step diagonally, the cell it is entering
      if (tny <= tn) iy += sy;
      if (ix < 0 || iy < 0 || ix >= li.width || iy >= li.height) break;
    }
    tStart = tOut_;
    return exitsX;
  }

  /// z of the ray at t in [t_in, t_out]. Where the DSM box's top or bottom face sets t_in or
  /// t_out, z there is that face's height exactly, not o.z + t * d.z rounded: boxes at H_min
  /// (whose top is the box bottom) and at H_max are then touched where the ray crosses those
  /// faces instead of being decided by the last bit. Elsewhere z is clamped into the box's z
  /// range, which mathematically it is in already.
  double zAt(double t) const {
    if (t == tIn_ && zInExact_) return zIn_;
    if (t == tOut_ && zOutExact_) return zOut_;
    return std::clamp(o_.z + t * d_.z, zLo_, zHi_);
  }

  Interval axisBox(double o, double d, double lo, double hi) const { return slab(o, d, lo, hi, o >= lo && o <= hi); }

  /// x (or y) of the left border of cell c at level l, clipped to the grid extent.
  static double border(int l, int64_t c, double extent) { return std::min(std::ldexp(double(c), l), extent); }

  /// Parameter interval where the ray is inside the 2D footprint of cell (cx, cy) at level l,
  /// intersected with [lo, hi]. May be empty (a >= b).
  Interval footprint(int l, int64_t cx, int64_t cy, double lo, double hi) const {
    const clipmap::LevelInfo& li = m_.levels[size_t(l)];
    const double s = std::ldexp(1.0, l);
    const Interval ix = slab(o_.x, d_.x, border(l, cx, W_), border(l, cx + 1, W_),
                             d_.x == 0 && cellEntering(o_.x, 0, s, li.width) == cx);
    const Interval iy = slab(o_.y, d_.y, border(l, cy, H_), border(l, cy + 1, H_),
                             d_.y == 0 && cellEntering(o_.y, 0, s, li.height) == cy);
    return {std::max({ix.a, iy.a, lo}), std::min({ix.b, iy.b, hi})};
  }

  /// One box of the BVH (§3.3): the ray inside the cell's footprint over iv. Returns true with
  /// out filled on a hit; false for no hit (the caller continues with the next sibling), or
  /// with aborted_ set once the step cap is passed.
  bool visit(int l, int64_t cx, int64_t cy, Interval iv, CastHit& out) {
    if (++steps_ > cap_) {
      aborted_ = true;
      return false;
    }
    const float hm = pyr_.at(l, cx, cy);
    if (std::isnan(hm)) return false;  // nodata never hit
    const double h = double(hm) * S_;
    const double za = zAt(iv.a), zb = zAt(iv.b);
    if (!(std::min(za, zb) <= h)) return false;
    // Hit point on this box: the entry, or where the ray comes down through the top face. The
    // top entry is computed as (h - o.z) / d.z, which equals ta + (h - z(ta)) / d.z but does not
    // lose digits for grazing rays; clamped into [ta, tb] against rounding. za > h with
    // min(za, zb) <= h implies d.z < 0, so d.z == 0 never enters through the top.
    double te = iv.a;
    if (za > h) te = std::clamp((h - o_.z) / d_.z, iv.a, iv.b);
    const glm::dvec3 pe{o_.x + te * d_.x, o_.y + te * d_.y, zAt(te)};
    const int lMin = std::max(lowLevel(pe), lodOptimal(cam_, pe + glm::dvec3(shiftX_, 0, 0), m_, opt_));
    if (l <= lMin) {
      // §3.6: refine the box hit; no crossing of the refined surface here = no hit, the walk
      // goes on with the next box.
      double tr = te;
      Refine method = opt_.refine;
      int nSteps = opt_.refineSteps;
      if (method == Refine::Auto || (method == Refine::Bicubic && nSteps <= 0))
        std::tie(method, nSteps) = refineFor(opt_, cellPixels(cam_, pe + glm::dvec3(shiftX_, 0, 0), l));
      if (method != Refine::None && !refineHit(method, nSteps, l, cx, cy, h, te, iv.b, tr)) return false;
      // Never a refined hit beyond the store's edge (the samples outside the grid are stand-ins):
      // there the box hit, on the edge wall, stands.
      const double qx = o_.x + tr * d_.x, qy = o_.y + tr * d_.y;
      if (qx < 0 || qy < 0 || qx > W_ || qy > H_) tr = te;
      out.hit = true;
      out.t = tr;
      out.col = o_.x + tr * d_.x;
      out.row = o_.y + tr * d_.y;
      out.heightM = (tr == te ? pe.z : o_.z + tr * d_.z) / S_;
      out.level = l;
      out.steps = steps_;
      return true;
    }
    // Children in ray order, each over its footprint clipped to [te, tb]. Not visited and not
    // counted: a child whose 2D footprint interval (not clipped to t_out) ends at or before
    // te (the ray is above it), and one the ray only touches at a corner (a footprint interval
    // of one point: the ray passes from one diagonal neighbour straight into the other, the
    // cell-entering rule; the top-level walk steps diagonally there too). A child is visited
    // even when its clipped interval is a single point: that happens for every box at H_min
    // (its top is the DSM box bottom, reached exactly at t_out, so the parent's te == tb).
    const clipmap::LevelInfo& lc = m_.levels[size_t(l - 1)];
    std::array<std::pair<Interval, std::array<int64_t, 2>>, 4> kids;
    int n = 0;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const int64_t kx = 2 * cx + i, ky = 2 * cy + j;
        if (kx >= lc.width || ky >= lc.height) continue;
        const Interval k = footprint(l - 1, kx, ky, -kInf, kInf);
        if (!(k.b > te) || !(k.a < k.b)) continue;
        const Interval c{std::max(k.a, te), std::min(k.b, iv.b)};
        if (c.a <= c.b) kids[size_t(n++)] = {c, {kx, ky}};
      }
    // The clipped intervals overlap at most in an end point: order by start (then by end,
    // for a single-point interval at t_out next to a longer one).
    // Insertion sort of <= 4: std::sort on part of a std::array trips GCC's -Warray-bounds.
    auto before = [](const Interval& x, const Interval& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); };
    for (int k = 1; k < n; ++k)
      for (int j = k; j > 0 && before(kids[size_t(j)].first, kids[size_t(j - 1)].first); --j)
        std::swap(kids[size_t(j)], kids[size_t(j - 1)]);
    for (int k = 0; k < n; ++k) {
      const auto& [kiv, kc] = kids[size_t(k)];
      if (visit(l - 1, kc[0], kc[1], kiv, out)) return true;
      if (aborted_) return false;
    }
    return false;
  }

  /// Heights of level l for refinement: NaN outside the grid, for nodata and where level l is
  /// not resident (the streamed tile map says a coarser level serves there).
  CellHeights heightsAt(int l) const {
    return [this, l](int64_t x, int64_t y) {
      const float v = pyr_.at(l, x, y);
      if (std::isnan(v)) return double(v);
      if (!opt_.lLow.empty() && lowLevel({std::ldexp(double(x), l), std::ldexp(double(y), l), 0}) > l)
        return std::numeric_limits<double>::quiet_NaN();
      return double(v) * S_;
    };
  }

  /// The refined hit on level-l cell (cx, cy) of height h, entered at te, left at tb.
  bool refineHit(Refine method, int nSteps, int l, int64_t cx, int64_t cy, double h, double te, double tb,
                 double& tr) const {
    const double s = std::ldexp(1.0, l);
    const CellHeights H = heightsAt(l);
    auto z = [&](double t) { return o_.z + t * d_.z; };
    if (method == Refine::Linear) {
      // Half a cell before and after along the ray (horizontally); no further than the whole
      // height range takes vertically (beyond that both ends are certainly on either side).
      const double hxy = std::hypot(d_.x, d_.y);
      double dt = hxy > 0 ? 0.5 * s / hxy : kInf;
      if (d_.z != 0) dt = std::min(dt, (zHi_ - zLo_ + 1.0) / std::abs(d_.z));
      if (!std::isfinite(dt)) dt = 0.5 * s;
      const double t0 = te - dt, t1 = te + dt;
      auto f = [&](double t) { return z(t) - bilinearAt(H, (o_.x + t * d_.x) / s, (o_.y + t * d_.y) / s, h); };
      const double f0 = f(t0), f1 = f(t1);
      if (f0 > 0 && f1 <= 0) {
        tr = t0 + f0 / (f0 - f1) * (t1 - t0);
        return true;
      }
      if (f0 <= 0) {  // under the surface already: the box hit stands
        tr = te;
        return true;
      }
      return false;
    }
    // Bicubic: march the patch in refineSteps fixed steps over [te, tb]; the crossing between
    // the last two steps by the secant.
    const Patch P = makePatch(H, cx, cy, h, zLo_);
    auto f = [&](double t) {
      const double u = std::clamp((o_.x + t * d_.x) / s - double(cx), 0.0, 1.0);
      const double v = std::clamp((o_.y + t * d_.y) / s - double(cy), 0.0, 1.0);
      return zAt(t) - P.at(u, v);
    };
    double tp = te, fp = f(te);
    if (fp <= 0) {
      tr = te;
      return true;
    }
    const int n = std::max(1, nSteps);
    for (int k = 1; k <= n; ++k) {
      const double tk = te + (tb - te) * double(k) / double(n), fk = f(tk);
      if (fk <= 0) {
        tr = tp + fp / (fp - fk) * (tk - tp);
        return true;
      }
      tp = tk;
      fp = fk;
    }
    return false;
  }

  int lowLevel(glm::dvec3 p) const {
    if (opt_.lLow.empty()) return 0;
    const int64_t col = std::clamp<int64_t>(int64_t(std::floor(std::clamp(p.x, 0.0, W_))), 0, m_.width - 1);
    const int64_t row = std::clamp<int64_t>(int64_t(std::floor(std::clamp(p.y, 0.0, H_))), 0, m_.height - 1);
    const size_t tilesX0 = size_t(m_.levels[0].tilesX);
    return opt_.lLow[size_t(row / m_.tileH) * tilesX0 + size_t(col / m_.tileW)];
  }

  CastHit missAfterCap() const {
    CastHit miss;
    miss.steps = steps_;
    return miss;
  }

  const HeightPyramid& pyr_;
  const clipmap::Manifest& m_;
  const Pinhole& cam_;
  const CastOptions& opt_;
  glm::dvec3 o_, d_;
  int cap_ = 0, L_ = 1, steps_ = 0;
  double W_ = 0, H_ = 0, S_ = 1, zLo_ = 0, zHi_ = 0, tIn_ = 0, tOut_ = 0;
  double zIn_ = 0, zOut_ = 0;
  double shiftX_ = 0;  ///< columns the origin moved by wrapping: the ray's own x = x + shiftX_
  bool zInExact_ = false, zOutExact_ = false, aborted_ = false;
};

}  // namespace

HeightPyramid::HeightPyramid(const clipmap::Store& store) : m_(store.manifest()) {
  levels_.resize(size_t(m_.levelCount()));
  for (int l = 0; l < m_.levelCount(); ++l) levels_[size_t(l)] = store.readLevel(l);
}

float HeightPyramid::at(int level, int64_t cx, int64_t cy) const {
  if (level < 0 || level >= int(levels_.size())) return kNaNf;
  const clipmap::LevelInfo& li = m_.levels[size_t(level)];
  if (cx < 0 || cy < 0 || cx >= li.width || cy >= li.height) return kNaNf;
  return levels_[size_t(level)][size_t(cy * li.width + cx)];
}

CastHit castPixel(const HeightPyramid& pyramid, const Pinhole& cam, int px, int py, const CastOptions& options) {
  const clipmap::Manifest& m = pyramid.manifest();
  if (!options.lLow.empty() && options.lLow.size() != size_t(m.levels[0].tilesX) * size_t(m.levels[0].tilesY))
    throw std::invalid_argument("CastOptions::lLow must have one entry per level-0 tile");
  if (!(options.heightScale > 0)) throw std::invalid_argument("heightScale must be positive");
  const glm::dvec3 o = cam.eyeGrid;
  const glm::dvec3 d = cam.rayGrid(double(px) + 0.5, double(py) + 0.5);
  return Caster(pyramid, cam, options, o, d).run();
}

CastHit castPixel(const HeightPyramid& pyramid, const geo::Camera& cam, int px, int py, const CastOptions& options) {
  return castPixel(pyramid, Pinhole::fromAxes(cam), px, py, options);
}

int lodOptimal(const geo::Camera& cam, glm::dvec3 pGrid, const clipmap::Manifest& m, const CastOptions& options) {
  return lodOptimal(Pinhole::fromAxes(cam), pGrid, m, options);
}

int lodOptimal(const Pinhole& cam, glm::dvec3 pGrid, const clipmap::Manifest& m, const CastOptions& options) {
  // §3.4 l_opt: the largest screen-space face of the level-0 box at the point.
  if (options.lod == LodRule::Exact) return 0;
  const glm::dvec3 kappa{std::floor(pGrid.x), std::floor(pGrid.y), pGrid.z};
  glm::dvec2 a, b, c, f;
  if (!cam.project(kappa, a) || !cam.project(kappa + glm::dvec3(1, 0, 0), b) ||
      !cam.project(kappa + glm::dvec3(0, 1, 0), c) || !cam.project(kappa + glm::dvec3(0, 0, 1), f))
    return 0;
  return lodFromProjectedCorners(a, b, c, f, cam.width, cam.height, m, options);
}

int lodFromProjectedCorners(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 f, int width, int height,
                            const clipmap::Manifest& m, const CastOptions& options) {
  const int top = m.levelCount() - 1;
  const glm::dvec2 p = b - a, q = c - a, r = f - a;
  const double a1 = std::abs(p.x * q.y - p.y * q.x);
  const double a2 = std::abs(p.x * r.y - p.y * r.x);
  const double a3 = std::abs(q.x * r.y - q.y * r.x);
  const double area = std::max({a1, a2, a3});
  if (!(area > 0)) return top;  // a face of no size: raw = +inf
  double raw = options.lod == LodRule::Paper ? -std::log2(area * double(m.tileW) * double(m.tileH))
                                             : 0.5 * std::log2(1.0 / (area * double(width) * double(height)));
  raw += options.lodBias;
  if (std::isnan(raw)) return 0;
  const double l = std::floor(raw);
  if (l <= 0) return 0;
  if (l >= double(top)) return top;
  return int(l);
}

double cellPixels(const Pinhole& cam, glm::dvec3 pGrid, int level) {
  const glm::dvec3 k{std::floor(pGrid.x), std::floor(pGrid.y), pGrid.z};
  glm::dvec2 a, b, c, f;
  if (!cam.project(k, a) || !cam.project(k + glm::dvec3(1, 0, 0), b) || !cam.project(k + glm::dvec3(0, 1, 0), c) ||
      !cam.project(k + glm::dvec3(0, 0, 1), f))
    return kInf;
  auto cross = [](glm::dvec2 u, glm::dvec2 v) { return std::abs(u.x * v.y - u.y * v.x); };
  const glm::dvec2 p = b - a, q = c - a, r = f - a;
  const double area = std::max({cross(p, q), cross(p, r), cross(q, r)});  // [0,1]^2 screen units
  return std::ldexp(std::sqrt(area * double(cam.width) * double(cam.height)), level);
}

std::pair<Refine, int> refineFor(const CastOptions& options, double cellPx) {
  Refine method = options.refine;
  if (method == Refine::Auto) method = cellPx > options.maxErrorPx ? Refine::Linear : Refine::None;
  int n = options.refineSteps;
  if (n <= 0) {
    const double s = std::ceil(cellPx / std::max(options.maxErrorPx, 0.25));
    n = !(s > 2) ? 2 : s >= 64 ? 64 : int(s);
  }
  return {method, n};
}

}  // namespace tc::reference
