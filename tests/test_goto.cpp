// Going to a place (issue 6): the position formats a user types, and the pose that lands the
// target on the screen centre (within 0.5 px) for geographic and UTM grids.
#include <gtest/gtest.h>

#include <GeographicLib/GeoCoords.hpp>
#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "geo/Error.h"
#include "geo/Globe.h"
#include "geo/Goto.h"

using namespace tc;

TEST(Goto, ParsesDecimalDmsUtmAndMgrs) {
  // The Eiffel tower in four notations.
  struct Case {
    const char* text;
    double lat, lon, tolDeg;
  };
  const Case cases[] = {
      {"48.85837, 2.294481", 48.85837, 2.294481, 1e-9},
      {"48.85837 2.294481", 48.85837, 2.294481, 1e-9},
      {"48°51'30.1\"N 2°17'40.1\"E", 48.858361, 2.294472, 1e-5},
      {"48:51:30.1N 2:17:40.1E", 48.858361, 2.294472, 1e-5},
      {"48d51'30.1\"N 2d17'40.1\"E", 48.858361, 2.294472, 1e-5},
      {"31n 448250.58 5411951.59", 48.85837, 2.294481, 1e-7},
      {"31UDQ4825011951", 48.85837, 2.294481, 1e-5},  // 1 m precision: the square's centre
      {"31U 448250.58 5411951.59", 48.85837, 2.294481, 1e-7},  // UTM with its latitude band
      {"31u 448250.58 5411951.59", 48.85837, 2.294481, 1e-7},
      {"25L 290000 9115000", -8.0019525, -34.9053092, 1e-6},  // Olinda: band L, south of the equator
      {"-8.05, -34.9", -8.05, -34.9, 1e-12},
      {"10, 190", 10, -170, 1e-12},  // normalised to [-180, 180)
      {"0 180", 0, -180, 1e-12},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const geo::LatLon p = geo::parseGoto(c.text);
    EXPECT_NEAR(p.latDeg, c.lat, c.tolDeg);
    EXPECT_NEAR(p.lonDeg, c.lon, c.tolDeg);
  }
}

