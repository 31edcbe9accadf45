#include "app/reference/GlobeWedge.h"

#include <GeographicLib/Math.hpp>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace tc::reference::globe {

namespace {

/// Edges are inside within this many degrees (1e-10 deg is 11 um on the ground): a line running
/// along a meridian plane or a latitude cone belongs to both cells beside it instead of falling
/// between them by the last bit of Reverse's latitude.
constexpr double kEdgeDeg = 1e-10;

/// Root bracket width (m): far below any cell, and above the rounding of o + t d (6.4e6 m * 2^-52
/// is 1.4e-9 m; 4e7 m, the far camera, is 9e-9 m).
double tolAt(double t) { return 1e-7 + 4e-16 * std::abs(t); }

}  // namespace

double GlobeLine::slopeAt(double t) const {
  const geo::Geodetic g = geodeticAt(t);
  return glm::dot(d_, geo::enuBasis(g.latDeg, g.lonDeg).up);
}

double GlobeLine::lowestTGuess() const { return -glm::dot(o_, d_); }

double GlobeLine::lowestT() const {
  // dh/dt increases along the line (convexity): bracket its zero around the closest approach to
  // the centre, which the ellipsoid's flattening moves the lowest point away from by at most a
  // few hundred kilometres, then bisect. 1e-6 m in t is far below what moves h (h is flat there).
  const double tc = -glm::dot(o_, d_);
  double step = 1e4, lo = tc - step, hi = tc + step;
  for (int i = 0; i < 60 && slopeAt(lo) >= 0; ++i) lo = tc - (step *= 2);
  step = 1e4;
  for (int i = 0; i < 60 && slopeAt(hi) <= 0; ++i) hi = tc + (step *= 2);
  for (int i = 0; i < 100 && hi - lo > 1e-6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (slopeAt(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

template <class Inside>
double GlobeLine::rootIn(double heightM, double t0, double t1, Inside insideSide) const {
  // The bracket [lo, hi] keeps `out` (h > H) at one end and `in` (h <= H) at the other; the
  // result is the `in` end, so the returned point is in the shell {h <= H} by evaluation, not by
  // a tolerance. Newton from the outer side converges monotonically for a convex h; a step
  // shorter than the tolerance is lengthened to it so that the bracket closes across the root.
  double out = t0, in = t1;
  double t = t0;
  for (int i = 0; i < 200 && std::abs(in - out) > tolAt(t); ++i) {
    const geo::Geodetic g = geodeticAt(t);
    const double f = g.heightM - heightM;
    if (insideSide(f))
      in = t;
    else
      out = t;
    if (!(std::abs(in - out) > tolAt(t))) break;
    const double slope = glm::dot(d_, geo::enuBasis(g.latDeg, g.lonDeg).up);
    double tn = slope != 0 ? t - f / slope : 0.5 * (in + out);
    const double tol = tolAt(t);
    if (std::abs(tn - t) < tol) tn = t + (tn >= t ? tol : -tol);
    const double a = std::min(in, out), b = std::max(in, out);
    if (!(tn > a && tn < b)) tn = 0.5 * (in + out);
    t = tn;
  }
  return in;
}

double GlobeLine::descendTo(double heightM, double t0, double t1) const {
  return rootIn(heightM, t0, t1, [](double f) { return f <= 0; });
}

double GlobeLine::ascendTo(double heightM, double t0, double t1) const {
  // Searched from the outer end (t1) backwards: Newton from the high side of a convex rising h.
  return rootIn(heightM, t1, t0, [](double f) { return f <= 0; });
}

double GlobeLine::beyond(double heightM, double t0) const {
  double step = 1e4;
  for (int i = 0; i < 60 && !(heightAt(t0 + step) > heightM); ++i) step *= 2;
  return t0 + step;
}

void GlobeLine::meridianCuts(double lonDeg, double lo, double hi, std::vector<double>& cuts) const {
  // The plane through the axis containing meridian lonDeg (and lonDeg + 180).
  double s = 0, c = 1;
  GeographicLib::Math::sincosd(lonDeg, s, c);
  const glm::dvec3 n{-s, c, 0};
  const double nd = glm::dot(n, d_);
  if (nd == 0) return;
  const double t = -glm::dot(n, o_) / nd;
  if (t > lo && t < hi) cuts.push_back(t);
}

void GlobeLine::coneCuts(double latDeg, double lo, double hi, std::vector<double>& cuts) const {
  if (!(std::abs(latDeg) < 90)) return;  // the cone of +-90 is the axis: a line meets it in a point at most
  auto keep = [&](double t) {
    if (t > lo && t < hi) cuts.push_back(t);
  };
  if (latDeg == 0) {  // the equatorial plane (the quadratic below is a double root there)
    if (d_.z != 0) keep(-o_.z / d_.z);
    return;
  }
  // The normals along a parallel meet the axis at z0 = -e^2 N(phi) sin(phi): the cone with that
  // apex and half-angle 90 - phi, cos^2(phi) (z - z0)^2 = sin^2(phi) (x^2 + y^2).
  double s = 0, c = 1;
  GeographicLib::Math::sincosd(latDeg, s, c);
  const double e2 = geo::wgs84EccentricitySq();
  const double z0 = -e2 * geo::primeVerticalRadiusM(latDeg) * s;
  const double c2 = c * c, s2 = s * s, w0 = o_.z - z0;
  const double A = c2 * d_.z * d_.z - s2 * (d_.x * d_.x + d_.y * d_.y);
  const double B = 2 * (c2 * w0 * d_.z - s2 * (o_.x * d_.x + o_.y * d_.y));
  const double C = c2 * w0 * w0 - s2 * (o_.x * o_.x + o_.y * o_.y);
  if (A == 0) {
    if (B != 0) keep(-C / B);
    return;
  }
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return;
  // The stable pair: q never cancels.
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  keep(q / A);
  if (q != 0) keep(C / q);
}

bool GlobeLine::inside(const Footprint& f, double t) const {
  const geo::Geodetic g = geodeticAt(t);
  if (!(g.latDeg >= f.latSouthDeg - kEdgeDeg && g.latDeg <= f.latNorthDeg + kEdgeDeg)) return false;
  if (f.lonSpanDeg >= 360) return true;
  double u = std::remainder(g.lonDeg - f.lonWestDeg, 360.0);  // [-180, 180]
  if (u < -kEdgeDeg) u += 360;
  return u <= f.lonSpanDeg + kEdgeDeg;
}

void GlobeLine::footprint(const Footprint& f, double lo, double hi, std::vector<Interval>& out) const {
  if (lo == hi) {
    if (inside(f, lo)) out.push_back({lo, lo});
    return;
  }
  std::vector<double> cuts{lo, hi};
  if (f.lonSpanDeg < 360) {
    meridianCuts(f.lonWestDeg, lo, hi, cuts);
    meridianCuts(f.lonWestDeg + f.lonSpanDeg, lo, hi, cuts);
  }
  coneCuts(f.latSouthDeg, lo, hi, cuts);
  coneCuts(f.latNorthDeg, lo, hi, cuts);
  std::sort(cuts.begin(), cuts.end());
  const size_t first = out.size();
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (!(b > a) || !inside(f, 0.5 * (a + b))) continue;
    if (out.size() > first && out.back().b == a)
      out.back().b = b;  // pieces on either side of a cut that is no edge
    else
      out.push_back({a, b});
  }
}

}  // namespace tc::reference::globe
