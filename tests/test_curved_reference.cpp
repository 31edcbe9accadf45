// The curved-earth reference for projected stores (app/reference/CurvedCaster) against closed
// formulas of the sphere: the horizon's depression acos(R / (R + h)) with R Euler's radius of the
// view's azimuth, the distance up to which a peak shows over the bulge, the sagitta's shift of
// hits on the real Olinda store (against the flat castPixel), and the bound the GPU's parabola
// z_cam + t dz + kappa t^2 keeps against the exact sphere. No GPU.
//
// The radii (GlobeSupport.h), the reference latitude (GeographicLib's UTM inverse of the grid's
// centre) and every expected value come from their formulas, apart from the caster and geo/.
// Stores named Synthetic are SYNTHETIC (a flat sea built in memory), not real data.

#include <GeographicLib/UTMUPS.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "app/reference/CurvedCaster.h"
#include "app/reference/Pinhole.h"
#include "tests/GlobeSupport.h"
#include "tests/RefcastSupport.h"

namespace {

using namespace tc::test;
using tc::reference::castCurvedPixel;
using tc::reference::castCurvedRay;
using tc::reference::Pinhole;

constexpr double kDeg = std::numbers::pi / 180.0;

// --- formulas, written apart from geo/ and the caster -------------------------------------------

/// The latitude of a UTM grid's centre by GeographicLib's own inverse.
double centreLatitudeDeg(const tc::clipmap::Manifest& m) {
  const auto& gt = m.transform;
  double lat = 0, lon = 0;
  GeographicLib::UTMUPS::Reverse(m.crs.zone, m.crs.north, gt.x0 + 0.5 * double(m.width) * gt.dx,
                                 gt.y0 + 0.5 * double(m.height) * gt.dy, lat, lon);
  return lat;
}
/// Unit local-frame direction (x east, y north, z up) of azimuth az (from north) and depression
/// dep (> 0 below the horizontal), radians.
glm::dvec3 dirOf(double az, double dep) {
  return {std::cos(dep) * std::sin(az), std::cos(dep) * std::cos(az), -std::sin(dep)};
}
/// A level pinhole looking along azimuth azDeg (local frame: the grid's north).
Pinhole levelPinhole(glm::dvec3 eyeGrid, double azDeg, double fovYDeg, int w, int h, double rx, double ry) {
  Pinhole p;
  p.eyeGrid = eyeGrid;
  p.fwd = dirOf(azDeg * kDeg, 0);
  p.right = {std::cos(azDeg * kDeg), -std::sin(azDeg * kDeg), 0};
  p.up = {0, 0, 1};
  p.tanHalfY = std::tan(0.5 * fovYDeg * kDeg);
  p.tanHalfX = p.tanHalfY * double(w) / double(h);
  p.width = w;
  p.height = h;
  p.metresPerColumn = rx;
  p.metresPerRow = ry;
  return p;
}
/// The boundary of a predicate on a real interval: pred(lo) and !pred(hi), bisected `iters` times;
/// returns the last point known to hold.
double bisect(double lo, double hi, int iters, const std::function<bool(double)>& pred) {
  for (int k = 0; k < iters; ++k) {
    const double mid = 0.5 * (lo + hi);
    (pred(mid) ? lo : hi) = mid;
  }
  return lo;
}

// --- the SYNTHETIC sea -----------------------------------------------------------------------------

const tc::geo::Crs kUtm32N = tc::geo::Crs::utm(32, true, "UTM 32N");

constexpr int64_t kSeaN = 2048;    // cells a side
constexpr double kSeaCellM = 200;  // 409.6 km a side: the horizon from 2 km (160 km) on the grid
constexpr int64_t kPeakCol = 1800, kPeakRow = 400;
constexpr float kPeakM = 3000;

/// SYNTHETIC: a flat sea at 0 m, 2048 x 2048 cells of 200 m in UTM 32N near 49.6 N, with one
/// cell (kPeakCol, kPeakRow) at 3000 m.
const HeightPyramid& sea() {
  static const auto p =
      syntheticStore(kSeaN, kSeaN, kUtm32N, {300000, kSeaCellM, 5700000, -kSeaCellM}, 256,
                     [](int64_t c, int64_t r) { return c == kPeakCol && r == kPeakRow ? kPeakM : 0.f; });
  return *p;
}

/// Real data: Olinda (UTM 25S, 111 x 111 cells of 90 m) as the stores fixture builds it.
const HeightPyramid& olinda() {
  static const auto p = std::make_unique<HeightPyramid>(tc::clipmap::Store::open(storeDir() + "/olinda.tcs"));
  return *p;
}

const CastOptions kExact = opts(LodRule::Exact, kNoCap);

// --- small cases -----------------------------------------------------------------------------------

TEST(CurvedReference, StraightDownHeightScaleNodataAndRefusalSynthetic) {
  // SYNTHETIC: 16 x 16 cells of 10 m at 10 m, one nodata cell, one at 0 m (H_min = 0).
  auto ts = makeStore(
      16, 16,
      filled(16, 16, [](int64_t c, int64_t r) { return c == 2 && r == 5     ? kNaN
                                                       : c == 15 && r == 15 ? 0.f
                                                                            : 10.f; }),
      16, 10);
  auto o = kExact;
  o.heightScale = 3;  // boxes 30 m high
  const CastHit down = castCurvedRay(*ts->pyramid, {4.5, 4.5, 100}, {0, 0, -1}, o);
  ASSERT_TRUE(down.hit);
  EXPECT_DOUBLE_EQ(down.t, 70);
  EXPECT_DOUBLE_EQ(down.heightM, 10);
  EXPECT_EQ(down.level, 0);
  EXPECT_FALSE(castCurvedRay(*ts->pyramid, {2.5, 5.5, 100}, {0, 0, -1}, o).hit);  // nodata: no terrain
  EXPECT_FALSE(castCurvedRay(*ts->pyramid, {4.5, 4.5, 100}, {0, 0, 1}, o).hit);
  EXPECT_FALSE(castCurvedRay(*ts->pyramid, {-3, 4.5, 100}, {0, 0, -1}, o).hit);  // off the grid
  // Inside a box: hit at once. From off the grid, level at 20 m: the west wall of column 0.
  const CastHit inside = castCurvedRay(*ts->pyramid, {4.5, 4.5, 20}, {1, 0, 0}, o);
  ASSERT_TRUE(inside.hit);
  EXPECT_EQ(inside.t, 0);
  const CastHit wall = castCurvedRay(*ts->pyramid, {-2, 4.5, 20}, {1, 0, 0}, o);
  ASSERT_TRUE(wall.hit);
  // 20 m of arc east from 20 m up: t = (R + 20) tan(20 / R), R = N (6e-5 m more than 20).
  const double rEast = eulerRadius(centreLatitudeDeg(ts->manifest()), 90);
  EXPECT_NEAR(wall.t, (rEast + 20) * std::tan(20 / rEast), 1e-9);
  EXPECT_NEAR(wall.col, 0, 1e-12);
  EXPECT_NEAR(wall.heightM * 3, 20 / std::cos(20 / rEast) + rEast * (1 / std::cos(20 / rEast) - 1), 1e-8);
  // From below H_min, rising (0.1 a metre): in through a box's floor at 0 m, about 5 / 0.1 m on.
  const glm::dvec3 rising = glm::normalize(glm::dvec3(1, 0, 0.1));
  const CastHit floor = castCurvedRay(*ts->pyramid, {4.5, 4.5, -5}, rising, o);
  ASSERT_TRUE(floor.hit);
  EXPECT_NEAR(floor.heightM, 0, 1e-9);
  EXPECT_NEAR(floor.t, 5 / rising.z, 0.01);
  EXPECT_FALSE(castCurvedRay(*ts->pyramid, {4.5, 4.5, -5}, {1, 0, 0}, o).hit);  // under the floor to the edge
  o.heightScale = 0;
  EXPECT_THROW(castCurvedRay(*ts->pyramid, {4.5, 4.5, 100}, {0, 0, -1}, o), std::invalid_argument);
  // A geographic store is refused: the globe is GlobeCaster's.
  const auto geographic = syntheticGeographicStore(16, 16, {0, 1, 16, -1}, 16, [](int64_t, int64_t) { return 0.f; });
  EXPECT_THROW(castCurvedRay(*geographic, {8, 8, 100}, {0, 0, -1}, kExact), std::invalid_argument);
}

// --- the horizon and the peak over the bulge (SYNTHETIC sea) --------------------------------------

/// A level view from height h along azimuth az: the sea's horizon lies acos(R / (R + h)) below the
/// horizontal, R = Euler's radius of az. Found twice: by bisecting the ray's depression (to
/// 1e-12 rad), and as castCurvedPixel's first ground row of a 4800-row image of the centre
/// column (the globe reference's search), reported in pixels of a 48-row image of the same view.
TEST(CurvedReference, HorizonDepressionSynthetic) {
  const HeightPyramid& pyr = sea();
  const double lat = centreLatitudeDeg(pyr.manifest());
  const int kReportRows = 48, kFineRows = 4800;
  struct View {
    double azDeg;
    glm::dvec2 eye;  // the south edge looking north, the west edge looking east, the south-west corner
  };
  const View views[] = {{0, {10.5, 2047.5}}, {90, {0.5, 1500.5}}, {45, {0.5, 2047.5}}};
  for (double h : {100.0, 1000.0, 2000.0}) {
    double worstRad = 0, worstPx = 0;
    for (const View& v : views) {
      const double R = eulerRadius(lat, v.azDeg), dip = std::acos(R / (R + h));
      const glm::dvec3 eye{v.eye, h};
      const double az = v.azDeg * kDeg;
      const double measured = bisect(0, 2 * dip, 60, [&](double dep) {  // last depression of the sky
        return !castCurvedRay(pyr, eye, dirOf(az, dep), kExact).hit;
      });
      EXPECT_NEAR(measured, dip, 1e-9) << "h " << h << " az " << v.azDeg;
      worstRad = std::max(worstRad, std::abs(measured - dip));
      if (v.azDeg == 0 || v.azDeg == 90) {
        // The other principal radius would move it by far more than the tolerance: the test
        // tells M from N (8e-6 rad at 100 m, 2e-6 at 2 km).
        const double rOther = v.azDeg == 0 ? primeVertical(lat) : meridional(lat);
        EXPECT_GT(std::abs(std::acos(rOther / (rOther + h)) - dip), 1000 * 1e-9);
      }
      const double fovDeg = 4 * dip / kDeg;
      const Pinhole cam = levelPinhole(eye, v.azDeg, fovDeg, 65, kFineRows, kSeaCellM, kSeaCellM);
      const int lastSky =
          lastTrue(0, kFineRows - 1, [&](int py) { return !castCurvedPixel(pyr, cam, 32, py, kExact).hit; });
      const double rowFine = lastSky + 1;  // between the last sky centre and the first sea centre
      const double expected = kFineRows / 2.0 * (1 + std::tan(dip) / cam.tanHalfY);
      const double errPx = std::abs(rowFine - expected) * kReportRows / kFineRows;
      EXPECT_LT(errPx, 0.01) << "h " << h << " az " << v.azDeg;
      worstPx = std::max(worstPx, errPx);
    }
    std::printf(
        "SYNTHETIC sea, horizon from %g m (lat %.3f): worst |dip - acos(R/(R+h))| %.2e rad; first sea row "
        "off by %.4f px of a %d-row image (fov 4 dips)\n",
        h, lat, worstRad, worstPx, kReportRows);
  }
}

/// The one 3000 m cell on the flat sea is visible from height h0 exactly while its near face is
/// within R acos(R / (R + h0)) + R acos(R / (R + H)) of the camera's nadir (arc), about
/// sqrt(2 R h0) + sqrt(2 R H). Visible: the ray just above the sea's horizon (found by bisection,
/// the peak counting as not sea) hits the peak. The limit is found by bisecting the distance.
TEST(CurvedReference, PeakOverTheBulgeSynthetic) {
  const HeightPyramid& pyr = sea();
  const double lat = centreLatitudeDeg(pyr.manifest()), H = kPeakM;
  for (double azDeg : {90.0, 0.0})
    for (double h0 : {100.0, 1000.0}) {
      const double az = azDeg * kDeg;
      // The camera at distance D (m) from the peak's near face: west of it looking east, or south
      // of it looking north, over the middle of the peak's row (column).
      auto eyeAt = [&](double D) {
        return azDeg == 90 ? glm::dvec3(double(kPeakCol) - D / kSeaCellM, double(kPeakRow) + 0.5, h0)
                           : glm::dvec3(double(kPeakCol) + 0.5, double(kPeakRow + 1) + D / kSeaCellM, h0);
      };
      int casts = 0;
      auto visible = [&](double D) {
        const glm::dvec3 eye = eyeAt(D);
        auto onSea = [&](double dep) {
          const CastHit c = castCurvedRay(pyr, eye, dirOf(az, dep), kExact);
          ++casts;
          return c.hit && c.heightM < 1;
        };
        const double horizon = bisect(0.2, -0.01, 60, onSea);  // the last sea depression
        const CastHit above = castCurvedRay(pyr, eye, dirOf(az, horizon - 1e-10), kExact);
        return above.hit && above.heightM > 1;
      };
      const double R = eulerRadius(lat, azDeg);
      const double exact = R * (std::acos(R / (R + h0)) + std::acos(R / (R + H)));
      const double approx = std::sqrt(2 * R * h0) + std::sqrt(2 * R * H);
      ASSERT_TRUE(visible(0.6 * exact)) << "az " << azDeg << " h0 " << h0;
      ASSERT_FALSE(visible(exact + 1e4)) << "az " << azDeg << " h0 " << h0;
      const double limit = bisect(0.6 * exact, exact + 1e4, 30, visible);  // to ~0.2 mm
      EXPECT_NEAR(limit, exact, 0.5) << "az " << azDeg << " h0 " << h0;
      EXPECT_NEAR(limit, approx, kSeaCellM) << "az " << azDeg << " h0 " << h0;
      // Up to the formula's distance and not beyond, a cell either way.
      EXPECT_TRUE(visible(approx - kSeaCellM));
      EXPECT_FALSE(visible(approx + kSeaCellM));
      std::printf(
          "SYNTHETIC sea, %g m peak from %g m looking %s: visible up to %.2f m; R(acos+acos) %.2f m (off "
          "%.3f m), sqrt(2Rh0)+sqrt(2RH) %.2f m (off %.2f m); %d casts\n",
          H, h0, azDeg == 90 ? "east" : "north", limit, exact, limit - exact, approx, limit - approx, casts);
    }
}

// --- the real Olinda store against the flat caster ------------------------------------------------

struct Comparison {
  int pixels = 0, bothHit = 0, maskDiffer = 0, cellDiffer = 0, sameTop = 0;
  int near = 0, nearDiffer = 0, far = 0, farDiffer = 0;  // hits within 4 km (sagitta < 1.3 m), beyond 8 km (> 5 m)
  double maxDt = 0, maxSagittaErr = 0, maxDheight = 0, curvedUs = 0, flatUs = 0;
};

/// Casts every pixel of cam with the curved reference and the flat castPixel (Exact LOD) over
/// Olinda. Where both hit the top of the same level-0 cell, the curved hit is further along the
/// ray by the sagitta over the ray's descent: z_cam + t_f dz = h = z_cam + t_c dz + rho^2 / (2R)
/// (rho = t_c hyp, R Euler's radius of the ray's azimuth) gives t_c - t_f = rho^2 / (2R (-dz)),
/// exact to O(rho^4 / R^3), 1e-4 m here.
Comparison compareWithFlat(const Pinhole& cam) {
  const HeightPyramid& pyr = olinda();
  const double lat = centreLatitudeDeg(pyr.manifest());
  Comparison c;
  std::vector<CastHit> curved, flat;
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) curved.push_back(castCurvedPixel(pyr, cam, px, py, kExact));
  auto t1 = Clock::now();
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) flat.push_back(castPixel(pyr, cam, px, py, kExact));
  auto t2 = Clock::now();
  c.pixels = cam.width * cam.height;
  c.curvedUs = std::chrono::duration<double, std::micro>(t1 - t0).count() / c.pixels;
  c.flatUs = std::chrono::duration<double, std::micro>(t2 - t1).count() / c.pixels;
  for (int py = 0; py < cam.height; ++py)
    for (int px = 0; px < cam.width; ++px) {
      const size_t i = size_t(py * cam.width + px);
      const CastHit &a = curved[i], &b = flat[i];
      if (a.hit != b.hit) ++c.maskDiffer;
      if (!a.hit || !b.hit) continue;
      ++c.bothHit;
      const double dt = a.t - b.t;
      c.maxDt = std::max(c.maxDt, std::abs(dt));
      c.maxDheight = std::max(c.maxDheight, std::abs(a.heightM - b.heightM));
      const int64_t ac = int64_t(std::floor(a.col)), ar = int64_t(std::floor(a.row));
      const bool other = ac != int64_t(std::floor(b.col)) || ar != int64_t(std::floor(b.row));
      const double rhoFlat =
          std::hypot((b.col - cam.eyeGrid.x) * cam.metresPerColumn, (b.row - cam.eyeGrid.y) * cam.metresPerRow);
      if (rhoFlat < 4000) ++c.near, c.nearDiffer += other;
      if (rhoFlat > 8000) ++c.far, c.farDiffer += other;
      if (other) {
        ++c.cellDiffer;
        continue;
      }
      const double top = double(pyr.at(0, ac, ar));
      if (std::abs(a.heightM - top) > 1e-6 || std::abs(b.heightM - top) > 1e-6) continue;  // a wall
      ++c.sameTop;
      const glm::dvec3 g = cam.rayGrid(px + 0.5, py + 0.5);
      const glm::dvec3 d{g.x * cam.metresPerColumn, -g.y * cam.metresPerRow, g.z};
      const double hyp = std::hypot(d.x, d.y);
      const double R = eulerRadius(lat, std::atan2(d.x, d.y) / kDeg), rho = a.t * hyp;
      const double expected = rho * rho / (2 * R * -d.z);
      c.maxSagittaErr = std::max(c.maxSagittaErr, std::abs(dt - expected));
    }
  return c;
}

