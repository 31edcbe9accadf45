// The globe reference (geo/Globe, app/reference/GlobeCaster): the camera against closed
// formulas, and casts against the geometry of the WGS84 ellipsoid (horizon depression, the
// disc's apparent size, the visibility of a peak over the bulge), the aspect of Svalbard on the
// real ETOPO5 store against GeographicLib's geodesics (and the flat frame's 5x error there),
// and cameras 1 m above the ground at the poles and the antimeridian. No GPU.
//
// Pixel measurements search a tall image for the row (or column) where the answer changes, so
// that an edge is found to a fraction of a pixel of the small image it is reported in.

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "app/reference/GlobeCaster.h"
#include "app/reference/Pinhole.h"
#include "geo/Globe.h"
#include "tests/GlobeSupport.h"
#include "tests/RefcastSupport.h"

namespace {

using namespace tc::test;
using tc::geo::CameraPose;
using tc::geo::GlobeCamera;
using tc::geo::makeGlobeCamera;
using tc::reference::castGlobePixel;
using tc::reference::castGlobeRay;

constexpr double kDeg = std::numbers::pi / 180.0;
const double kA = GeographicLib::Constants::WGS84_a(), kF = GeographicLib::Constants::WGS84_f();
const double kE2 = kF * (2 - kF), kB = kA * (1 - kF);

// --- formulas, written apart from geo/Globe (the radii: GlobeSupport.h) -------------------------

glm::dvec3 ecefFormula(double latDeg, double lonDeg, double h) {
  const double n = primeVertical(latDeg), p = latDeg * kDeg, l = lonDeg * kDeg;
  return {(n + h) * std::cos(p) * std::cos(l), (n + h) * std::cos(p) * std::sin(l), (n * (1 - kE2) + h) * std::sin(p)};
}
glm::dvec3 upFormula(double latDeg, double lonDeg) {
  const double p = latDeg * kDeg, l = lonDeg * kDeg;
  return {std::cos(p) * std::cos(l), std::cos(p) * std::sin(l), std::sin(p)};
}
bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// SYNTHETIC: the whole globe at 0 m, 1 degree cells, 16-texel tiles (6 levels).
const HeightPyramid& zeroGlobe() {
  static const auto p = syntheticGeographicStore(360, 180, {-180, 1, 90, -1}, 16, [](int64_t, int64_t) { return 0.f; });
  return *p;
}

/// Real data: ETOPO5 as the stores fixture builds it.
const HeightPyramid& etopo5() {
  static const auto p = std::make_unique<HeightPyramid>(tc::clipmap::Store::open(storeDir() + "/etopo5.tcs"));
  return *p;
}

// --- the camera ----------------------------------------------------------------------------------

TEST(GlobeCamera, EcefRoundTripsAgainstTheFormula) {
  for (double lat : {-90.0, -89.9, -45.0, 0.0, 12.5, 78.5, 90.0})
    for (double lon : {-180.0, -179.99, 0.0, 16.0, 179.99, 180.0})
      for (double h : {-10000.0, 0.0, 1.0, 4e7}) {
        const glm::dvec3 p = tc::geo::ecefFromGeodetic(lat, lon, h), q = ecefFormula(lat, lon, h);
        EXPECT_LT(glm::length(p - q), 1e-6 * std::max(1.0, glm::length(q) / 6.4e6)) << lat << " " << lon << " " << h;
        const tc::geo::Geodetic g = tc::geo::geodeticFromEcef(p);
        EXPECT_NEAR(g.latDeg, lat, 1e-12);
        EXPECT_NEAR(g.heightM, h, 1e-6);
        if (std::abs(lat) < 90) {
          EXPECT_NEAR(std::remainder(g.lonDeg - lon, 360.0), 0, 1e-12);
        }
      }
}

TEST(GlobeCamera, AxesFollowHeadingPitchAndRoll) {
  for (double lat : {-60.0, 0.0, 45.0, 78.5})
    for (double lon : {-179.99, 16.0, 180.0}) {
      const glm::dvec3 up = upFormula(lat, lon), east{-std::sin(lon * kDeg), std::cos(lon * kDeg), 0};
      const glm::dvec3 north = glm::cross(up, east);
      const GlobeCamera down = makeGlobeCamera({lat, lon, 1000, 30, -90, 0}, 45, 64, 48);
      EXPECT_LT(glm::length(down.forward + up), 1e-12);
      const GlobeCamera e = makeGlobeCamera({lat, lon, 1000, 90, 0, 0}, 45, 64, 48);
      EXPECT_LT(glm::length(e.forward - east), 1e-12);
      EXPECT_LT(glm::length(e.up - up), 1e-12);
      const GlobeCamera n = makeGlobeCamera({lat, lon, 1000, 0, 20, 0}, 45, 64, 48);
      EXPECT_LT(glm::length(n.forward - (std::cos(20 * kDeg) * north + std::sin(20 * kDeg) * up)), 1e-12);
      EXPECT_LT(glm::length(n.right - east), 1e-12);
      // Roll 90 banks right: the image's right points down.
      const GlobeCamera r = makeGlobeCamera({lat, lon, 1000, 0, 0, 90}, 45, 64, 48);
      EXPECT_LT(glm::length(r.right + up), 1e-12);
      EXPECT_LT(glm::length(e.posEcef - ecefFormula(lat, lon, 1000)), 1e-6);
    }
}

TEST(GlobeCamera, PolesAndAntimeridianAreFiniteAndConsistent) {
  for (double lat : {-90.0, 90.0, 89.9999999})
    for (double lon : {-180.0, 180.0, 0.0, 73.0})
      for (double heading : {0.0, 90.0, 225.0}) {
        const GlobeCamera c = makeGlobeCamera({lat, lon, 500, heading, -30, 10}, 60, 64, 48);
        ASSERT_TRUE(finite(c.posEcef) && finite(c.forward) && finite(c.right) && finite(c.up));
        EXPECT_NEAR(glm::dot(c.forward, c.right), 0, 1e-12);
        EXPECT_NEAR(glm::dot(c.forward, c.up), 0, 1e-12);
        EXPECT_NEAR(glm::length(glm::cross(c.right, c.up) + c.forward), 0,
                    1e-12);  // (right, up, -forward) right-handed, as makeCamera
        EXPECT_NEAR(glm::dot(c.forward, upFormula(lat, lon)), -0.5, 1e-9);  // pitch -30
        EXPECT_LT(glm::length(c.ray(32, 24) - c.forward), 1e-12);
        glm::dvec2 s;
        ASSERT_TRUE(c.project(c.posEcef + 1000.0 * c.ray(10.5, 7.5), s));
        EXPECT_NEAR(s.x * 64, 10.5, 1e-9);
        EXPECT_NEAR((1 - s.y) * 48, 7.5, 1e-9);
      }
  // The pole's basis is the limit along the longitude.
  for (double lon : {-180.0, 0.0, 73.0}) {
    const auto p = tc::geo::enuBasis(90, lon), q = tc::geo::enuBasis(90 - 1e-9, lon);
    EXPECT_LT(glm::length(p.north - q.north) + glm::length(p.east - q.east) + glm::length(p.up - q.up), 1e-9);
    const auto s = tc::geo::enuBasis(-90, lon), t = tc::geo::enuBasis(-90 + 1e-9, lon);
    EXPECT_LT(glm::length(s.north - t.north) + glm::length(s.east - t.east) + glm::length(s.up - t.up), 1e-9);
  }
}

// --- casts against geometry ----------------------------------------------------------------------

TEST(GlobeReference, RefusesAProjectedStore) {
  auto ts = makeStore(16, 16, filled(16, 16, [](int64_t, int64_t) { return 1.f; }), 16);
  const GlobeCamera c = makeGlobeCamera({0, 0, 100, 0, -90, 0}, 45, 8, 8);
  EXPECT_THROW(castGlobePixel(*ts->pyramid, c, 4, 4, opts(LodRule::Paper)), std::invalid_argument);
}

TEST(GlobeReference, SkyMissesFarCameraHitsSynthetic) {
  const auto o = opts(LodRule::Paper, kNoCap);
  const CastHit sky = castGlobePixel(zeroGlobe(), makeGlobeCamera({10, 20, 1000, 0, 30, 0}, 45, 8, 8), 4, 4, o);
  EXPECT_FALSE(sky.hit);
  EXPECT_EQ(sky.steps, 0);  // never meets the store's top shell: no box visited
  const CastHit far = castGlobePixel(zeroGlobe(), makeGlobeCamera({0, 0.5, 4e7, 0, -90, 0}, 10, 9, 9), 4, 4, o);
  ASSERT_TRUE(far.hit);
  EXPECT_NEAR(far.t, 4e7, 1e-6);
  EXPECT_NEAR(far.col, 180.5, 1e-9);
  EXPECT_NEAR(far.row, 90, 1e-9);
  EXPECT_EQ(far.heightM, 0);
}

/// On the zero globe every hit is where the ray meets the ellipsoid x^2/a^2 + y^2/a^2 + z^2/b^2 = 1,
/// a quadratic in t: random cameras from 1 m to 40,000 km up (the poles, the seam), random pixels.
TEST(GlobeReference, ZeroGlobeHitsTheEllipsoidQuadricSynthetic) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0, 1);
  const auto o = opts(LodRule::Paper, kNoCap);
  int hits = 0, misses = 0;
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    const double lat = k % 7 == 0 ? (k % 14 == 0 ? 90.0 : -90.0) : 180 * u01(rng) - 90;
    const double lon = k % 7 == 1 ? (k % 14 == 1 ? 180.0 : -179.9999) : 360 * u01(rng) - 180;
    const double alt = std::pow(10.0, 7.6 * u01(rng));  // 1 m .. 40,000 km
    const GlobeCamera c = makeGlobeCamera({lat, lon, alt, 360 * u01(rng), 180 * u01(rng) - 90, 0}, 60, 64, 48);
    const glm::dvec3 d = c.ray(64 * u01(rng), 48 * u01(rng));
    const glm::dvec3 os{c.posEcef.x / kA, c.posEcef.y / kA, c.posEcef.z / kB}, ds{d.x / kA, d.y / kA, d.z / kB};
    const double A = glm::dot(ds, ds), B = 2 * glm::dot(os, ds), C = glm::dot(os, os) - 1;
    const double disc = B * B - 4 * A * C;
    if (std::abs(disc) < 1e-9 * B * B) continue;  // tangent to the last bits: either answer is right
    const CastHit h = castGlobeRay(zeroGlobe(), c, d, o);
    const double q = -0.5 * (B + std::copysign(std::sqrt(std::max(disc, 0.0)), B));
    const double t1 = std::min(q / A, C / q), t2 = std::max(q / A, C / q);
    const double t = t1 >= 0 ? t1 : t2;
    if (disc < 0 || t < 0) {
      EXPECT_FALSE(h.hit) << "camera " << k;
      ++misses;
      continue;
    }
    ASSERT_TRUE(h.hit) << "camera " << k << " at " << lat << ", " << lon << ", " << alt << " m; the quadric at " << t;
    EXPECT_NEAR(h.t, t, 1e-6 + 1e-12 * t) << "camera " << k;
    worst = std::max(worst, std::abs(h.t - t));
    ++hits;
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 30);
  std::printf("zero globe vs the quadric: %d hits, %d misses, worst |t - t_quadric| %.2e m\n", hits, misses, worst);
}

