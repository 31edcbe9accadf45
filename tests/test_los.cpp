// Line of sight (issue 16) against an independent brute force and against geometry: the real
// SRTM3 tile read by GDAL (bilinear between its pixel centres, EGM96 added through PROJ as the
// store's heights are above the geoid), the line sampled every 1/256 of a cell in ECEF through
// GeographicLib; and the horizon over the Kattegat at the distance sqrt(2 N h + h^2).
#include <gtest/gtest.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <gdal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "app/measure/LineOfSight.h"
#include "app/measure/Profile.h"
#include "clipmap/Store.h"
#include "geo/Proj.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

/// The SRTM3 tile as GDAL reads it, sampled bilinearly between pixel centres, plus EGM96.
struct GdalGround {
  std::vector<float> h;
  int w = 0, hgt = 0;
  double gt[6] = {};
  GdalGround() {
    GDALAllRegister();
    GDALDatasetH ds = GDALOpen((test::dataDir() + "/N57E011.hgt").c_str(), GA_ReadOnly);
    EXPECT_NE(ds, nullptr);
    if (!ds) return;
    w = GDALGetRasterXSize(ds);
    hgt = GDALGetRasterYSize(ds);
    GDALGetGeoTransform(ds, gt);
    h.resize(size_t(w) * size_t(hgt));
    EXPECT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, w, hgt, h.data(), w, hgt, GDT_Float32, 0, 0),
              CE_None);
    GDALClose(ds);
  }
  double raw(double lat, double lon) const {
    const double x = (lon - gt[0]) / gt[1] - 0.5, y = (lat - gt[3]) / gt[5] - 0.5;
    const int i = int(std::floor(x)), j = int(std::floor(y));
    const double fx = x - i, fy = y - j;
    auto at = [&](int c, int r) {
      return double(h[size_t(std::clamp(r, 0, hgt - 1)) * size_t(w) + size_t(std::clamp(c, 0, w - 1))]);
    };
    return (at(i, j) * (1 - fx) + at(i + 1, j) * fx) * (1 - fy) +
           (at(i, j + 1) * (1 - fx) + at(i + 1, j + 1) * fx) * fy;
  }
  double ellipsoidal(double lat, double lon) const { return raw(lat, lon) + geo::proj::egm96UndulationM(lat, lon); }
};

struct Brute {
  bool visible = true;
  double blockAlong = 0, closest = 1e30;  ///< the first crossing; the smallest |clearance| seen
};

/// Every 1/256 of the smaller cell side along the straight ECEF line (a crest between two samples
/// is missed by at most a few centimetres), its last millimetre excluded.
Brute bruteForce(const GdalGround& g, const measure::SightEnd& a, const measure::SightEnd& b, double cellM) {
  const GeographicLib::Geocentric& ec = GeographicLib::Geocentric::WGS84();
  double ax, ay, az, bx, by, bz;
  ec.Forward(a.ll.latDeg, a.ll.lonDeg, a.heightM, ax, ay, az);
  ec.Forward(b.ll.latDeg, b.ll.lonDeg, b.heightM, bx, by, bz);
  const double len = std::hypot(bx - ax, by - ay, bz - az);
  const int n = int(std::ceil(len / (cellM / 256)));
  Brute r;
  for (int k = 1; k <= n; ++k) {
    const double s = std::min(double(k) / n, 1 - 1e-3 / len);
    double lat, lon, hh;
    ec.Reverse(ax + s * (bx - ax), ay + s * (by - ay), az + s * (bz - az), lat, lon, hh);
    const double c = hh - g.ellipsoidal(lat, lon);
    r.closest = std::min(r.closest, std::abs(c));
    if (c < 0) {
      r.visible = false;
      r.blockAlong = s * len;
      return r;
    }
  }
  return r;
}

}  // namespace

