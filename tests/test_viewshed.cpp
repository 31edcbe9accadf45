// The viewshed (issue 16) against two outside answers on real terrain: cell by cell against
// lineOfSight (a different method: the line sampled every 1/16 of a cell, bisected and
// golden-section searched, not the closed-form patch minimum), and against GDAL's own
// gdal_viewshed (Wang et al. 2000's reference planes, an approximation) on the SRTM3 tile warped
// into UTM, where GDAL's planar distances are metres.
#include <gtest/gtest.h>

#include <gdal.h>
#include <gdal_alg.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <vector>

#include "app/measure/LineOfSight.h"
#include "app/measure/Viewshed.h"
#include "clipmap/PyramidBuilder.h"
#include "clipmap/Store.h"
#include "geo/Globe.h"
#include "layers/GdalSource.h"
#include "tests/GdalSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(Viewshed, EveryCellAgreesWithTheSampledLineOfSight) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const measure::GroundModel ground(store);
  measure::ViewshedSpec spec;
  spec.observer = {57.70, 11.97};  // Gothenburg's hills, 30 m up
  spec.observerHeightM = 30;
  spec.radiusM = 4000;
  const measure::Viewshed v = measure::viewshed(ground, spec);
  ASSERT_GT(v.visible, 200);
  ASSERT_GT(v.invisible, 200);
  const glm::dvec3 from = geo::ecefFromGeodetic(spec.observer.latDeg, spec.observer.lonDeg, v.observerHeightM);
  const measure::GeoidWindow geoid = measure::geoidWindow(ground, v.col0, v.row0, v.width, v.height);
  int64_t inRange = 0, differ = 0;
  for (int64_t r = v.row0; r < v.row0 + v.height; ++r)
    for (int64_t c = v.col0; c < v.col0 + v.width; ++c) {
      const uint8_t got = v.at(c, r);
      if (got == measure::Viewshed::kOutOfRange) continue;
      ++inRange;
      const geo::LatLon ll = ground.georef().gridToGeo(glm::dvec2(double(c) + 0.5, double(r) + 0.5));
      const measure::SightResult s = measure::lineOfSight(ground, {spec.observer, v.observerHeightM},
                                                          {ll, ground.heightAt(ll)}, measure::kStandardRefraction);
      if (s.visible == (got == measure::Viewshed::kVisible)) continue;
      ++differ;
      // A disagreement only where the line grazes the ground: the method that saw the target saw
      // it by less than 2 cm.
      const glm::dvec3 to = geo::ecefFromGeodetic(ll.latDeg, ll.lonDeg, ground.heightAt(ll));
      double clearance = s.visible ? s.minClearanceM : 0;
      if (!s.visible)
        clearance = measure::sightOverPatches(ground, from, to, measure::kStandardRefraction,
                                              ground.cellMetresAt(spec.observer), &geoid)
                        .minClearanceM;
      EXPECT_LT(std::abs(clearance), 0.02)
          << "cell " << c << ", " << r << ": lineOfSight " << (s.visible ? "visible" : "blocked");
    }
  std::printf("%lld cells within %.0f m, %lld visible; %lld differ from lineOfSight\n", (long long)inRange,
              spec.radiusM, (long long)v.visible, (long long)differ);
  EXPECT_EQ(inRange, v.visible + v.invisible);
  EXPECT_LE(double(differ), 0.002 * double(inRange));
}