/// First image row (fine rows) whose centre ray hits, looking level: above it the sky.
TEST(GlobeReference, HorizonDepressionSynthetic) {
  const int kReportRows = 48, kFineRows = 4800;
  const auto o = opts(LodRule::Paper, kNoCap);
  for (double h : {100.0, 1e4, 4e5}) {
    double worst = 0;
    for (double lat : {0.0, 45.0, -70.0})
      for (double heading : {0.0, 90.0}) {
        const double R = eulerRadius(lat, heading), dip = std::acos(R / (R + h));
        const double fovDeg = 4 * dip / kDeg;
        const GlobeCamera c = makeGlobeCamera({lat, 10.3, h, heading, 0, 0}, fovDeg, 65, kFineRows);
        const int lastSky =
            lastTrue(0, kFineRows - 1, [&](int py) { return !castGlobePixel(zeroGlobe(), c, 32, py, o).hit; });
        const double measured = lastSky + 1;  // between the last sky centre and the first ground centre
        const double expected = kFineRows / 2.0 * (1 + std::tan(dip) / c.tanHalfFovY());
        const double errReport = std::abs(measured - expected) * kReportRows / kFineRows;
        EXPECT_LT(errReport, 0.05) << "h " << h << " lat " << lat << " heading " << heading;
        worst = std::max(worst, errReport);
      }
    std::printf("horizon at %g m: worst row error %.4f px of a %d-row image\n", h, worst, kReportRows);
  }
}