// 60 random sight lines over Gothenburg's hills (0.3-8 km, observers 2-40 m above the ground):
// visible or blocked as the brute force says, the blocking point within 2 m of its first
// sample under the ground (the brute force steps 0.2-0.4 m).
TEST(LineOfSight, AgreesWithABruteForceOverRealTerrain) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  const GdalGround gdal;
  ASSERT_FALSE(gdal.h.empty());
  std::mt19937 rng(16);
  std::uniform_real_distribution<double> lat(57.60, 57.80), lon(11.70, 11.99), dist(300, 8000), az(0, 2 * M_PI),
      oh(2, 40);
  int visible = 0, blocked = 0, agree = 0, n = 0;
  for (int k = 0; n < 60; ++k) {
    measure::SightEnd a{{lat(rng), lon(rng)}, 0}, b;
    const double d = dist(rng), t = az(rng);
    b.ll = {a.ll.latDeg + d * std::cos(t) / 111200.0,
            a.ll.lonDeg + d * std::sin(t) / (111200.0 * std::cos(a.ll.latDeg * M_PI / 180))};
    if (b.ll.lonDeg > 11.99) continue;  // the tile ends at 12.0004
    a.heightM = gdal.ellipsoidal(a.ll.latDeg, a.ll.lonDeg) + oh(rng);
    b.heightM = gdal.ellipsoidal(b.ll.latDeg, b.ll.lonDeg);  // a target on the ground
    // The product's ground is the store's level 0, read by our own code: the same heights.
    ASSERT_NEAR(ground.heightAt(a.ll), gdal.ellipsoidal(a.ll.latDeg, a.ll.lonDeg), 1e-3);
    const measure::SightResult r = measure::lineOfSight(ground, a, b);
    const Brute f = bruteForce(gdal, a, b, std::min(ground.cellMetresAt(a.ll), ground.cellMetresAt(b.ll)));
    ++n;
    (r.visible ? visible : blocked) += 1;
    if (r.visible == f.visible) {
      ++agree;
      if (!r.visible) {
        EXPECT_NEAR(r.blockAlongM, f.blockAlong, 2.0) << k;
      }
    } else {
      // Only where the line grazes the ground within a few centimetres may a sampling differ.
      EXPECT_LT(f.closest, 0.05) << k << ": los says " << (r.visible ? "visible" : "blocked");
    }
  }
  std::printf("%d lines: %d visible, %d blocked, %d agree with the brute force\n", n, visible, blocked, agree);
  EXPECT_GE(agree, n - 1);
  EXPECT_GE(visible, 5);
  EXPECT_GE(blocked, 5);
}

// Over the open Kattegat (SRTM3's sea is 0 m: checked along the line), an observer h = 20 m up
// sees a target on the sea out to the geometric horizon sqrt(2 N h + h^2), N the prime vertical
// radius (the line runs east-west), and not beyond: 10 % either side.
/// The sea horizon seen from h metres up at latitude lat (sqrt(2 N h + h^2), N the prime
/// vertical radius) and the metres in a degree of longitude there.
struct Horizon {
  double distanceM = 0, metresPerDegLon = 0;
  Horizon(double lat, double h) {
    const double a = 6378137.0, e2 = 0.00669437999014, sl = std::sin(lat * M_PI / 180);
    const double N = a / std::sqrt(1 - e2 * sl * sl);
    distanceM = std::sqrt(2 * N * h + h * h);
    metresPerDegLon = M_PI / 180 * N * std::cos(lat * M_PI / 180);
  }
};

TEST(LineOfSight, TheHorizonIsWhereTheEarthCurvesAway) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  const GdalGround gdal;
  const double lat = 57.2, lon0 = 11.05, h = 20;
  for (double lon = lon0; lon <= 11.40; lon += 0.002) ASSERT_EQ(gdal.raw(lat, lon), 0.0) << lon;
  const Horizon hz(lat, h);
  const double horizon = hz.distanceM, metresPerDegLon = hz.metresPerDegLon;
  const measure::SightEnd obs{{lat, lon0}, ground.heightAt({lat, lon0}) + h};
  for (double f : {0.9, 1.1}) {
    const geo::LatLon t{lat, lon0 + f * horizon / metresPerDegLon};
    const measure::SightResult r = measure::lineOfSight(ground, obs, {t, ground.heightAt(t)});
    EXPECT_EQ(r.visible, f < 1) << f << " of the horizon, " << horizon << " m";
    if (f < 1) {
      EXPECT_LT(r.minClearanceM, h);  // the line sinks towards the sea, not a flat earth's
    } else {
      EXPECT_NEAR(r.blockAlongM, horizon, 0.12 * horizon);
    }
  }
  // Higher up, the horizon moves out: 30 m up it is 19.6 km away, beyond the target at 1.1 x 16 km.
  const geo::LatLon far{lat, lon0 + 1.1 * horizon / metresPerDegLon};
  const measure::SightResult high =
      measure::lineOfSight(ground, {obs.ll, obs.heightM + 10}, {far, ground.heightAt(far)});
  EXPECT_TRUE(high.visible);
}