TEST(Goto, BadInputIsOneClearError) {
  for (const char* bad : {"91, 0", "garbage", "", "  ", "48.8 2.3 7", "31Z 448252 5411935", "XX123",
                          "31T 448250 5411951" /* 48.9 N is band U, not T */, "31I 448250 5411951"}) {
    SCOPED_TRACE(bad);
    try {
      geo::parseGoto(bad);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--goto: ", 0), 0u) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

TEST(Goto, LookAtLandsTheTargetOnTheScreenCentre) {
  // A global geographic grid (ETOPO5's) and a UTM grid far from its central meridian (where the
  // meridian convergence is several degrees).
  const geo::Georef global(geo::Crs{}, {-180, 1.0 / 12, 90, -1.0 / 12}, 4320, 2160);
  const geo::Georef utm(geo::Crs::utm(33, true, "UTM 33N"), {150000, 10, 7000000, -10}, 20000, 20000);
  for (const geo::Georef* g : {&global, &utm})
    for (double heading : {0.0, 37.0, 200.0})
      for (double pitch : {-90.0, -45.0, -8.0}) {
        const glm::dvec3 target{double(g->width()) * 0.63, double(g->height()) * 0.41, 1234.5};
        const geo::CameraPose pose = geo::lookAtPose(*g, target, 25000, heading, pitch);
        const geo::Camera cam = geo::makeCamera(*g, pose, 50, 1920, 1080);
        glm::dvec2 s;
        ASSERT_TRUE(cam.projectGrid(target, s));
        EXPECT_LT(std::abs(s.x - 0.5) * 1920, 0.5) << heading << " " << pitch;
        EXPECT_LT(std::abs(s.y - 0.5) * 1080, 0.5) << heading << " " << pitch;
        EXPECT_NEAR(pose.headingDeg - g->gridConvergenceDeg({pose.latDeg, pose.lonDeg}),
                    heading - g->gridConvergenceDeg(g->gridToGeo({target.x, target.y})), 1e-9);
        // From the range away (metres in the local frame), above the target by range * sin(-pitch).
        const glm::dvec2 at = g->geoToGrid({pose.latDeg, pose.lonDeg});
        const glm::dvec3 rel{(at.x - target.x) * g->metresPerColumn(), (target.y - at.y) * g->metresPerRow(),
                             pose.altM - target.z};
        EXPECT_NEAR(std::sqrt(rel.x * rel.x + rel.y * rel.y + rel.z * rel.z), 25000, 1e-3) << heading << " " << pitch;
        EXPECT_NEAR(rel.z, 25000 * std::sin(-pitch * 3.14159265358979323846 / 180), 1e-3);
      }
}

TEST(Goto, OnTheGlobeTheTargetLandsOnTheCentreAcrossTheAntimeridianAndAtThePoles) {
  // lookAtGlobe in ECEF: no grid, so the seam and the poles are places like any other. The
  // flat frame's lookAtPose misses these (a goto to -90 was 35 km off, one across +-180 put the
  // camera at the grid's far edge).
  const geo::Geodetic targets[] = {{0, 179.9, 10},     {12, -179.99, 0},  {-40, -180, 2500}, {90, 0, 0},
                                   {-90, 0, 2800},     {89.999, 45, 5},   {-89.99, -120, 3000},
                                   {48.8584, 2.2945, 35}, {-8.0084, -34.875, 40}};
  const double a = geo::wgs84EquatorialRadiusM();
  for (const geo::Geodetic& t : targets)
    for (double heading : {0.0, 37.0, 200.0, 315.0})
      for (double pitch : {-90.0, -45.0, -8.0})
        for (double range : {30.0, 2000.0, 3.0e5, 2.0e7}) {
          SCOPED_TRACE(::testing::Message() << t.latDeg << "," << t.lonDeg << " h" << heading << " p" << pitch
                                            << " r" << range);
          const geo::CameraPose pose = geo::lookAtGlobe(t, range, heading, pitch);
          EXPECT_EQ(pose.rollDeg, 0);
          EXPECT_GE(pose.lonDeg, -180);
          EXPECT_LE(pose.lonDeg, 180);
          const geo::GlobeCamera cam = geo::makeGlobeCamera(pose, 50, 1920, 1080);
          const glm::dvec3 te = geo::ecefFromGeodetic(t.latDeg, t.lonDeg, t.heightM);
          EXPECT_NEAR(glm::length(te - cam.posEcef), range, 1e-9 * (range + a));
          glm::dvec2 s;
          ASSERT_TRUE(cam.project(te, s));
          EXPECT_LT(std::abs(s.x - 0.5) * 1920, 0.5);
          EXPECT_LT(std::abs(s.y - 0.5) * 1080, 0.5);
          // The line of sight arrives at the target with the asked heading and pitch (the
          // target's basis, from geo::enuBasis's formula).
          const geo::EnuBasis b = geo::enuBasis(t.latDeg, t.lonDeg);
          const glm::dvec3 d = glm::normalize(te - cam.posEcef);
          const double de = glm::dot(d, b.east), dn = glm::dot(d, b.north);
          EXPECT_NEAR(std::atan2(glm::dot(d, b.up), std::hypot(de, dn)) * 180 / 3.14159265358979323846, pitch, 1e-6);
          if (pitch > -89) {
            EXPECT_NEAR(std::remainder(std::atan2(de, dn) * 180 /
                                               3.14159265358979323846 - heading,
                                           360.0),
                        0.0, 1e-6);
          }
          // No roll: the image's right is level at the camera.
          const geo::EnuBasis bc = geo::enuBasis(pose.latDeg, pose.lonDeg);
          EXPECT_NEAR(glm::dot(cam.right, bc.up), 0.0, 1e-9);
        }
}

TEST(Goto, AGlobeCamerasPoseRebuildsItsAxes) {
  // poseFromGlobe inverts makeGlobeCamera, rolled, straight down, straight up and at the poles.
  std::vector<geo::CameraPose> poses = {{90, 0, 100, 0, -90, 0},     {-90, 33, 5e6, 120, -90, 0},
                                        {0, 180, 10, 45, 90, 0},      {45, -179.999, 1, 10, -30, 25},
                                        {-89.9999, 10, 300, 250, 0, -70}, {12, 34, 2e7, 359, -89.9999999, 5}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i)
    poses.push_back({-90 + 180 * u(rng), -180 + 360 * u(rng), -400 + 3e7 * u(rng) * u(rng), 360 * u(rng),
                     -90 + 180 * u(rng), -180 + 360 * u(rng)});
  for (const geo::CameraPose& p : poses) {
    SCOPED_TRACE(::testing::Message() << p.latDeg << "," << p.lonDeg << "," << p.altM << " " << p.headingDeg << "/"
                                      << p.pitchDeg << "/" << p.rollDeg);
    const geo::GlobeCamera c = geo::makeGlobeCamera(p, 45, 640, 480);
    const geo::GlobeCamera r = geo::makeGlobeCamera(geo::poseFromGlobe(c.posEcef, c.forward, c.up), 45, 640, 480);
    EXPECT_LT(glm::length(r.posEcef - c.posEcef), 1e-6);
    EXPECT_LT(glm::length(r.forward - c.forward), 1e-9);
    EXPECT_LT(glm::length(r.up - c.up), 1e-9);
    EXPECT_LT(glm::length(r.right - c.right), 1e-9);
  }
}

TEST(Goto, EveryNotationLandsWithinHalfAPixelOfTheCentre) {
  // Olinda's grid (UTM 25S, 90 m): the same place typed four ways, seen from 3 km.
  const geo::Georef olinda(geo::Crs::utm(25, false, "UTM 25S"), {288776.25, 89.994, 9120760.75, -89.994}, 111, 111);
  const geo::LatLon place{-8.0084, -34.8750};
  const GeographicLib::GeoCoords gc(place.latDeg, place.lonDeg);
  const std::string forms[] = {"-8.0084, -34.8750", gc.DMSRepresentation(4), gc.UTMUPSRepresentation(3),
                               gc.MGRSRepresentation(5)};
  for (const std::string& text : forms) {
    SCOPED_TRACE(text);
    const geo::LatLon ll = geo::parseGoto(text);
    const glm::dvec2 g = olinda.geoToGrid(ll);
    const glm::dvec3 target{g.x, g.y, 40.0};
    const geo::Camera cam = geo::makeCamera(olinda, geo::lookAtPose(olinda, target, 3000, 30, -35), 50, 1280, 720);
    // The typed place itself (not only the parsed one) on the centre: parsing loses nothing.
    glm::dvec2 s;
    const glm::dvec2 want = olinda.geoToGrid(place);
    ASSERT_TRUE(cam.projectGrid({want.x, want.y, 40.0}, s));
    EXPECT_LT(std::abs(s.x - 0.5) * 1280, 0.5);
    EXPECT_LT(std::abs(s.y - 0.5) * 720, 0.5);
  }
}

TEST(Goto, AnimatedGotoFollowsTheGeodesicWithAnAltitudeArc) {
  // From orbit over ETOPO5's Atlantic to Olinda: the path is the geodesic, it climbs in between,
  // and it ends exactly at the target pose.
  const geo::CameraPose from{30, -40, 8.0e6, 0, -90, 0}, to{-8.0084, -34.875, 3000, 30, -45, 0};
  const geo::GotoPath path(from, to);
  EXPECT_GT(path.duration(), 2.0);
  EXPECT_LE(path.duration(), 4.5);
  const geo::CameraPose end = path.at(path.duration());
  EXPECT_EQ(end.latDeg, to.latDeg);
  EXPECT_EQ(end.lonDeg, to.lonDeg);
  EXPECT_EQ(end.altM, to.altM);
  const geo::CameraPose start = path.at(0);
  EXPECT_NEAR(start.latDeg, from.latDeg, 1e-9);
  EXPECT_NEAR(start.altM, from.altM, 1e-6);
  // Halfway in time (smoothstep: halfway in distance too): equidistant from both ends on the
  // ellipsoid, and above the straight altitude ramp by the arc.
  const geo::CameraPose mid = path.at(path.duration() / 2);
  const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
  double s1 = 0, s2 = 0;
  g.Inverse(from.latDeg, from.lonDeg, mid.latDeg, mid.lonDeg, s1);
  g.Inverse(mid.latDeg, mid.lonDeg, to.latDeg, to.lonDeg, s2);
  EXPECT_NEAR(s1, s2, 1.0);
  EXPECT_NEAR(s1 + s2, path.distanceM(), 1.0);
  EXPECT_GT(mid.altM, 0.5 * (from.altM + to.altM));
  // Headings along the short arc (350 -> 10 passes through 0, not 180).
  const geo::GotoPath turn({0, 0, 1000, 350, -10, 0}, {0, 0.001, 1000, 10, -10, 0}, 2.0);
  EXPECT_NEAR(std::remainder(turn.at(1.0).headingDeg, 360.0), 0.0, 1e-9);
  // A short hop takes about a second.
  const geo::GotoPath hop({-8.0, -34.9, 500, 0, -30, 0}, {-8.0, -34.899, 500, 0, -30, 0});
  EXPECT_LT(hop.duration(), 1.6);
}