TEST(GlobeReference, DiscFromTwentyThousandKmSynthetic) {
  const int n = 1001, mid = 500;  // pixel centre 500.5 = the image centre
  const auto o = opts(LodRule::Paper, kNoCap);
  struct Case {
    double latDeg, halfXRad, halfYRad;
  };
  const double h = 2e7, rEq = kA + h, rPole = kB + h;
  // From the equator: the equator's circle across (sin = a / r), the meridian ellipse up and down
  // (the tangent from (r, 0) to x^2/a^2 + z^2/b^2 = 1: tan = b / sqrt(r^2 - a^2)). From the pole
  // the silhouette is a circle, tan = a / sqrt(r^2 - b^2).
  const Case cases[] = {
      {0, std::asin(kA / rEq), std::atan(kB / std::sqrt(rEq * rEq - kA * kA))},
      {90, std::atan(kA / std::sqrt(rPole * rPole - kB * kB)), std::atan(kA / std::sqrt(rPole * rPole - kB * kB))}};
  for (const Case& k : cases) {
    const GlobeCamera c = makeGlobeCamera({k.latDeg, 0, h, 0, -90, 0}, 32, n, n);
    auto hit = [&](int px, int py) { return castGlobePixel(zeroGlobe(), c, px, py, o).hit; };
    const double sx = n / 2.0 * std::tan(k.halfXRad) / c.tanHalfFovY(),
                 sy = n / 2.0 * std::tan(k.halfYRad) / c.tanHalfFovY();
    const double right = lastTrue(mid, n, [&](int px) { return hit(px, mid); }) + 1;
    const double left = lastTrue(-1, mid, [&](int px) { return px < 0 || !hit(px, mid); }) + 1;
    const double bottom = lastTrue(mid, n, [&](int py) { return hit(mid, py); }) + 1;
    const double top = lastTrue(-1, mid, [&](int py) { return py < 0 || !hit(mid, py); }) + 1;
    const double errs[] = {right - (n / 2.0 + sx), left - (n / 2.0 - sx), bottom - (n / 2.0 + sy),
                           top - (n / 2.0 - sy)};
    for (double e : errs) EXPECT_LT(std::abs(e), 1.0) << "lat " << k.latDeg;
    std::printf(
        "disc from lat %g: edge errors r %.3f l %.3f b %.3f t %.3f px of %d; north-south minus east-west "
        "half-extent %.2f px (a sphere's 0)\n",
        k.latDeg, errs[0], errs[1], errs[2], errs[3], n, sy - sx);
  }
}