void printComparison(const char* what, const Comparison& c) {
  std::printf(
      "Olinda (real), %s: %d px, hit masks differ %d (%.2f %%), both hit %d, other cell %d (%.1f %%; within 4 km "
      "%d of %d, beyond 8 km %d of %d), same top %d: max |t_c - t_f - rho^2/(2R(-dz))| %.2e m; max |dt| %.2f m, "
      "max |dheight| %.2f m; %.2f us a ray curved, %.2f flat\n",
      what, c.pixels, c.maskDiffer, 100.0 * c.maskDiffer / c.pixels, c.bothHit, c.cellDiffer,
      100.0 * c.cellDiffer / std::max(1, c.bothHit), c.nearDiffer, c.near, c.farDiffer, c.far, c.sameTop,
      c.maxSagittaErr, c.maxDt, c.maxDheight, c.curvedUs, c.flatUs);
}

/// From 2,500 m over the south-west corner looking north-east across the store (hits 3-14 km
/// away, sagitta up to 15 m): the hit masks agree, the hits move by the sagitta.
TEST(CurvedReference, OlindaFromAboveAgreesWithFlatButForTheSagitta) {
  const auto m = olinda().manifest();
  const tc::geo::LatLon p = m.georef().gridToGeo({5, 105});
  const Pinhole cam = Pinhole::fromPose(m.georef(), {p.latDeg, p.lonDeg, 2500, 45, -20, 0}, 60, 160, 120);
  const Comparison c = compareWithFlat(cam);
  printComparison("2500 m, pitch -20", c);
  EXPECT_LE(c.maskDiffer, c.pixels / 100);
  EXPECT_GT(c.sameTop, c.pixels / 4);
  EXPECT_LT(c.maxSagittaErr, 5e-3);
  EXPECT_GT(c.cellDiffer, c.bothHit / 20);  // the sagitta matters: hits land in other cells
  EXPECT_GT(c.maxDt, 20);
  // Where the sagitta is large, hits move cells far more often than where it is not.
  ASSERT_GT(c.near, 500);
  ASSERT_GT(c.far, 500);
  EXPECT_GT(double(c.farDiffer) / c.far, 3.0 * double(c.nearDiffer) / c.near);
}

