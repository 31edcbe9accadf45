#include "app/reference/CurvedCaster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <glm/geometric.hpp>

#include "geo/Globe.h"

// Two frames. The terrain frame: grid (col, row) and heights above the sphere. The ray's sphere
// frame: origin at the sphere's centre, z through the camera's nadir, the camera at
// C = (0, 0, Zc) with Zc = R + z_cam, the ray C + t d with |d| = 1. Only the ray's horizontal
// length hyp = |(d.x, d.y)| and d.z matter there: the whole ray lies in the plane of the z axis
// and its azimuth, so a point is fixed by its distance from the axis, t * hyp, and its z,
// Zc + t * d.z.

namespace tc::reference {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class SphereRay {
 public:
  SphereRay(double radiusM, double zCamM, double hyp, double dz)
      : r_(radiusM), zc_(zCamM), bigZ_(radiusM + zCamM), hyp_(hyp), dz_(dz) {}

  /// Height above the sphere of the point at t: (|P|^2 - R^2) / (|P| + R), with |P|^2 - R^2 =
  /// z_cam (2R + z_cam) + 2 t Zc dz + t^2 (|d| = 1) so that the R^2-sized terms never cancel.
  double height(double t) const {
    const double rho = t * hyp_, z = bigZ_ + t * dz_;
    return (zc_ * (2 * r_ + zc_) + t * (2 * bigZ_ * dz_ + t)) / (std::sqrt(rho * rho + z * z) + r_);
  }
  /// Arc length on the sphere from the nadir to the point at t (t >= 0: increasing in t).
  double arc(double t) const { return r_ * std::atan2(t * hyp_, bigZ_ + t * dz_); }
  /// The t of the point whose arc is s, for s below the ray's limit R * atan2(hyp, dz) (the polar
  /// angle theta = s / R of the line: tan(theta) = t hyp / (Zc + t dz)).
  double tOfArc(double s) const {
    const double th = s / r_;
    return bigZ_ * std::sin(th) / (hyp_ * std::cos(th) - dz_ * std::sin(th));
  }
  /// The perigee: the t nearest the sphere's centre; the height falls before it, rises after.
  double perigee() const { return -bigZ_ * dz_; }
  /// Where the line crosses the shell at height h (|C + t d| = R + h): t^2 + 2 b t + c = 0 with
  /// b = Zc dz, c = Zc^2 - (R + h)^2 = (z_cam - h)(2R + z_cam + h). The larger-magnitude root
  /// first, the other as c / q (no cancellation). False where the line stays above h.
  bool crossings(double h, double& tDown, double& tUp) const {
    const double b = bigZ_ * dz_, c = (zc_ - h) * (2 * r_ + zc_ + h);
    const double disc = b * b - c;
    if (disc < 0) return false;
    const double q = -(b + std::copysign(std::sqrt(disc), b));
    if (q == 0) {  // b = 0, disc = 0, hence c = 0: the camera on the shell, looking level
      tDown = tUp = 0;
      return true;
    }
    tDown = std::min(q, c / q);
    tUp = std::max(q, c / q);
    return true;
  }

  /// The first t in [ta, tb] where the ray is inside the shell [lo, hi], or false. The height is
  /// unimodal in t (falls to the perigee, then rises), so: inside at ta; or above at ta and down
  /// to hi by the lowest point of the interval (then the descending crossing of hi); or below at
  /// ta and back up to lo by tb (then the ascending crossing of lo, through a wall's foot).
  bool firstInside(double ta, double tb, double lo, double hi, double& t) const {
    const double ha = height(ta);
    if (ha >= lo && ha <= hi) {
      t = ta;
      return true;
    }
    const double tLow = std::clamp(perigee(), ta, tb);
    double down = 0, up = 0;
    if (ha > hi) {
      if (!(height(tLow) <= hi)) return false;
      // Rounding at tangency can lose the root the interval test found: then the lowest point.
      t = crossings(hi, down, up) ? std::clamp(down, ta, tLow) : tLow;
      return true;
    }
    if (!(height(tb) >= lo)) return false;
    t = crossings(lo, down, up) ? std::clamp(up, tLow, tb) : tb;
    return true;
  }

 private:
  double r_, zc_, bigZ_, hyp_, dz_;
};

/// s-interval where x0 + s * rate is within [lo, hi]; a zero rate: everything or nothing.
void slab(double x0, double rate, double lo, double hi, double& a, double& b) {
  if (rate == 0) {
    const bool in = x0 >= lo && x0 <= hi;
    a = in ? -kInf : kInf;
    b = in ? kInf : -kInf;
    return;
  }
  const double s1 = (lo - x0) / rate, s2 = (hi - x0) / rate;
  a = std::min(s1, s2);
  b = std::max(s1, s2);
}

/// The cell of n that coordinate x is in or entering when moving with sign `rate` (on a border
/// the cell ahead), clamped to [0, n - 1] against rounding at the grid's edges.
int64_t cellAhead(double x, double rate, int64_t n) {
  const double c = rate < 0 ? std::ceil(x) - 1 : std::floor(x);
  return std::clamp<int64_t>(int64_t(std::clamp(c, -1.0, double(n))), 0, n - 1);
}

/// Straight down (or up): the radial line through the camera's cell; heights are z_cam + t dz.
CastHit castVertical(const HeightPyramid& pyr, glm::dvec3 eye, double dz, double lo, double scale) {
  CastHit out;
  const clipmap::Manifest& m = pyr.manifest();
  if (!(eye.x >= 0 && eye.y >= 0 && eye.x <= double(m.width) && eye.y <= double(m.height))) return out;
  out.steps = 1;
  const float hm = pyr.at(0, cellAhead(eye.x, 0, m.width), cellAhead(eye.y, 0, m.height));
  if (std::isnan(hm)) return out;
  const double hi = double(hm) * scale, z = eye.z;
  double t = 0;
  if (z > hi && dz < 0)
    t = (z - hi) / -dz;
  else if (z < lo && dz > 0)
    t = (lo - z) / dz;
  else if (z < lo || z > hi)
    return out;
  out.hit = true;
  out.t = t;
  out.col = eye.x;
  out.row = eye.y;
  out.heightM = (z + t * dz) / scale;
  out.level = 0;
  return out;
}

}  // namespace