/// Brute force, written apart from the caster: march the ray; a point is in the terrain when its
/// geodetic height is within [H_min, H(its level-0 cell)] * scale. Steps of stepM inside the
/// store's shell; above it a step of the height above H_max (h changes by at most 1 m per metre
/// of ray). The first sample inside, then bisection against the last one outside. +inf for none
/// up to tMaxM. A sliver of a box thinner than stepM along the ray can be stepped over.
double bruteForceT(const HeightPyramid& pyr, glm::dvec3 o, glm::dvec3 d, double scale, double tMaxM, double stepM) {
  const auto& m = pyr.manifest();
  const auto& gt = m.transform;
  const double top = m.hMaxM * scale;
  auto inside = [&](double t, double& above) {
    const tc::geo::Geodetic g = tc::geo::geodeticFromEcef(o + t * d);
    above = g.heightM - top;
    const int64_t col = (int64_t(std::floor((g.lonDeg - gt.x0) / gt.dx)) % m.width + m.width) % m.width;
    const int64_t row = std::clamp<int64_t>(int64_t(std::floor((g.latDeg - gt.y0) / gt.dy)), 0, m.height - 1);
    const float h = pyr.at(0, col, row);
    return !std::isnan(h) && g.heightM >= m.hMinM * scale && g.heightM <= double(h) * scale;
  };
  double above = 0, ignored = 0;
  if (inside(0, above)) return 0;
  for (double t = 0; t < tMaxM;) {
    const double next = t + std::max(stepM, above);
    if (!inside(next, above)) {
      t = next;
      continue;
    }
    double lo = t, hi = next;
    while (hi - lo > 1e-5) (inside(0.5 * (lo + hi), ignored) ? hi : lo) = 0.5 * (lo + hi);
    return hi;
  }
  return kInf;
}