// Lines that graze a crest: the observer raised until the brute force first sees the target
// (bisection to 1 cm), then 10 cm under and over that height. A coarser sampling than the
// product's misses such crests (with one sample a cell: visible under the threshold).
TEST(LineOfSight, GrazingLinesAreDecidedAtTheCrest) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  const GdalGround gdal;
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> lat(57.60, 57.80), lon(11.70, 11.90), dist(1000, 5000), az(0, 2 * M_PI);
  int cases = 0;
  for (int k = 0; cases < 12 && k < 200; ++k) {
    measure::SightEnd a{{lat(rng), lon(rng)}, 0}, b;
    const double d = dist(rng), t = az(rng);
    b.ll = {a.ll.latDeg + d * std::cos(t) / 111200.0,
            a.ll.lonDeg + d * std::sin(t) / (111200.0 * std::cos(a.ll.latDeg * M_PI / 180))};
    if (b.ll.lonDeg > 11.99) continue;
    const double ga = gdal.ellipsoidal(a.ll.latDeg, a.ll.lonDeg), cell = ground.cellMetresAt(a.ll);
    b.heightM = gdal.ellipsoidal(b.ll.latDeg, b.ll.lonDeg) + 2;
    a.heightM = ga + 2;
    if (bruteForce(gdal, a, b, cell).visible) continue;  // wanted: blocked from 2 m up
    double lo = ga + 2, hi = ga + 200;
    a.heightM = hi;
    if (!bruteForce(gdal, a, b, cell).visible) continue;
    while (hi - lo > 0.01) {
      a.heightM = 0.5 * (lo + hi);
      (bruteForce(gdal, a, b, cell).visible ? hi : lo) = a.heightM;
    }
    ++cases;
    a.heightM = hi + 0.10;
    EXPECT_TRUE(measure::lineOfSight(ground, a, b).visible) << k << ": 10 cm over the crest";
    a.heightM = lo - 0.10;
    EXPECT_FALSE(measure::lineOfSight(ground, a, b).visible) << k << ": 10 cm under the crest";
  }
  EXPECT_EQ(cases, 12);
}

// Refraction: with the standard k = 1/7 the sight line bends with the earth and the horizon moves
// out to sqrt(2h / (1/N - k/R)), 8 % beyond the geometric one: a target on the sea at 1.05
// geometric horizons is hidden without refraction and seen with it; at 1.11 hidden with it too.
TEST(LineOfSight, RefractionMovesTheHorizonOut) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  const double lat = 57.2, lon0 = 11.05, h = 20;
  const Horizon hz(lat, h);
  const double horizon = hz.distanceM, metresPerDegLon = hz.metresPerDegLon;
  const measure::SightEnd obs{{lat, lon0}, ground.heightAt({lat, lon0}) + h};
  auto target = [&](double f) {
    const geo::LatLon t{lat, lon0 + f * horizon / metresPerDegLon};
    return measure::SightEnd{t, ground.heightAt(t)};
  };
  EXPECT_FALSE(measure::lineOfSight(ground, obs, target(1.05), 0).visible);
  EXPECT_TRUE(measure::lineOfSight(ground, obs, target(1.05), measure::kStandardRefraction).visible);
  EXPECT_FALSE(measure::lineOfSight(ground, obs, target(1.11), measure::kStandardRefraction).visible);
}

