// Flights: CSV parsing with clear errors, interpolation (antimeridian, heading wrap, each segment
// between its own keys), the flight commands' bad input and the bench's JSON through the real binary.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "geo/Error.h"
#include "geo/Flight.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

std::string write(const test::TempDir& d, const std::string& name, const std::string& text) {
  std::ofstream(d / name) << text;
  return d / name;
}

std::string errorOf(const std::string& path) {
  try {
    geo::Flight::load(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Flight, ParsesHeaderCommentsAndInterpolates) {
  test::TempDir d;
  const auto f = geo::Flight::load(write(d, "f.csv",
                                         "# a comment\n"
                                         "t,lat,lon,alt,heading,pitch,roll\n"
                                         "0, 10, 179, 1000, 350, -10, 0\n"
                                         "\n"
                                         "10, 20, -179, 3000, 10, -30, 20  # trailing comment\n"));
  EXPECT_DOUBLE_EQ(f.duration(), 10);
  const geo::CameraPose mid = f.at(5);
  EXPECT_DOUBLE_EQ(mid.latDeg, 15);
  EXPECT_NEAR(std::abs(mid.lonDeg), 180, 1e-9);  // the short way across the antimeridian
  EXPECT_DOUBLE_EQ(mid.altM, 2000);
  EXPECT_NEAR(std::remainder(mid.headingDeg, 360.0), 0, 1e-9);  // 350 -> 10 through north
  EXPECT_DOUBLE_EQ(mid.pitchDeg, -20);
  EXPECT_DOUBLE_EQ(mid.rollDeg, 10);
  EXPECT_DOUBLE_EQ(f.at(-5).latDeg, 10);  // clamped to the ends
  EXPECT_DOUBLE_EQ(f.at(50).altM, 3000);
  const geo::CameraPose q = f.at(2.5);
  EXPECT_NEAR(q.lonDeg, 179.5, 1e-9);
}

TEST(Flight, LaterSegmentsInterpolateBetweenTheirOwnKeys) {
  // Four keys at uneven times: a sample inside each segment is the mix of that segment's two
  // keys (not of the first key), and every key is met exactly.
  const geo::Flight f = geo::Flight::fromKeyframes({{0, {10, 20, 1000, 0, -10, 0}},
                                                    {2, {12, 22, 3000, 40, -20, 10}},
                                                    {6, {16, 30, 2000, 100, -50, -10}},
                                                    {7, {15, 31, 2500, 80, -40, 0}}});
  for (const auto& k : f.keyframes()) {
    const geo::CameraPose p = f.at(k.t);
    EXPECT_NEAR(p.latDeg, k.pose.latDeg, 1e-12) << k.t;
    EXPECT_NEAR(p.lonDeg, k.pose.lonDeg, 1e-12) << k.t;
    EXPECT_NEAR(p.altM, k.pose.altM, 1e-9) << k.t;
    EXPECT_NEAR(p.headingDeg, k.pose.headingDeg, 1e-12) << k.t;
  }
  const geo::CameraPose a = f.at(1);  // halfway through the first segment
  EXPECT_NEAR(a.latDeg, 11, 1e-12);
  EXPECT_NEAR(a.altM, 2000, 1e-9);
  const geo::CameraPose b = f.at(3);  // a quarter into the second (2 .. 6)
  EXPECT_NEAR(b.latDeg, 13, 1e-12);
  EXPECT_NEAR(b.lonDeg, 24, 1e-12);
  EXPECT_NEAR(b.altM, 2750, 1e-9);
  EXPECT_NEAR(b.headingDeg, 55, 1e-12);
  EXPECT_NEAR(b.pitchDeg, -27.5, 1e-12);
  EXPECT_NEAR(b.rollDeg, 5, 1e-12);
  const geo::CameraPose c = f.at(6.5);  // halfway through the third (6 .. 7)
  EXPECT_NEAR(c.latDeg, 15.5, 1e-12);
  EXPECT_NEAR(c.lonDeg, 30.5, 1e-12);
  EXPECT_NEAR(c.altM, 2250, 1e-9);
  EXPECT_NEAR(c.headingDeg, 90, 1e-12);
  EXPECT_NEAR(c.pitchDeg, -45, 1e-12);
  EXPECT_NEAR(c.rollDeg, -5, 1e-12);
}

TEST(Flight, BadFilesGiveOneClearError) {
  test::TempDir d;
  EXPECT_NE(errorOf(d / "missing.csv").find("missing.csv: no such flight file"), std::string::npos);
  EXPECT_NE(errorOf(write(d, "a.csv", "0,1,2,3,4,5,6\n1,1,2,x,4,5,6\n")).find("a.csv: line 2: 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(errorOf(write(d, "b.csv", "0,1,2,3,4,5\n")).find("line 1: expected t,lat,lon,alt,heading,pitch,roll"),
            std::string::npos);
  EXPECT_NE(errorOf(write(d, "c.csv", "0,1,2,3,4,5,6\n0,1,2,3,4,5,6\n")).find("line 2: time"), std::string::npos);
  EXPECT_NE(errorOf(write(d, "e.csv", "0,1,2,3,4,5,6\n")).find("at least two keyframes"), std::string::npos);
  EXPECT_NE(errorOf(write(d, "g.csv", "0,95,2,3,4,5,6\n1,1,2,3,4,5,6\n")).find("line 1: latitude or pitch"),
            std::string::npos);
}

TEST(Flight, CommandsRejectBadInput) {
  test::TempDir d;
  const std::string store = test::storeDir() + "/olinda.tcs";
  const std::string cmd = std::string("'") + TC_TERRACAST + "' ";
  auto run = [&](const std::string& args) {
    const std::string err = d / "err.txt";
    const int st = std::system((cmd + args + " > /dev/null 2> '" + err + "'").c_str());
    std::ifstream f(err);
    std::string text((std::istreambuf_iterator<char>(f)), {});
    return std::make_pair(WEXITSTATUS(st), text);
  };
  auto [rc, err] = run("bench '" + store + "' --flight '" + d / "nope.csv" + "'");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("nope.csv: no such flight file"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
  write(d, "ok.csv", "0,-8.07,-34.9,600,20,-12,0\n1,-8.0,-34.87,300,45,-8,0\n");
  std::tie(rc, err) = run("bench '" + store + "' --flight '" + d / "ok.csv" + "' --sizes 64x48,0x3");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("--size"), std::string::npos) << err;
  std::tie(rc, err) = run("bench '" + store + "' --flight '" + d / "ok.csv" + "' --ram-budget 0.001");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("--ram-budget"), std::string::npos) << err;
  std::tie(rc, err) = run("render '" + store + "' --flight '" + d / "ok.csv" + "' --step 0");
  EXPECT_EQ(rc, 1);
  EXPECT_NE(err.find("--step"), std::string::npos) << err;
}

TEST(Flight, BenchWritesJsonThatParses) {
  test::TempDir d;
  const std::string store = test::storeDir() + "/olinda.tcs";
  write(d, "ok.csv", "0,-8.07,-34.9,600,20,-12,0\n0.1,-8.0,-34.87,300,45,-8,0\n");
  const std::string cmd = std::string("'") + TC_TERRACAST + "' bench '" + store + "' --flight '" + d / "ok.csv" +
                          "' --sizes 64x48,32x24 --step 0.05 --warmup 1 --quiet --json '" + d / "out.json" + "'";
  ASSERT_EQ(std::system((cmd + " > /dev/null").c_str()), 0) << cmd;
  std::ifstream in(d / "out.json");
  const nlohmann::json j = nlohmann::json::parse(in);  // throws (fails the test) if not JSON
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["width"], 64);
  EXPECT_EQ(j[0]["height"], 48);
  EXPECT_EQ(j[1]["width"], 32);
  for (const nlohmann::json& run : j) {
    EXPECT_EQ(run["store"], store);
    EXPECT_EQ(run["flight"], d / "ok.csv");
    EXPECT_EQ(run["frames"], 3);
    for (const char* k : {"min_fps", "avg_fps", "p50_ms", "p99_ms"}) {
      EXPECT_TRUE(run[k].is_number()) << k;
      EXPECT_GT(run[k].get<double>(), 0) << k;
    }
    for (const char* k : {"tiles_loaded", "bytes_uploaded", "stall_frames", "failed_tiles"})
      EXPECT_TRUE(run[k].is_number_integer()) << k;
    EXPECT_GT(run["tiles_loaded"].get<int>(), 0);
    EXPECT_EQ(run["failed_tiles"], 0);
    EXPECT_FALSE(run["renderer"].get<std::string>().empty());
  }
}

// Several stores on one globe fly too (render::StoreStack): ETOPO5 with the SRTM3 tile inside
// it, a flight of two keyframes at 1 s from each other rendered at --step 1 is two frames, each
// byte for byte the stack's still (--stream, settled) from its keyframe's pose.
TEST(Flight, SeveralStoresFlyAndEachFrameIsTheStacksStill) {
  test::TempDir d;
  const std::string stores = "'" + test::storeDir() + "/etopo5.tcs' '" + test::storeDir() + "/srtm3.tcs'";
  const std::string cmd = std::string("'") + TC_TERRACAST + "' render " + stores + " --size 96x54 --quiet ";
  const char* keys[] = {"57.5,10.4,1500,80,-2", "57.7,11.2,3000,120,-10"};
  write(d, "two.csv", std::string("0,") + keys[0] + ",0\n1," + keys[1] + ",0\n");
  ASSERT_EQ(std::system((cmd + "--flight '" + d / "two.csv" + "' --step 1 -o '" + d / "f_%d.png'").c_str()), 0);
  for (int k = 0; k < 2; ++k) {
    const std::string still = d / ("s" + std::to_string(k) + ".png");
    ASSERT_EQ(std::system((cmd + "--stream --camera " + keys[k] + " -o '" + still + "'").c_str()), 0);
    auto bytes = [](const std::string& p) {
      std::ifstream f(p, std::ios::binary);
      return std::string((std::istreambuf_iterator<char>(f)), {});
    };
    const std::string frame = bytes(d / ("f_" + std::to_string(k) + ".png"));
    EXPECT_GT(frame.size(), 1000u) << "frame " << k;
    EXPECT_EQ(frame, bytes(still)) << "frame " << k << " differs from the still at keyframe " << k;
  }
  EXPECT_FALSE(std::filesystem::exists(d / "f_2.png"));
}