/// Grazing: from 120 m over the south-west corner looking across at pitch -0.6. The far hits
/// are a few metres of sagitta from going over the terrain: the answers differ measurably.
TEST(CurvedReference, OlindaGrazingDiffersFromFlat) {
  const auto m = olinda().manifest();
  const tc::geo::LatLon p = m.georef().gridToGeo({2, 109});
  const Pinhole cam = Pinhole::fromPose(m.georef(), {p.latDeg, p.lonDeg, 120, 45, -0.6, 0}, 20, 160, 120);
  const Comparison c = compareWithFlat(cam);
  printComparison("120 m, pitch -0.6, grazing", c);
  EXPECT_LT(c.maxSagittaErr, 5e-2);
  EXPECT_GT(c.maskDiffer + c.cellDiffer, c.pixels / 50);
  EXPECT_GT(c.maxDt, 500);
}

// --- the GPU's parabola against the sphere (formulas only, no caster) ----------------------------

/// The renderer's curved flat frame lifts the ray by kappa t^2, kappa = (dN^2 / M + dE^2 / N) / 2,
/// and compares z_cam + t dz + kappa t^2 with the terrain at the ray's flat horizontal position
/// rho = t hyp. Here both are set against the exact sphere of radius R = R(alpha) for the point P
/// at horizontal distance rho from the nadir's axis and height h above the sphere, reached by a
/// ray from z_cam:
///  - kappa t^2 = rho^2 / (2R) (the same curvature);
///  - h - (z_cam + t dz + kappa t^2) = rho^4 / (8R^3) - rho^2 h / (2R^2) + O(rho^6/R^5): within
///    rho^4 / (8R^3) + 1 cm for points near the sphere (|h| <= 10 m, rho <= 200 km), and within
///    rho^4 / (8R^3) + rho^2 |h| / (2R^2) + 1 cm for any h (a terrain of height h is a sphere of
///    R + h: the flat-frame sagitta over-counts it, 4 m for 8848 m at 200 km); not z_cam's;
///  - P's arc from the nadir is R asin(rho / (R + h)): rho + rho^3 / (6R^2) - rho h / R, so the
///    parabola reads the terrain rho^3 / (6R^2) short of the sphere's place (33 m at 200 km).
TEST(CurvedReference, ParabolaAgainstTheSphere) {
  double worstNear = 0, worstRatio = 0, worstExpansion = 0, worstArc = 0, quartic200 = 0, everest200 = 0;
  for (double lat : {0.0, -8.0, 49.6, 70.0})
    for (double azDeg : {0.0, 30.0, 90.0, 135.0}) {
      const double M = meridional(lat), N = primeVertical(lat), R = eulerRadius(lat, azDeg), az = azDeg * kDeg;
      for (double zCam : {10.0, 1000.0, 10000.0})
        for (double rho : {1e3, 1e4, 5e4, 1e5, 2e5})
          for (double h : {-10.0, 0.0, 10.0, 3000.0, 8848.0}) {
            // The sphere's centre at the origin, the camera on the z axis: P at rho from the axis.
            const glm::dvec3 cam{0, 0, R + zCam};
            const glm::dvec3 p{rho * std::sin(az), rho * std::cos(az), std::sqrt((R + h) * (R + h) - rho * rho)};
            const double t = glm::length(p - cam);
            const glm::dvec3 d = (p - cam) / t;
            ASSERT_NEAR(t * std::hypot(d.x, d.y), rho, 1e-9 * rho);
            const double kappa = 0.5 * (d.y * d.y / M + d.x * d.x / N);
            EXPECT_NEAR(kappa * t * t, rho * rho / (2 * R), 1e-12 * rho * rho / R);
            const double err = h - (zCam + t * d.z + kappa * t * t);  // exact height - the parabola's
            const double quartic = std::pow(rho, 4) / (8 * R * R * R), hTerm = rho * rho * h / (2 * R * R);
            EXPECT_LE(std::abs(err), quartic + std::abs(hTerm) + 0.01) << lat << " " << azDeg << " " << rho << " " << h;
            EXPECT_NEAR(err, quartic - hTerm, 0.01) << lat << " " << azDeg << " " << rho << " " << h;
            worstExpansion = std::max(worstExpansion, std::abs(err - (quartic - hTerm)));
            const double arc = R * std::asin(rho / (R + h));
            if (std::abs(h) <= 10) {
              EXPECT_LE(std::abs(err), quartic + 0.01) << lat << " " << azDeg << " " << rho << " " << h;
              EXPECT_NEAR(arc - rho, std::pow(rho, 3) / (6 * R * R) - rho * h / R, 0.02);
              worstNear = std::max(worstNear, std::abs(err));
              if (h == 0 && rho >= 1e5) worstRatio = std::max(worstRatio, std::abs(err) / quartic);
            }
            if (rho == 2e5 && h == 0) worstArc = std::max(worstArc, arc - rho);
            if (rho == 2e5 && h == 0) quartic200 = std::max(quartic200, quartic);
            if (rho == 2e5 && h == 8848) everest200 = std::max(everest200, std::abs(err));
          }
    }
  std::printf(
      "parabola vs sphere (formulas): |h| <= 10 m, rho <= 200 km: worst |error| %.3f m (rho^4/8R^3 at "
      "200 km: %.3f m; error / it at h = 0: %.4f); worst off the expansion rho^4/8R^3 - rho^2 h/2R^2: %.2e m; "
      "|error| at 8848 m, 200 km: %.2f m; arc - rho at 200 km, h = 0: %.2f m\n",
      worstNear, quartic200, worstRatio, worstExpansion, everest200, worstArc);
}