CastHit castCurvedRay(const HeightPyramid& pyramid, glm::dvec3 eyeGrid, glm::dvec3 dirLocal,
                      const CastOptions& options) {
  if (!(options.heightScale > 0)) throw std::invalid_argument("heightScale must be positive");
  const clipmap::Manifest& m = pyramid.manifest();
  const geo::Georef georef = m.georef();
  if (georef.crs().kind == geo::CrsKind::Geographic)
    throw std::invalid_argument("castCurvedRay: a projected store is needed (geographic stores: the globe)");
  const double scale = options.heightScale;
  const double lo = m.hMinM * scale, top = m.hMaxM * scale;
  const glm::dvec3 d = glm::normalize(dirLocal);
  const double hyp = std::hypot(d.x, d.y);
  if (hyp == 0) return castVertical(pyramid, eyeGrid, d.z, lo, scale);

  // Euler's radius of the ray's azimuth at the grid centre's latitude.
  const double W = double(m.width), H = double(m.height);
  const double latDeg = georef.gridToGeo({0.5 * W, 0.5 * H}).latDeg;
  const double mRad = geo::meridionalRadiusM(latDeg), nRad = geo::primeVerticalRadiusM(latDeg);
  const double sinA = d.x / hyp, cosA = d.y / hyp;
  const double radius = 1 / (cosA * cosA / mRad + sinA * sinA / nRad);
  const SphereRay ray(radius, eyeGrid.z, hyp, d.z);

  // Only where the ray is below the store's top shell can it meet a box: [tA, tB].
  CastHit out;
  double tA = 0, tB = 0;
  if (!ray.crossings(top, tA, tB) || !(tB >= 0)) return out;
  tA = std::max(tA, 0.0);

  // The path on the grid: col(s) = col0 + s sinA / Rx, row(s) = row0 - s cosA / Ry (s = arc).
  const double rx = georef.metresPerColumn(), ry = georef.metresPerRow();
  const double rateCol = sinA / rx, rateRow = -cosA / ry;
  double ax = 0, bx = 0, ay = 0, by = 0;
  slab(eyeGrid.x, rateCol, 0, W, ax, bx);
  slab(eyeGrid.y, rateRow, 0, H, ay, by);
  const double s0 = std::max({ray.arc(tA), ax, ay, 0.0});
  const double s1 = std::min({ray.arc(tB), bx, by});
  if (!(s0 <= s1)) return out;

  int64_t ix = cellAhead(eyeGrid.x + s0 * rateCol, rateCol, m.width);
  int64_t iy = cellAhead(eyeGrid.y + s0 * rateRow, rateRow, m.height);
  double sa = s0, ta = s0 == 0 ? 0 : ray.tOfArc(s0);
  for (;;) {
    // The arc where the path leaves cell (ix, iy): its next column or row border ahead.
    const double sx = rateCol == 0 ? kInf : (double(ix + (rateCol > 0)) - eyeGrid.x) / rateCol;
    const double sy = rateRow == 0 ? kInf : (double(iy + (rateRow > 0)) - eyeGrid.y) / rateRow;
    const double sb = std::max(sa, std::min({sx, sy, s1}));
    const double tb = ray.tOfArc(sb);
    ++out.steps;
    const float hm = pyramid.at(0, ix, iy);
    double t = 0;
    if (!std::isnan(hm) && ray.firstInside(ta, tb, lo, double(hm) * scale, t)) {
      const double s = t == ta ? sa : ray.arc(t);  // a wall hit lies on the border exactly
      out.hit = true;
      out.t = t;
      out.col = eyeGrid.x + s * rateCol;
      out.row = eyeGrid.y + s * rateRow;
      out.heightM = ray.height(t) / scale;
      out.level = 0;
      return out;
    }
    if (!(sb < s1)) break;
    if (sx <= sb) ix += rateCol > 0 ? 1 : -1;
    if (sy <= sb) iy += rateRow > 0 ? 1 : -1;
    if (ix < 0 || iy < 0 || ix >= m.width || iy >= m.height) break;
    sa = sb;
    ta = tb;
  }
  return out;
}

CastHit castCurvedPixel(const HeightPyramid& pyramid, const Pinhole& cam, int px, int py, const CastOptions& options) {
  // The pinhole's own ray, from grid units per metre back to the local frame's unit direction.
  const glm::dvec3 g = cam.rayGrid(double(px) + 0.5, double(py) + 0.5);
  return castCurvedRay(pyramid, cam.eyeGrid, {g.x * cam.metresPerColumn, -g.y * cam.metresPerRow, g.z}, options);
}

}  // namespace tc::reference
