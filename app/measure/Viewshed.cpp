#include "app/measure/Viewshed.h"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include "geo/Error.h"
#include "geo/Globe.h"
#include "geo/Proj.h"

namespace tc::measure {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMeanEarthRadiusM = 6371008.8;  // as lineOfSight: IUGG's mean radius R1

/// fn(thread, row) for every row in [0, rows), rows handed out one at a time to `threads` threads.
template <class Fn>
void forRows(int threads, int64_t rows, const Fn& fn) {
  std::atomic<int64_t> next{0};
  auto work = [&](int t) {
    for (int64_t r; (r = next.fetch_add(1)) < rows;) fn(t, r);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& t : pool) t.join();
}
}  // namespace

double GeoidWindow::at(glm::dvec2 g) const {
  if (n.empty()) return 0;
  const double x = std::clamp(g.x - 0.5 - double(col0), 0.0, double(width - 1));
  const double y = std::clamp(g.y - 0.5 - double(row0), 0.0, double(height - 1));
  const int64_t i = std::min<int64_t>(int64_t(x), width - 2 < 0 ? 0 : width - 2);
  const int64_t j = std::min<int64_t>(int64_t(y), height - 2 < 0 ? 0 : height - 2);
  const int64_t i1 = std::min(i + 1, width - 1), j1 = std::min(j + 1, height - 1);
  const double fx = x - double(i), fy = y - double(j);
  auto v = [&](int64_t c, int64_t r) { return double(n[size_t(r * width + c)]); };
  return (v(i, j) * (1 - fx) + v(i1, j) * fx) * (1 - fy) + (v(i, j1) * (1 - fx) + v(i1, j1) * fx) * fy;
}

GeoidWindow geoidWindow(const GroundModel& ground, int64_t col0, int64_t row0, int64_t width, int64_t height) {
  GeoidWindow w;
  if (!ground.geoid() || width <= 0 || height <= 0) return w;
  w = {col0, row0, width, height, std::vector<float>(size_t(width * height))};
  for (int64_t r = 0; r < height; ++r)
    for (int64_t c = 0; c < width; ++c) {
      const geo::LatLon p = ground.georef().gridToGeo(glm::dvec2(double(col0 + c) + 0.5, double(row0 + r) + 0.5));
      w.n[size_t(r * width + c)] = float(geo::proj::egm96UndulationM(p.latDeg, p.lonDeg));
    }
  return w;
}