// --- the exact walk against a brute-force march (SYNTHETIC) ----------------------------------------

/// Brute force, written from the geometry apart from the caster: march the 3D ray C + t d over
/// the sphere of R = R(alpha) (the camera at (0, 0, R + z), the sphere's centre at the origin) in
/// steps of stepM; map each point to (height |P| - R, arc east and north from the nadir, col,
/// row); the first point inside a box [H_min, H(cell)] * scale, then bisection against the last
/// point outside. +inf for none. A sliver of a box thinner than stepM along the ray can be
/// stepped over.
double bruteForceT(const HeightPyramid& pyr, glm::dvec3 eye, glm::dvec3 d, double scale, double stepM) {
  const auto& m = pyr.manifest();
  const double lat = centreLatitudeDeg(m), rx = m.transform.dx, ry = -m.transform.dy;
  const double R = eulerRadius(lat, std::atan2(d.x, d.y) / kDeg);
  const double top = m.hMaxM * scale;
  auto inside = [&](double t, double& height) {
    const glm::dvec3 p{t * d.x, t * d.y, R + eye.z + t * d.z};
    height = glm::length(p) - R;
    const double rho = std::hypot(p.x, p.y), arc = R * std::atan2(rho, p.z);
    const double east = rho > 0 ? arc * p.x / rho : 0, north = rho > 0 ? arc * p.y / rho : 0;
    const double col = eye.x + east / rx, row = eye.y - north / ry;
    if (!(col >= 0 && row >= 0 && col < double(m.width) && row < double(m.height))) return false;
    const float h = pyr.at(0, int64_t(col), int64_t(row));
    return !std::isnan(h) && height >= m.hMinM * scale && height <= double(h) * scale;
  };
  double height = 0, ignored = 0;
  if (inside(0, height)) return 0;
  for (double t = 0; t < 1e6;) {
    const double prev = height, next = t + stepM;
    if (inside(next, height)) {
      double lo = t, hi = next;
      while (hi - lo > 1e-7) (inside(0.5 * (lo + hi), ignored) ? hi : lo) = 0.5 * (lo + hi);
      return hi;
    }
    if (height > top && height > prev) break;  // above every box and rising: never back down
    t = next;
  }
  return kInf;
}