// The elevation profile: every point's height is GDAL's raster bilinear between pixel centres at
// that point (no EGM96: the store's own heights), the ends on pixel centres exactly the pixels'
// values; points equally spaced along the geodesic, whose length is GeographicLib's.
TEST(Profile, HeightsAreTheLevel0HeightsGdalReads) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  const GdalGround gdal;
  // Pixel centres (col 900, row 300) and (col 700, row 500) of the tile.
  auto centre = [&](int c, int r) {
    return geo::LatLon{gdal.gt[3] + (r + 0.5) * gdal.gt[5], gdal.gt[0] + (c + 0.5) * gdal.gt[1]};
  };
  const geo::LatLon a = centre(900, 300), b = centre(700, 500);
  const std::vector<measure::ProfilePoint> p = measure::profile(ground, a, b, 301);
  ASSERT_EQ(p.size(), 301u);
  EXPECT_NEAR(p.front().heightM, double(gdal.h[size_t(300) * size_t(gdal.w) + 900]), 1e-6);
  EXPECT_NEAR(p.back().heightM, double(gdal.h[size_t(500) * size_t(gdal.w) + 700]), 1e-6);
  double s12 = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latDeg, a.lonDeg, b.latDeg, b.lonDeg, s12);
  EXPECT_NEAR(p.back().distanceM, s12, 1e-6);
  for (size_t k = 0; k < p.size(); ++k) {
    EXPECT_NEAR(p[k].distanceM, s12 * double(k) / 300.0, 1e-6);
    EXPECT_NEAR(p[k].heightM, gdal.raw(p[k].ll.latDeg, p[k].ll.lonDeg), 1e-3) << k;
  }
  const measure::ProfileStats s = measure::profileStats(p);
  EXPECT_EQ(s.nodata, 0);
  EXPECT_LE(s.minM, s.maxM);
  EXPECT_NEAR(s.ascentM - s.descentM, p.back().heightM - p.front().heightM, 1e-6);
}

// Along the ground: the 3D length of the polyline through the profile's samples, here computed
// independently in ECEF (GeographicLib's Geocentric) through GDAL's heights at the same places;
// longer than the geodesic over Gothenburg's hills, and within the height's scale of it over the
// flat sea (its surface 0 m: the two agree to the millimetre).
TEST(Profile, TheLengthAlongTheGroundIsThe3DLengthThroughTheHeights) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  const GdalGround gdal;
  const GeographicLib::Geocentric& ec = GeographicLib::Geocentric::WGS84();
  struct Case {
    geo::LatLon a, b;
    bool hilly;
  };
  for (const Case& c : {Case{{57.70, 11.97}, {57.60, 11.60}, true}, Case{{57.75, 11.97}, {57.68, 11.90}, true},
                        Case{{57.45, 11.35}, {57.40, 11.10}, false}}) {
    const int n = measure::samplesPerCell(ground, c.a, c.b);
    const std::vector<measure::ProfilePoint> p = measure::profile(ground, c.a, c.b, n);
    double ecef = 0, px = 0, py = 0, pz = 0;
    for (size_t k = 0; k < p.size(); ++k) {
      double x, y, z;
      ec.Forward(p[k].ll.latDeg, p[k].ll.lonDeg, gdal.raw(p[k].ll.latDeg, p[k].ll.lonDeg), x, y, z);
      if (k > 0) ecef += std::hypot(x - px, y - py, z - pz);
      px = x, py = y, pz = z;
    }
    const measure::ProfileStats s = measure::profileStats(p);
    EXPECT_NEAR(s.surfaceM, ecef, 1e-6 * s.lengthM + 1e-3) << c.a.latDeg << ", " << c.a.lonDeg;
    if (c.hilly) {
      EXPECT_GT(s.surfaceM, s.lengthM * 1.0005) << s.surfaceM << " against " << s.lengthM;
    } else {
      EXPECT_NEAR(s.surfaceM, s.lengthM, 1e-3);
    }
  }
}

// Level 0 a tile at a time (los, profile, the viewer's measuring tool) samples as the whole level
// in memory does, reading only the tiles a line crosses; the sea surface too.
TEST(Profile, TilesAsNeededSampleAsTheWholeLevel) {
  for (const char* name : {"srtm3.tcs", "etopo5.tcs"}) {
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name);
    for (const bool sea : {false, true}) {
      const measure::GroundModel whole(store, sea), tiles(store, sea, measure::GroundModel::Load::Tiles);
      const geo::LatLon a{57.70, 11.97}, b{57.10, 11.10};
      const std::vector<measure::ProfilePoint> pw = measure::profile(whole, a, b, 2000),
                                               pt = measure::profile(tiles, a, b, 2000);
      for (size_t k = 0; k < pw.size(); ++k) ASSERT_EQ(pw[k].heightM, pt[k].heightM) << name << " " << k;
      const clipmap::Manifest& m = store.manifest();
      const int64_t all = ((m.width + m.tileW - 1) / m.tileW) * ((m.height + m.tileH - 1) / m.tileH);
      EXPECT_GE(tiles.tilesRead(), 1);
      if (all > 4) {
        EXPECT_LT(tiles.tilesRead(), all) << name;
      }
    }
  }
}