/// SYNTHETIC: a global 5-degree grid of random heights (a few nodata cells) exaggerated 50x, so
/// that walls, wedge edges, the poles' cells and the antimeridian are all met; rays from random
/// cameras, Exact LOD, against the brute-force march.
TEST(GlobeReference, ExactAgreesWithBruteForceSynthetic) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u01(0, 1);
  const auto pyr = syntheticGeographicStore(72, 36, {-180, 5, 90, -5}, 16, [&](int64_t c, int64_t r) {
    return (c * 7 + r * 3) % 23 == 0 ? kNaN : float(3000 * u01(rng));
  });
  auto o = opts(LodRule::Exact, kNoCap, 50);
  int hits = 0, checked = 0;
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    // Every fifth camera over a pole, every fifth looking across the antimeridian, every fifth
    // low (inside the exaggerated shell) and looking near the horizon.
    const double lat = k % 5 == 0 ? (k % 10 == 0 ? 89.99 : -89.99) : 180 * u01(rng) - 90;
    const double lon = k % 5 == 1 ? 179.5 : 360 * u01(rng) - 180;
    const bool low = k % 5 == 2;
    const double alt = low ? 1.6e5 + 1e4 * u01(rng) : 2e5 + 3e6 * u01(rng);
    const double pitch = low ? -2 - 5 * u01(rng) : -5 - 80 * u01(rng);
    const GlobeCamera c = makeGlobeCamera({lat, lon, alt, 360 * u01(rng), pitch, 0}, 60, 64, 48);
    const int px = int(64 * u01(rng)), py = int(48 * u01(rng));
    const glm::dvec3 d = c.ray(px + 0.5, py + 0.5);
    const CastHit h = castGlobeRay(*pyr, c, d, o);
    const double tb = bruteForceT(*pyr, c.posEcef, d, 50, 3e7, 20);
    ++checked;
    if (std::isinf(tb)) {
      EXPECT_FALSE(h.hit) << "camera " << k << ": brute force misses, the caster hits at " << h.t;
      continue;
    }
    ASSERT_TRUE(h.hit) << "camera " << k << ": brute force hits at " << tb;
    EXPECT_NEAR(h.t, tb, 1e-3) << "camera " << k << " lat " << lat << " lon " << lon << " alt " << alt << " hit col "
                               << h.col << " row " << h.row << " h " << h.heightM << " level " << h.level << " at "
                               << tc::geo::geodeticFromEcef(c.posEcef + h.t * d).latDeg << ","
                               << tc::geo::geodeticFromEcef(c.posEcef + h.t * d).lonDeg << ","
                               << tc::geo::geodeticFromEcef(c.posEcef + h.t * d).heightM << " cell max "
                               << pyr->at(0, int64_t(h.col), int64_t(h.row)) << " hmin " << pyr->manifest().hMinM;
    worst = std::max(worst, std::abs(h.t - tb));
    ++hits;
  }
  EXPECT_GT(hits, 80);
  std::printf("brute force: %d rays, %d hits, worst |t - t_brute| %.2e m\n", checked, hits, worst);
}

/// A 1 x 1 degree box at 78.5 N 16 E seen straight down from 2,000 km: its extents in pixels
/// along the image's centre row and column, found where the hits' longitude (latitude) passes
/// the box's edges. lonLatAt(px, py) is the hit's (lon, lat).
template <class At>
glm::dvec2 boxExtentPx(int n, At lonLatAt) {
  const int mid = n / 2;
  auto colWhere = [&](double lon) { return lastTrue(0, n - 1, [&](int px) { return lonLatAt(px, mid).x < lon; }) + 1; };
  auto rowWhere = [&](double lat) { return lastTrue(0, n - 1, [&](int py) { return lonLatAt(mid, py).y > lat; }) + 1; };
  return {colWhere(16.5) - colWhere(15.5), rowWhere(78) - rowWhere(79)};
}