PatchSight sightOverPatches(const GroundModel& ground, glm::dvec3 from, glm::dvec3 to, double refraction, double cellM,
                            const GeoidWindow* geoid) {
  PatchSight r;
  r.minClearanceM = kInf;
  const glm::dvec3 d = to - from;
  const double len = glm::length(d);
  if (!(len > 0)) return r;
  const int64_t n = std::max<int64_t>(1, int64_t(std::ceil(len / cellM)));
  const double chord = len / double(n), sag = chord * chord / (2 * kMeanEarthRadiusM);
  const double sLo = std::min(0.5, 1e-3 / len), sHi = 1.0 - sLo;  // the ends' own millimetre
  const double margin = 1.0 / double(n);                          // the lowest clearance: a node from the ends
  const double width = double(ground.width()), height = double(ground.height());
  const int64_t wrap = ground.wrapColumns();
  struct Node {
    glm::dvec2 g{0};
    double h = 0;  ///< the line's height in the store's datum
  };
  auto node = [&](double s) {
    const geo::Geodetic p = geo::geodeticFromEcef(from + s * d);
    Node q;
    q.g = ground.gridOf({p.latDeg, p.lonDeg});
    const double x = s * len;
    q.h = p.heightM + refraction * x * (len - x) / (2 * kMeanEarthRadiusM) - (geoid ? geoid->at(q.g) : 0.0);
    ++r.nodes;
    return q;
  };
  Node a = node(0);
  double cuts[64];
  for (int64_t k = 0; k < n; ++k) {
    const double sa = double(k) / double(n), sb = double(k + 1) / double(n);
    Node b = node(sb);
    if (wrap > 0) {  // across a 360-degree grid's seam: the column continues
      const double w = double(wrap);
      while (b.g.x - a.g.x > w / 2) b.g.x -= w;
      while (a.g.x - b.g.x > w / 2) b.g.x += w;
    }
    // Patch coordinates: patch (i, j) spans [i, i + 1) x [j, j + 1) between the cell centres
    // (i + 0.5, j + 0.5) .. (i + 1.5, j + 1.5). Cut where the piece crosses a patch edge or the
    // grid's own edge (off it there is no ground).
    const glm::dvec2 pa = a.g - 0.5, pb = b.g - 0.5, dp = pb - pa;
    int nc = 0;
    cuts[nc++] = 0;
    for (int axis = 0; axis < 2; ++axis) {
      if (dp[axis] == 0) continue;
      const double lo = std::min(pa[axis], pb[axis]), hi = std::max(pa[axis], pb[axis]);
      for (double e = std::floor(lo) + 1; e <= hi && nc < 56; e += 1) cuts[nc++] = (e - pa[axis]) / dp[axis];
      const double edges[2] = {-0.5, (axis == 0 ? width : height) - 0.5};
      if (axis == 1 || wrap == 0)
        for (double e : edges)
          if (e > lo && e < hi) cuts[nc++] = (e - pa[axis]) / dp[axis];
    }
    cuts[nc++] = 1;
    std::sort(cuts, cuts + nc);
    const double vLo = (sLo - sa) / (sb - sa), vHi = (sHi - sa) / (sb - sa);
    for (int c = 0; c + 1 < nc; ++c) {
      const double v0 = std::max(cuts[c], vLo), v1 = std::min(cuts[c + 1], vHi);
      if (!(v1 > v0)) continue;
      const glm::dvec2 pm = pa + 0.5 * (v0 + v1) * dp;
      const double gx = pm.x + 0.5, gy = pm.y + 0.5;
      if (gy < 0 || gy > height || (wrap == 0 && (gx < 0 || gx > width))) continue;  // no ground
      ++r.patches;
      const int64_t i = int64_t(std::floor(pm.x)), j = int64_t(std::floor(pm.y));
      const bool interior = sa + v0 * (sb - sa) >= margin && sa + v1 * (sb - sa) <= 1 - margin;
      const double h00 = ground.cell(i, j), h10 = ground.cell(i + 1, j), h01 = ground.cell(i, j + 1),
                   h11 = ground.cell(i + 1, j + 1);
      double m = kInf;
      if (std::isnan(h00 + h10 + h01 + h11)) {
        // A patch next to nodata: the ground's own rule (the nearest cell's height) at 9 points.
        for (int q = 0; q <= 8; ++q) {
          const double v = v0 + (v1 - v0) * q / 8.0;
          const double g = ground.storeHeightAtGrid(pa + v * dp + 0.5);
          if (!std::isnan(g)) m = std::min(m, a.h + v * (b.h - a.h) - sag * v * (1 - v) - g);
        }
      } else {
        // The bilinear ground along a straight track is a quadratic in v, the line linear:
        // clearance C0 + C1 v + C2 v^2, its minimum in closed form.
        const double ax = pa.x - double(i), bx = dp.x, ay = pa.y - double(j), by = dp.y;
        const double dx = h10 - h00, dy = h01 - h00, dxy = h00 - h10 - h01 + h11;
        // The chord between the nodes sags below their heights' linear blend by v (1 - v) l^2 / 2R
        // (l the chord's length: 0.2 mm for 50 m, 0.8 m for ETOPO5's 6.4 km): kept, so a piece's
        // line is exact to second order whatever the cell size.
        const double c0 = a.h - (h00 + dx * ax + dy * ay + dxy * ax * ay);
        const double c1 = (b.h - a.h) - sag - (dx * bx + dy * by + dxy * (ax * by + bx * ay));
        const double c2 = sag - dxy * bx * by;
        auto clear = [&](double v) { return c0 + v * (c1 + v * c2); };
        m = std::min(clear(v0), clear(v1));
        if (c2 > 0) {
          const double vs = -c1 / (2 * c2);
          if (vs > v0 && vs < v1) m = std::min(m, clear(vs));
        }
      }
      if (interior || n <= 2) r.minClearanceM = std::min(r.minClearanceM, m);
      if (m < 0) {
        r.visible = false;
        return r;
      }
    }
    a = b;
  }
  return r;
}