// A measured path: its legs' geodesics are GeographicLib's (length and azimuth), their lengths
// along the ground the profiles', and the sums theirs.
TEST(Profile, APathIsItsLegs) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store, false, measure::GroundModel::Load::Tiles);
  const std::vector<geo::LatLon> places = {{57.70, 11.97}, {57.65, 11.80}, {57.72, 11.70}};
  const measure::PathMeasure m = measure::measurePath(ground, places);
  ASSERT_EQ(m.legs.size(), 2u);
  double sum = 0, sumGround = 0;
  for (size_t i = 0; i < 2; ++i) {
    double s12 = 0, azi1 = 0, azi2 = 0;
    GeographicLib::Geodesic::WGS84().Inverse(places[i].latDeg, places[i].lonDeg, places[i + 1].latDeg,
                                             places[i + 1].lonDeg, s12, azi1, azi2);
    EXPECT_NEAR(m.legs[i].geodesicM, s12, 1e-6);
    EXPECT_NEAR(m.legs[i].azimuthDeg, azi1, 1e-9);
    const auto p =
        measure::profile(ground, places[i], places[i + 1], measure::samplesPerCell(ground, places[i], places[i + 1]));
    EXPECT_EQ(m.legs[i].surfaceM, measure::profileStats(p).surfaceM);
    EXPECT_EQ(m.legs[i].fromHeightM, ground.storeHeightAt(places[i]));
    EXPECT_LE(m.legs[i].line.size(), 65u);
    EXPECT_NEAR(m.legs[i].line.back().distanceM, s12, 1e-6);
    sum += s12;
    sumGround += m.legs[i].surfaceM;
  }
  EXPECT_NEAR(m.geodesicM, sum, 1e-6);
  EXPECT_NEAR(m.surfaceM, sumGround, 1e-6);
  EXPECT_TRUE(measure::measurePath(ground, {places[0]}).legs.empty());
}

// --sea-surface on a store with bathymetry: ETOPO5's Kattegat floor (7..24 m deep here) becomes
// the sea's surface (0 above the geoid), and over it the horizon is where the earth curves away,
// as over SRTM3's sea; without it the sight line runs on under the water to the floor.
TEST(LineOfSight, TheSeaSurfaceIsGroundWhereAsked) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/etopo5.tcs");
  const measure::GroundModel floor(store), sea(store, true);
  const double lat = 57.0, lon0 = 11.0, h = 20;
  for (double lon = lon0; lon <= 11.6; lon += 0.01) {
    ASSERT_LT(floor.storeHeightAt({lat, lon}), -5.0) << lon;
    EXPECT_EQ(sea.storeHeightAt({lat, lon}), 0.0) << lon;
    EXPECT_NEAR(sea.heightAt({lat, lon}), geo::proj::egm96UndulationM(lat, lon), 1e-3);  // ellipsoidal: the geoid
  }
  const Horizon hz(lat, h);
  const double horizon = hz.distanceM, metresPerDegLon = hz.metresPerDegLon;
  const measure::SightEnd obs{{lat, lon0}, sea.heightAt({lat, lon0}) + h};
  for (double f : {0.9, 1.1}) {
    const geo::LatLon t{lat, lon0 + f * horizon / metresPerDegLon};
    const measure::SightResult r = measure::lineOfSight(sea, obs, {t, sea.heightAt(t)});
    EXPECT_EQ(r.visible, f < 1) << f << " of the horizon, " << horizon << " m";
    // Without the sea surface the same line (ending on the sea surface) is not blocked at the
    // horizon: the floor is metres below where the sea would stop it.
    const measure::SightResult under = measure::lineOfSight(floor, obs, {t, sea.heightAt(t)});
    EXPECT_TRUE(under.visible) << f;
  }
}