TEST(GlobeReference, SvalbardAspectOnEtopo5) {
  const HeightPyramid& pyr = etopo5();
  const tc::geo::Georef g = pyr.manifest().georef();
  const int n = 4001;
  const CameraPose pose{78.5, 16, 2e6, 0, -90, 0};
  const auto o = opts(LodRule::Exact, kNoCap);
  auto lonLatOf = [&](const CastHit& h) {
    EXPECT_TRUE(h.hit);
    const tc::geo::LatLon ll = g.gridToGeo({h.col, h.row});
    return glm::dvec2(ll.lonDeg, ll.latDeg);
  };
  const GlobeCamera c = makeGlobeCamera(pose, 5, n, n);
  const glm::dvec2 globe = boxExtentPx(n, [&](int px, int py) { return lonLatOf(castGlobePixel(pyr, c, px, py, o)); });
  const tc::reference::Pinhole flat = tc::reference::Pinhole::fromPose(g, pose, 5, n, n);
  const glm::dvec2 plate = boxExtentPx(n, [&](int px, int py) { return lonLatOf(castPixel(pyr, flat, px, py, o)); });
  double ew = 0, ns = 0;
  GeographicLib::Geodesic::WGS84().Inverse(78.5, 15.5, 78.5, 16.5, ew);
  GeographicLib::Geodesic::WGS84().Inverse(78, 16, 79, 16, ns);
  const double truth = ew / ns, onGlobe = globe.x / globe.y, onFlat = plate.x / plate.y;
  EXPECT_NEAR(onGlobe / truth, 1, 0.01);
  EXPECT_GT(onFlat / truth, 3);  // the plate-carree frame: a degree of longitude as wide as at the equator
  std::printf(
      "Svalbard 1x1 deg box: globe %.0f x %.0f px, E-W/N-S %.4f, geodesics %.4f (ratio %.4f); flat frame %.4f "
      "(%.2fx)\n",
      globe.x, globe.y, onGlobe, truth, onGlobe / truth, onFlat, onFlat / truth);
}