ViewshedSetup setupViewshed(const GroundModel& ground, const ViewshedSpec& spec) {
  ViewshedSetup setup;
  Viewshed& v = setup.v;
  const geo::LatLon o = spec.observer;
  if (spec.absolute) {
    v.observerHeightM = spec.observerHeightM;
  } else {
    const double g = ground.heightAt(o);
    if (std::isnan(g)) {
      char b[96];
      std::snprintf(b, sizeof b, "%.6f, %.6f", o.latDeg, o.lonDeg);
      throw Error(std::string("--observer: ") + b +
                  " is on nodata: no ground to stand on (pass --absolute and a height above the ellipsoid)");
    }
    v.observerHeightM = g + spec.observerHeightM;
  }
  // The window: the grid's box around the geodesic circle of the radius (a pole inside it: all
  // columns, up to that pole's row).
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  glm::dvec2 lo = ground.gridOf(o), hi = lo;
  for (int k = 0; k < 144; ++k) {
    double lat = 0, lon = 0;
    geod.Direct(o.latDeg, o.lonDeg, k * 2.5, spec.radiusM, lat, lon);
    glm::dvec2 g = ground.gridOf({lat, lon});
    if (ground.wrapColumns() > 0) {  // the column nearest the observer's, across the seam
      const double w = double(ground.wrapColumns()), c = ground.gridOf(o).x;
      while (g.x - c > w / 2) g.x -= w;
      while (c - g.x > w / 2) g.x += w;
    }
    lo = glm::min(lo, g);
    hi = glm::max(hi, g);
  }
  for (double pole : {90.0, -90.0}) {
    double s = 0;
    geod.Inverse(o.latDeg, o.lonDeg, pole, o.lonDeg, s);
    if (s <= spec.radiusM && ground.georef().crs().kind == geo::CrsKind::Geographic) {
      lo.x = -1e18;
      hi.x = 1e18;
      const double row = ground.gridOf({pole, o.lonDeg}).y;
      lo.y = std::min(lo.y, row);
      hi.y = std::max(hi.y, row);
    }
  }
  v.col0 = std::clamp<int64_t>(int64_t(std::floor(lo.x)) - 1, 0, ground.width() - 1);
  v.row0 = std::clamp<int64_t>(int64_t(std::floor(lo.y)) - 1, 0, ground.height() - 1);
  v.width = std::clamp<int64_t>(int64_t(std::ceil(hi.x)) + 1, 0, ground.width()) - v.col0;
  v.height = std::clamp<int64_t>(int64_t(std::ceil(hi.y)) + 1, 0, ground.height()) - v.row0;
  v.width = std::max<int64_t>(v.width, 1);
  v.height = std::max<int64_t>(v.height, 1);
  v.cells.assign(size_t(v.width * v.height), Viewshed::kOutOfRange);

  // Each cell centre's place, and the geoid there for a geoid store.
  std::vector<geo::LatLon>& places = setup.places;
  places.resize(v.cells.size());
  for (int64_t r = 0; r < v.height; ++r)
    for (int64_t c = 0; c < v.width; ++c)
      places[size_t(r * v.width + c)] =
          ground.georef().gridToGeo(glm::dvec2(double(v.col0 + c) + 0.5, double(v.row0 + r) + 0.5));
  setup.geoid = geoidWindow(ground, v.col0, v.row0, v.width, v.height);
  setup.cellM = ground.cellMetresAt(o);
  setup.from = geo::ecefFromGeodetic(o.latDeg, o.lonDeg, v.observerHeightM);
  setup.threads = std::max(1, spec.threads > 0 ? spec.threads : int(std::thread::hardware_concurrency()));
  // The targets: each cell centre within the radius (along the geodesic) on ground, at the
  // target height above it.
  setup.targets.assign(v.cells.size(), glm::dvec3(0));
  setup.inRange.assign(v.cells.size(), 0);
  const GeoidWindow& geoid = setup.geoid;
  forRows(setup.threads, v.height, [&](int, int64_t r) {
    for (int64_t c = 0; c < v.width; ++c) {
      const size_t k = size_t(r * v.width + c);
      const geo::LatLon& p = places[k];
      double s = 0;
      geod.Inverse(o.latDeg, o.lonDeg, p.latDeg, p.lonDeg, s);
      if (s > spec.radiusM) continue;
      const double h = ground.cell(v.col0 + c, v.row0 + r);
      if (std::isnan(h)) continue;  // no ground: out of range, as gdal_viewshed's nodata
      const double hE = h + (geoid.n.empty() ? 0.0 : double(geoid.n[k]));
      setup.targets[k] = geo::ecefFromGeodetic(p.latDeg, p.lonDeg, hE + spec.targetHeightM);
      setup.inRange[k] = 1;
    }
  });
  return setup;
}

Viewshed viewshed(const GroundModel& ground, const ViewshedSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  ViewshedSetup setup = setupViewshed(ground, spec);
  Viewshed& v = setup.v;
  const GeoidWindow& geoid = setup.geoid;
  const size_t nt = size_t(setup.threads);
  std::vector<int64_t> visible(nt), invisible(nt), nodes(nt), patches(nt);
  forRows(setup.threads, v.height, [&](int t, int64_t r) {
    for (int64_t c = 0; c < v.width; ++c) {
      const size_t k = size_t(r * v.width + c);
      if (!setup.inRange[k]) continue;
      const PatchSight ps = sightOverPatches(ground, setup.from, setup.targets[k], spec.refraction, setup.cellM,
                                             geoid.n.empty() ? nullptr : &geoid);
      nodes[size_t(t)] += ps.nodes;
      patches[size_t(t)] += ps.patches;
      v.cells[k] = ps.visible ? Viewshed::kVisible : Viewshed::kInvisible;
      ++(ps.visible ? visible : invisible)[size_t(t)];
    }
  });
  for (size_t t = 0; t < nt; ++t) {
    v.visible += visible[t];
    v.invisible += invisible[t];
    v.nodes += nodes[t];
    v.patches += patches[t];
  }
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::move(setup.v);
}


}  // namespace tc::measure