/// SYNTHETIC: 128 x 128 cells of 1 km in UTM 32N, random heights to 3 km (some nodata), heights
/// scaled 1x or 4x; cameras on and off the grid, above and among the boxes, rays down, level,
/// up, straight down. The exact walk against the march at a 32nd of a cell.
TEST(CurvedReference, ExactWalkAgreesWithBruteForceSynthetic) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u01(0, 1);
  const auto pyrP = syntheticStore(128, 128, kUtm32N, {400000, 1000, 5600000, -1000}, 32, [&](int64_t c, int64_t r) {
    return (r * 128 + c) % 37 == 5 ? kNaN : float(3000 * u01(rng));
  });
  const HeightPyramid& pyr = *pyrP;
  int hits = 0, misses = 0, sliver = 0;
  double worst = 0;
  for (int k = 0; k < 400; ++k) {
    const double scale = k % 2 ? 4 : 1;
    const bool low = k % 3 == 0;  // among the boxes
    const glm::dvec3 eye{176 * u01(rng) - 24, 176 * u01(rng) - 24,
                         low ? 3000 * scale * u01(rng) : 2e4 * u01(rng) + 3000 * scale};
    const double dep = k % 50 == 7 ? 90 : (low ? 20 * u01(rng) - 5 : 60 * u01(rng) - 1);
    const glm::dvec3 d = k % 50 == 7 ? glm::dvec3(0, 0, -1) : dirOf(2 * std::numbers::pi * u01(rng), dep * kDeg);
    auto o = kExact;
    o.heightScale = scale;
    const CastHit h = castCurvedRay(pyr, eye, d, o);
    double tb = bruteForceT(pyr, eye, d, scale, 1000.0 / 32);
    if (std::isinf(tb) && !h.hit) {
      ++misses;
      continue;
    }
    // The march can step over a corner the walk meets: then it hits later or not at all. Such a
    // ray is marched again at a 2048th of a cell, and must then agree.
    if (h.hit && (std::isinf(tb) || tb > h.t + 1e-3)) {
      ++sliver;
      tb = bruteForceT(pyr, eye, d, scale, 1000.0 / 2048);
    }
    ASSERT_TRUE(h.hit) << "ray " << k << ": the march hits at " << tb;
    EXPECT_NEAR(h.t, tb, 1e-5) << "ray " << k;
    worst = std::max(worst, std::abs(h.t - tb));
    ++hits;
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(misses, 50);
  EXPECT_LE(sliver, 8);
  std::printf(
      "SYNTHETIC random boxes: %d hits, %d misses agree, %d corners the march stepped over (marched again finer); "
      "worst |t - "
      "t_march| %.2e m\n",
      hits, misses, sliver, worst);
}

}  // namespace