/// SYNTHETIC: 0 m with one 3,000 m cell, 0.01 degree cells along the equator. A camera 2 m up,
/// aimed at the top of the peak from D along the equator, sees it iff the straight line clears
/// the bulge: D < sqrt(2 R 3000) + sqrt(2 R 2), R = N(0) = a looking east.
TEST(GlobeReference, PeakVisibilityOverTheBulgeSynthetic) {
  const int64_t peakCol = 250, peakRow = 50;
  const auto pyr = syntheticGeographicStore(300, 100, {0, 0.01, 0.5, -0.01}, 32, [&](int64_t c, int64_t r) {
    return c == peakCol && r == peakRow ? 3000.f : 0.f;
  });
  const double latDeg = -0.005, peakLonDeg = 2.505, R = eulerRadius(latDeg, 90);
  const double limit = std::sqrt(2 * R * 3000) + std::sqrt(2 * R * 2);
  const double cellM = 0.01 * kDeg * kA, margin = cellM;  // the target is the cell's centre; half a cell either way
  const auto o = opts(LodRule::Exact, kNoCap);
  auto sees = [&](double d) {
    const GlobeCamera c = makeGlobeCamera({latDeg, peakLonDeg - d / R / kDeg, 2, 90, 0, 0}, 10, 64, 48);
    const glm::dvec3 target = tc::geo::ecefFromGeodetic(latDeg, peakLonDeg, 3000);
    const CastHit h = castGlobeRay(*pyr, c, glm::normalize(target - c.posEcef), o);
    return h.hit && h.col >= double(peakCol) - 1e-9 && h.col <= double(peakCol + 1) + 1e-9 &&
           h.row >= double(peakRow) - 1e-9 && h.row <= double(peakRow + 1) + 1e-9 && h.heightM > 0;
  };
  EXPECT_TRUE(sees(limit - margin));
  EXPECT_FALSE(sees(limit + margin));
  double lo = limit - 5000, hi = limit + 5000;
  ASSERT_TRUE(sees(lo));
  ASSERT_FALSE(sees(hi));
  while (hi - lo > 1) (sees(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  std::printf("peak: visible to %.0f m, the formula says %.0f m (%+.0f m; margin %.0f m)\n", lo, limit, lo - limit,
              margin);
}

TEST(GlobeReference, OneMetreAboveGroundAtPolesAndAntimeridianOnEtopo5) {
  const HeightPyramid& pyr = etopo5();
  const tc::geo::Georef g = pyr.manifest().georef();
  const auto o = opts(LodRule::Paper);
  int hits = 0, misses = 0;
  for (double lat : {89.9, -89.9})
    for (double lon : {179.99, -179.99})
      for (double heading : {0.0, 135.0}) {
        const glm::dvec2 cr = g.geoToGrid({lat, lon});
        const double ground = pyr.at(0, int64_t(cr.x), int64_t(cr.y));
        ASSERT_TRUE(std::isfinite(ground));
        const GlobeCamera c = makeGlobeCamera({lat, lon, ground + 1, heading, -10, 0}, 60, 16, 12);
        for (int py = 0; py < c.height; ++py)
          for (int px = 0; px < c.width; ++px) {
            const CastHit h = castGlobePixel(pyr, c, px, py, o);
            EXPECT_GE(h.steps, 0);
            if (!h.hit) {
              ++misses;
              continue;
            }
            ++hits;
            EXPECT_TRUE(std::isfinite(h.t) && h.t >= 0 && std::isfinite(h.col) && std::isfinite(h.row) &&
                        std::isfinite(h.heightM))
                << lat << " " << lon << " pixel " << px << "," << py;
            EXPECT_GE(h.level, 0);
          }
      }
  EXPECT_GT(hits, 0);
  std::printf("1 m above ground at +-89.9, +-179.99: %d hits, %d misses\n", hits, misses);
}

/// l_opt on the globe equals the flat reference's where the flat frame is right: at the equator,
/// looking straight down at the nadir cell (there the plate-carree frame's cell is the true one
/// to 0.2 %), at altitudes from 50 km to 30,000 km; and it coarsens with distance.
TEST(GlobeReference, LodMatchesTheFlatFrameAtTheEquatorOnEtopo5) {
  const HeightPyramid& pyr = etopo5();
  const auto& m = pyr.manifest();
  const tc::geo::Georef g = m.georef();
  int previous = -1;
  for (double alt : {5e4, 3e5, 2e6, 8e6, 3e7}) {
    const CameraPose pose{0.01, 10.01, alt, 0, -90, 0};
    const GlobeCamera c = makeGlobeCamera(pose, 30, 64, 48);
    const tc::reference::Pinhole flat = tc::reference::Pinhole::fromPose(g, pose, 30, 64, 48);
    for (LodRule rule : {LodRule::Paper, LodRule::Pixel}) {
      const auto o = opts(rule);
      const glm::dvec2 grid = g.geoToGrid({0.01, 10.01});
      const int lFlat = lodOptimal(flat, {grid.x, grid.y, 0}, m, o);
      const int lGlobe = tc::reference::lodOptimalGlobe(c, {0.01, 10.01, 0}, m, o);
      EXPECT_EQ(lGlobe, lFlat) << "altitude " << alt;
      std::printf("l_opt at %g km, %s: globe %d, flat %d\n", alt / 1000, rule == LodRule::Paper ? "Paper" : "Pixel",
                  lGlobe, lFlat);
      if (rule == LodRule::Pixel) {
        EXPECT_GE(lGlobe, previous);
        previous = lGlobe;
        const CastHit h = castGlobePixel(pyr, c, 32, 24, o);
        ASSERT_TRUE(h.hit);
        EXPECT_EQ(h.level, lGlobe) << "altitude " << alt;
      }
    }
  }
  EXPECT_GT(previous, 0);
}

/// What the exact method costs: a 64 x 48 image of ETOPO5 from 1,000 km over the Alps, each LOD
/// rule, beside the flat reference on the same pose (printed; the time is not asserted).
TEST(GlobeReference, Etopo5ImageCost) {
  const HeightPyramid& pyr = etopo5();
  const CameraPose pose{46.5, 9, 1e6, 0, -60, 0};
  const GlobeCamera c = makeGlobeCamera(pose, 45, 64, 48);
  const tc::reference::Pinhole flat = tc::reference::Pinhole::fromPose(pyr.manifest().georef(), pose, 45, 64, 48);
  for (LodRule rule : {LodRule::Paper, LodRule::Exact}) {
    const auto o = opts(rule);
    int hits = 0;
    long steps = 0;
    auto t0 = std::chrono::steady_clock::now();
    for (int py = 0; py < 48; ++py)
      for (int px = 0; px < 64; ++px) {
        const CastHit h = castGlobePixel(pyr, c, px, py, o);
        hits += h.hit;
        steps += h.steps;
        EXPECT_TRUE(!h.hit || (std::isfinite(h.t) && h.heightM > -11000 && h.heightM < 9000));
      }
    const double globeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    for (int py = 0; py < 48; ++py)
      for (int px = 0; px < 64; ++px) castPixel(pyr, flat, px, py, o);
    const double flatMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_GT(hits, 64 * 48 / 2);
    std::printf("ETOPO5 64x48 from 1,000 km, %s: %d hits, %.1f steps/ray, globe %.1f ms (%.1f us/ray), flat %.1f ms\n",
                rule == LodRule::Paper ? "Paper" : "Exact", hits, double(steps) / (64 * 48), globeMs,
                globeMs * 1000 / (64 * 48), flatMs);
  }
}

}  // namespace

/// SYNTHETIC: a tilted plane on a geographic grid (0.001-degree cells at 45 N, heights rising 10 m
/// a column and 5 m a row), seen obliquely from 600 m. Its cell-centre samples' bilinear
/// interpolant is the plane itself, so a linearly refined hit lies on it: within 5 cm, where the
/// box hit (the cell's top, up to half a cell's rise above the plane) is metres off. The same
/// with auto: linear where a cell covers more than a pixel, which every cell here does.
TEST(GlobeReference, LinearRefinementLandsOnATiltedPlaneSynthetic) {
  const int64_t n = 64;
  const auto pyr = syntheticGeographicStore(n, n, {10, 0.001, 45.064, -0.001}, 16, [](int64_t c, int64_t r) {
    return float(1000 + 10 * c + 5 * r);
  });
  auto plane = [](double col, double row) { return 1000 + 10 * (col - 0.5) + 5 * (row - 0.5); };
  const GlobeCamera cam = makeGlobeCamera({45.02, 10.005, 1900, 60, -35, 0}, 50, 64, 48);
  for (const tc::reference::Refine refine :
       {tc::reference::Refine::None, tc::reference::Refine::Linear, tc::reference::Refine::Auto}) {
    auto o = opts(LodRule::Exact, kNoCap);
    o.refine = refine;
    std::vector<double> err;
    int onPlane = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const CastHit h = castGlobePixel(*pyr, cam, x, y, o);
        if (!h.hit || h.col < 1 || h.row < 1 || h.col > double(n - 1) || h.row > double(n - 1)) continue;
        err.push_back(std::abs(h.heightM - plane(h.col, h.row)));
        onPlane += err.back() <= 0.05;
      }
    ASSERT_GT(err.size(), 1000u) << "the view must see the plane's inside";
    std::sort(err.begin(), err.end());
    const double median = err[err.size() / 2], frac = double(onPlane) / double(err.size());
    std::printf("refine %-7s %zu hits: median |h - plane| %.4f m, %.2f %% within 5 cm\n", toString(refine), err.size(),
                median, 100 * frac);
    if (refine == tc::reference::Refine::None) {
      EXPECT_GT(median, 1.0) << "box hits are the cells' tops";
    } else {
      EXPECT_GE(frac, refine == tc::reference::Refine::Linear ? 0.99 : 0.95);
      EXPECT_LT(median, 0.005);
    }
  }
  auto o = opts(LodRule::Exact, kNoCap);
  o.refine = tc::reference::Refine::Bicubic;
  EXPECT_THROW(castGlobePixel(*pyr, cam, 4, 4, o), std::invalid_argument);
}