TEST(Viewshed, AgreesWithGdalViewshedOnTheSameGrid) {
  test::TempDir tmp;
  const std::string utm = tmp / "srtm3_utm32.tif";
  ASSERT_TRUE(test::gdalwarp(test::dataDir() + "/N57E011.hgt", utm,
                             {"-q", "-t_srs", "EPSG:32632", "-tr", "90", "90", "-r", "bilinear"}));
  {
    const std::unique_ptr<layers::RasterSource> src = layers::openGdalSource(utm, {});
    clipmap::buildStore(*src, tmp / "utm.tcs");
  }
  const clipmap::Store store = clipmap::Store::open(tmp / "utm.tcs");
  const measure::GroundModel ground(store);
  GDALAllRegister();
  GDALDatasetH dem = GDALOpen(utm.c_str(), GA_ReadOnly);
  ASSERT_NE(dem, nullptr);
  double gt[6];
  GDALGetGeoTransform(dem, gt);
  // Observers 10 m up at cell centres (GDAL stands on its cell's centre) on the land east of the
  // Kattegat: north of Gothenburg, in its hills, south of it, and on the coast.
  const int observers[][2] = {{600, 150}, {620, 300}, {650, 550}, {450, 250}};
  int64_t cells = 0, agree = 0, near = 0;
  // By the sight line's direction: its angle (degrees, 0..22.5) from the nearest axis or diagonal
  // of the grid, where GDAL's reference planes interpolate nothing (the line meets the
  // neighbouring cell's centre): cells and disagreements per degree.
  int64_t byAngle[23][2] = {};
  double tGdal = 0, tOurs = 0;
  for (const auto& ob : observers) {
    const double ox = gt[0] + (ob[0] + 0.5) * gt[1], oy = gt[3] + (ob[1] + 0.5) * gt[5];
    measure::ViewshedSpec spec;
    spec.observer = ground.georef().gridToGeo(glm::dvec2(ob[0] + 0.5, ob[1] + 0.5));
    spec.observerHeightM = 10;
    spec.radiusM = 8000;
    auto t0 = std::chrono::steady_clock::now();
    const measure::Viewshed v = measure::viewshed(ground, spec);
    tOurs += secondsSince(t0);
    t0 = std::chrono::steady_clock::now();
    const std::string out = tmp / "gdal.tif";
    // gdal_viewshed's defaults but for the out-of-range value (1, to tell it apart): edge mode,
    // -cc 0.85714 (our refraction 1/7).
    GDALDatasetH g = GDALViewshedGenerate(GDALGetRasterBand(dem, 1), "GTiff", out.c_str(), nullptr, ox, oy,
                                          spec.observerHeightM, 0, 255, 0, 1, -1, 1 - measure::kStandardRefraction,
                                          GVM_Edge, spec.radiusM, nullptr, nullptr, GVOT_NORMAL, nullptr);
    tGdal += secondsSince(t0);
    ASSERT_NE(g, nullptr) << CPLGetLastErrorMsg();
    const int gw = GDALGetRasterXSize(g), gh = GDALGetRasterYSize(g);
    double ggt[6];
    GDALGetGeoTransform(g, ggt);
    // GDAL's raster covers its own window of the DEM: where our cells are in it.
    const int64_t gc0 = std::lround((ggt[0] - gt[0]) / gt[1]), gr0 = std::lround((ggt[3] - gt[3]) / gt[5]);
    std::vector<uint8_t> px(size_t(gw) * size_t(gh));
    ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(g, 1), GF_Read, 0, 0, gw, gh, px.data(), gw, gh, GDT_Byte, 0, 0), CE_None);
    GDALClose(g);
    const glm::dvec3 from = geo::ecefFromGeodetic(spec.observer.latDeg, spec.observer.lonDeg, v.observerHeightM);
    const measure::GeoidWindow geoid = measure::geoidWindow(ground, v.col0, v.row0, v.width, v.height);
    const double cellM = ground.cellMetresAt(spec.observer);
    int64_t n = 0, same = 0, close = 0, weVisible = 0, gdalOnly = 0, oursOnly = 0;
    for (int64_t r = v.row0; r < v.row0 + v.height; ++r)
      for (int64_t c = v.col0; c < v.col0 + v.width; ++c) {
        const uint8_t ours = v.at(c, r);
        const int64_t gc = c - gc0, gr = r - gr0;
        if (ours == measure::Viewshed::kOutOfRange || gc < 0 || gr < 0 || gc >= gw || gr >= gh) continue;
        const uint8_t theirs = px[size_t(gr * gw + gc)];
        if (theirs == 1) continue;  // beyond GDAL's planar radius
        ++n;
        const bool seen = ours == measure::Viewshed::kVisible;
        weVisible += seen;
        const double deg = std::atan2(double(r - ob[1]), double(c - ob[0])) * 180 / M_PI;
        int64_t* bin = byAngle[std::min(22, int(std::abs(std::remainder(deg, 45.0))))];
        ++bin[0];
        bin[1] += seen != (theirs == 255);
        if (seen == (theirs == 255)) {
          ++same;
          continue;
        }
        ++(seen ? oursOnly : gdalOnly);
        // How near the line is to flipping: seen, by how much it clears the ground; hidden, how
        // far the target must rise to be seen (bisection to 1 cm).
        const geo::LatLon ll = ground.georef().gridToGeo(glm::dvec2(double(c) + 0.5, double(r) + 0.5));
        auto sight = [&](double rise) {
          const glm::dvec3 to = geo::ecefFromGeodetic(ll.latDeg, ll.lonDeg, ground.heightAt(ll) + rise);
          return measure::sightOverPatches(ground, from, to, measure::kStandardRefraction, cellM, &geoid);
        };
        double by = 0;
        if (seen) {
          by = sight(0).minClearanceM;
        } else {
          double lo = 0, hi = 2.01;
          if (!sight(hi).visible) hi = 1e9;
          while (hi < 1e8 && hi - lo > 0.01) ((sight(0.5 * (lo + hi)).visible) ? hi : lo) = 0.5 * (lo + hi);
          by = hi;
        }
        close += by < 2;
      }
    std::printf(
        "observer cell %d, %d: %lld cells, %.1f %% visible; %.2f %% agree with gdal_viewshed, %.2f %% within 2 m "
        "(GDAL alone sees %lld, we alone %lld)\n",
        ob[0], ob[1], (long long)n, 100.0 * double(weVisible) / double(n), 100.0 * double(same) / double(n),
        100.0 * double(same + close) / double(n), (long long)gdalOnly, (long long)oursOnly);
    EXPECT_GT(n, 15000);
    EXPECT_GT(weVisible, n / 100);  // neither all hidden nor all seen
    EXPECT_LT(weVisible, n * 99 / 100);
    cells += n;
    agree += same;
    near += close;
  }
  GDALClose(dem);
  std::printf("all: %.2f %% of %lld cells agree, %.2f %% within 2 m; terracast %.2f s, gdal_viewshed %.2f s\n",
              100.0 * double(agree) / double(cells), (long long)cells, 100.0 * double(agree + near) / double(cells),
              tOurs, tGdal);
  // GDAL's reference planes are an approximation (and 3.6 has known errors along the diagonals,
  // GDAL issues 10205 and 10588): cell for cell 97 %; a disagreement is a sight line within 2 m
  // of flipping (it clears the ground by less, or a rise of less would show the target) but for
  // under 1 % of the cells.
  EXPECT_GE(double(agree), 0.97 * double(cells));
  EXPECT_GE(double(agree + near), 0.99 * double(cells));
  // Where GDAL's method interpolates nothing (within 1 degree of the grid's axes and diagonals)
  // the two agree on 99.0 % of the cells (the rest: near the observer, and the ground between
  // cell centres, which GDAL does not see); the disagreements grow as the lines turn away from
  // them, to 5 % at 22.5 degrees where the reference planes interpolate most: GDAL's
  // approximation, not ours.
  const auto share = [&](int lo, int hi, int k) {
    int64_t a = 0, b = 0;
    for (int i = lo; i <= hi; ++i) a += byAngle[i][k], b += byAngle[i][0];
    return double(a) / double(b);
  };
  for (int i = 0; i <= 22; ++i)
    std::printf("%2d-%2d degrees from an axis or diagonal: %5lld cells, %.2f %% disagree\n", i, i + 1,
                (long long)byAngle[i][0], 100.0 * double(byAngle[i][1]) / double(byAngle[i][0]));
  const double exact = share(0, 0, 1), midway = share(20, 22, 1);
  std::printf("on the exact directions %.2f %% agree, 20-22.5 degrees off them %.2f %%\n", 100 * (1 - exact),
              100 * (1 - midway));
  EXPECT_GE(1 - exact, 0.985);  // 99.01 % measured
  EXPECT_GT(midway, 3 * exact);  // 4.4 % against 1.0 %
}

