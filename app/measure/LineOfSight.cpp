#include "app/measure/LineOfSight.h"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "geo/Globe.h"

namespace tc::measure {

namespace {
constexpr double kMeanEarthRadiusM = 6371008.8;  // IUGG's mean radius R1
}  // namespace

SightResult lineOfSight(const GroundModel& ground, const SightEnd& from, const SightEnd& to, double refraction) {
  SightResult r;
  const glm::dvec3 a = geo::ecefFromGeodetic(from.ll.latDeg, from.ll.lonDeg, from.heightM);
  const glm::dvec3 b = geo::ecefFromGeodetic(to.ll.latDeg, to.ll.lonDeg, to.heightM);
  r.distanceM = glm::length(b - a);
  GeographicLib::Geodesic::WGS84().Inverse(from.ll.latDeg, from.ll.lonDeg, to.ll.latDeg, to.ll.lonDeg, r.geodesicM);
  r.minClearanceM = std::numeric_limits<double>::infinity();
  if (!(r.distanceM > 0)) return r;
  // The line at fraction s: its clearance over the ground (+inf where there is none) and the
  // grid point under it.
  struct Point {
    double s = 0, c = 0;
    glm::dvec2 g{0};
    geo::LatLon ll;
  };
  auto at = [&](double s) {
    Point q;
    q.s = s;
    const geo::Geodetic p = geo::geodeticFromEcef(a + s * (b - a));
    q.ll = {p.latDeg, p.lonDeg};
    q.g = ground.gridOf(q.ll);
    const double h = ground.heightAtGrid(q.g, q.ll);
    const double x = s * r.distanceM, lift = refraction * x * (r.distanceM - x) / (2 * kMeanEarthRadiusM);
    q.c = std::isnan(h) ? std::numeric_limits<double>::infinity() : p.heightM + lift - h;
    return q;
  };
  const double step = std::min(ground.cellMetresAt(from.ll), ground.cellMetresAt(to.ll)) / kSightSamplesPerCell;
  const double margin = step * kSightSamplesPerCell;  // the lowest clearance is taken a cell from the ends
  const int64_t n = std::max<int64_t>(2, int64_t(std::ceil(r.distanceM / step)));
  const double endS = 1.0 - std::min(0.5, 1e-3 / r.distanceM);  // the target's last millimetre is its own
  const double tolS = 1e-3 / r.distanceM;                       // a millimetre along the line
  auto note = [&](const Point& q) {
    const double along = q.s * r.distanceM;
    const bool interior = along >= margin && r.distanceM - along >= margin;
    if ((interior || 2 * margin > r.distanceM) && q.c < r.minClearanceM) {
      r.minClearanceM = q.c;
      r.minClearanceAlongM = along;
      r.minClearanceLL = q.ll;
    }
  };
  // The first crossing into the ground in [lo, hi], clearance >= 0 at lo and < 0 at hi.
  auto block = [&](double lo, double hi) {
    while (hi - lo > tolS) {
      const double mid = 0.5 * (lo + hi);
      (at(mid).c < 0 ? hi : lo) = mid;
    }
    r.visible = false;
    const Point q = at(hi);
    r.blockLL = q.ll;
    r.blockAlongM = hi * r.distanceM;
    r.blockHeightM = ground.heightAt(q.ll);
  };
  // One stretch [p, q] inside one bilinear patch (no kink between): blocked where q is under the
  // ground, or where the line comes within half a metre of it at either end and the patch's
  // smooth clearance dips under 0 between (golden-section search for its minimum).
  auto stretch = [&](const Point& p, const Point& q) {
    ++r.samples;
    note(q);
    if (q.c < 0) {
      block(p.s, q.s);
      return true;
    }
    if (std::min(p.c, q.c) > 0.5) return false;
    constexpr double kPhi = 0.6180339887498949;
    double lo = p.s, hi = q.s;
    Point x1 = at(hi - kPhi * (hi - lo)), x2 = at(lo + kPhi * (hi - lo));
    while (hi - lo > tolS) {
      if (x1.c < 0 || x2.c < 0) break;
      if (x1.c < x2.c) {
        hi = x2.s;
        x2 = x1;
        x1 = at(hi - kPhi * (hi - lo));
      } else {
        lo = x1.s;
        x1 = x2;
        x2 = at(lo + kPhi * (hi - lo));
      }
    }
    const Point& m = x1.c < x2.c ? x1 : x2;
    note(m);
    if (m.c < 0) {
      block(p.s, m.s);
      return true;
    }
    return false;
  };
  Point prev = at(0);
  for (int64_t k = 1; k <= n; ++k) {
    const Point cur = at(std::min(double(k) / double(n), endS));
    // The patches' edges (the lines through cell centres, x or y = i + 0.5) crossed between:
    // the ground has a kink there, so each is a point of its own.
    std::vector<double> kinks;
    for (int axis = 0; axis < 2; ++axis) {
      const double u0 = prev.g[axis] - 0.5, u1 = cur.g[axis] - 0.5;
      if (std::floor(u0) == std::floor(u1) || std::abs(u1 - u0) > 2) continue;  // none, or the seam
      for (double e = std::floor(std::min(u0, u1)) + 1; e <= std::max(u0, u1); e += 1)
        kinks.push_back(prev.s + (e - u0) / (u1 - u0) * (cur.s - prev.s));
    }
    std::sort(kinks.begin(), kinks.end());
    Point p = prev;
    for (double sk : kinks) {
      if (sk <= p.s || sk >= cur.s) continue;
      const Point q = at(sk);
      if (stretch(p, q)) return r;
      p = q;
    }
    if (stretch(p, cur)) return r;
    prev = cur;
    if (cur.s >= endS) break;
  }
  return r;
}

}  // namespace tc::measure
