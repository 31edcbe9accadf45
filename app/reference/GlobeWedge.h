#pragma once
// Geometry of one straight ECEF line against the wedges of the globe caster (GlobeCaster.h):
// geodetic height along the line, its minimum and its level crossings, and the t-intervals in
// which the line is inside a cell's latitude/longitude footprint. Internal to tc_refcast.

#include <vector>

#include <glm/vec3.hpp>

#include "geo/Globe.h"

namespace tc::reference::globe {

struct Interval {
  double a = 0, b = 0;
};

/// A cell's footprint: longitudes lonWestDeg .. lonWestDeg + lonSpanDeg (span >= 360: all),
/// geodetic latitudes latSouthDeg .. latNorthDeg within [-90, 90].
struct Footprint {
  double lonWestDeg = 0, lonSpanDeg = 360, latSouthDeg = -90, latNorthDeg = 90;
};

/// The line o + t d (d unit, metres). Geodetic height h(t) is the signed distance to the
/// ellipsoid wherever |h| is below the smallest radius of curvature (6,335 km), hence convex
/// there: dh/dt = d . up(foot) increases with t, and {h <= H} is one interval for any height H
/// of terrain. Every member evaluates h through GeographicLib::Geocentric::Reverse.
class GlobeLine {
 public:
  GlobeLine(glm::dvec3 o, glm::dvec3 d) : o_(o), d_(d) {}

  glm::dvec3 at(double t) const { return o_ + t * d_; }
  glm::dvec3 direction() const { return d_; }
  geo::Geodetic geodeticAt(double t) const { return geo::geodeticFromEcef(at(t)); }
  double heightAt(double t) const { return geodeticAt(t).heightM; }
  /// dh/dt at t: the ray direction along the ellipsoid normal at the point's foot.
  double slopeAt(double t) const;

  /// t of the closest approach to the earth's centre.
  double lowestTGuess() const;
  /// t of the line's lowest geodetic height, found from dh/dt = 0 (bisection over a bracket
  /// grown around the closest approach to the earth's centre). Only meaningful where the line
  /// stays in the convex region there (its lowest point above -6,000 km).
  double lowestT() const;
  /// The t in [t0, t1] where h falls through H, given h(t0) > H >= h(t1); Newton steps kept
  /// inside the shrinking bracket (bisection where a step leaves it), to 1e-7 m.
  double descendTo(double heightM, double t0, double t1) const;
  /// The t in [t0, t1] where h rises through H, given h(t0) <= H < h(t1).
  double ascendTo(double heightM, double t0, double t1) const;
  /// Some t > t0 with h(t) > heightM (h grows without bound along the line).
  double beyond(double heightM, double t0) const;

  /// Appends to out, in ascending order, the maximal intervals of [lo, hi] (lo <= hi, finite)
  /// where the line's geodetic latitude and longitude are inside f: cut [lo, hi] at every
  /// crossing of the two meridian planes and the two latitude cones (both nappes: more cuts than
  /// boundaries is harmless), then classify each piece by its midpoint's lat/lon. A band of
  /// latitude is not convex (a line can leave and re-enter it), so there may be several
  /// intervals. lo == hi classifies that point alone. Edges count as inside (within 1e-10 deg),
  /// so a line along a boundary belongs to both neighbours.
  void footprint(const Footprint& f, double lo, double hi, std::vector<Interval>& out) const;

 private:
  template <class Inside>
  double rootIn(double heightM, double t0, double t1, Inside inside) const;
  void meridianCuts(double lonDeg, double lo, double hi, std::vector<double>& cuts) const;
  void coneCuts(double latDeg, double lo, double hi, std::vector<double>& cuts) const;
  bool inside(const Footprint& f, double t) const;

  glm::dvec3 o_, d_;
};

}  // namespace tc::reference::globe