// terracast viewshed: a GeoTIFF on the store's grid holding the library's answer, or one line
// saying what is wrong (and no file).
TEST(Viewshed, TheCommandWritesAGeoTiffOrSaysWhatIsWrong) {
  test::TempDir tmp;
  const std::string store = test::storeDir() + "/srtm3.tcs";
  const test::CmdResult r = test::runTerracast(
      "viewshed '" + store + "' --observer '57.70, 11.97' --observer-height 30 --radius 3000 --backend cpu -o v.tif",
      tmp.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("v.tif: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" visible ("), std::string::npos) << r.out;
  const clipmap::Store s = clipmap::Store::open(store);
  const measure::GroundModel ground(s);
  measure::ViewshedSpec spec;
  spec.observer = {57.70, 11.97};
  spec.observerHeightM = 30;
  spec.radiusM = 3000;
  const measure::Viewshed v = measure::viewshed(ground, spec);
  GDALAllRegister();
  GDALDatasetH ds = GDALOpen((tmp / "v.tif").c_str(), GA_ReadOnly);
  ASSERT_NE(ds, nullptr);
  EXPECT_EQ(GDALGetRasterXSize(ds), v.width);
  EXPECT_EQ(GDALGetRasterYSize(ds), v.height);
  double gt[6];
  GDALGetGeoTransform(ds, gt);
  const geo::GeoTransform& sg = ground.georef().transform();
  EXPECT_NEAR(gt[0], sg.x0 + double(v.col0) * sg.dx, 1e-9);  // on the store's own grid
  EXPECT_NEAR(gt[3], sg.y0 + double(v.row0) * sg.dy, 1e-9);
  EXPECT_NEAR(gt[1], sg.dx, 1e-12);
  EXPECT_NE(std::string(GDALGetProjectionRef(ds)).find("WGS 84"), std::string::npos);
  std::vector<uint8_t> px(size_t(v.width * v.height));
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, int(v.width), int(v.height), px.data(), int(v.width),
                         int(v.height), GDT_Byte, 0, 0),
            CE_None);
  GDALClose(ds);
  int64_t visible = 0, other = 0;
  for (size_t k = 0; k < px.size(); ++k) {
    visible += px[k] == 255;
    other += px[k] != 255 && px[k] != 0;
    EXPECT_EQ(px[k] == 255, v.cells[k] == measure::Viewshed::kVisible) << k;
  }
  EXPECT_EQ(visible, v.visible);
  EXPECT_EQ(other, 0);
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {"--observer '57.7, 11.9'", "-o VIEWSHED.tif is required"},
           {"-o w.tif", "--observer PLACE is required"},
           {"--observer '60, 11.9' -o w.tif", "--observer: 60.000000, 11.900000 is outside"},
           {"--observer '57.7, 11.9' --radius 0 -o w.tif", "--radius"},
           {"--observer '57.7, 11.9' --visible-value 300 -o w.tif", "--visible-value"},
           {"--observer '57.7, 11.9' --backend vulkan -o w.tif", "--backend: 'vulkan' is not auto, gl or cpu"},
           {"--observer '57.7, 11.9' -o /nonexistent/w.tif", "-o: /nonexistent/w.tif"}}) {
    const test::CmdResult e = test::runTerracast("viewshed '" + store + "' " + args, tmp.path());
    EXPECT_EQ(e.rc, 1) << args;
    EXPECT_EQ(std::count(e.err.begin(), e.err.end(), '\n'), 1) << args << ": " << e.err;
    EXPECT_NE(e.err.find(what), std::string::npos) << args << ": " << e.err;
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "w.tif"));
}
