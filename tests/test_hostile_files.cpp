// Issue 11, the writing side: everything terracast writes either appears complete under its name
// or not at all, and nothing of the user's is deleted. Through the real binary, with a file-size
// limit standing in for a full disk and real signals sent to real child processes. No rendering
// here (test_hostile_files_gpu.cpp has the cases that render).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "clipmap/Store.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"
#include "tests/HostileSupport.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using tc::test::Finished;
using tc::test::lineCount;
using tc::test::namesIn;
using tc::test::runLimited;

namespace {

std::string olindaDem() { return tc::test::dataDir() + "/olinda_dem_utm25s.tif"; }
std::string landsat() { return tc::test::dataDir() + "/L7_ETMs.tif"; }
std::string olindaStore() { return tc::test::storeDir() + "/olinda.tcs"; }

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

/// A failure as the house rules want it: exit 1, one stderr line holding `needle`.
void expectOneLineError(const Finished& r, const std::string& needle) {
  EXPECT_EQ(r.rc, 1) << "signal " << r.signal << ": " << r.err;
  EXPECT_EQ(lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

/// Names left in `dir` that look like a build's working directory or a temporary file.
std::vector<std::string> leftovers(const std::string& dir) {
  std::vector<std::string> v;
  for (const std::string& n : namesIn(dir))
    if (n.find("partial") != std::string::npos || n.find(".tmp-") != std::string::npos ||
        n.find(".old-") != std::string::npos)
      v.push_back(n);
  return v;
}

const std::string kFlight = "0,-8.07,-34.9,600,20,-12,0\n1,-8.0,-34.87,300,45,-8,0\n";

}  // namespace

// --- the shared writer ------------------------------------------------------------------------

TEST(HostileFiles, AtomicFileLeavesNothingWhenAWriteFails) {
  tc::test::TempDir d;
  // A child process with a 1000-byte file-size limit: the 4000-byte write fails with EFBIG,
  // as on a full disk; the error names the file and no file (final or temporary) is left.
  const pid_t pid = ::fork();
  if (pid == 0) {
    const struct rlimit lim { 1000, 1000 };
    ::setrlimit(RLIMIT_FSIZE, &lim);
    ::signal(SIGXFSZ, SIG_IGN);
    try {
      tc::geo::writeFileAtomically(d / "out.csv", std::string(4000, 'x'));
      ::_exit(2);
    } catch (const tc::Error& e) {
      const std::string w = e.what();
      ::_exit(w.find("out.csv: write failed: File too large") != std::string::npos ? 0 : 3);
    }
  }
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0);
  EXPECT_TRUE(namesIn(d.path()).empty());
  // Without a limit it appears whole; an uncommitted one is removed.
  tc::geo::writeFileAtomically(d / "out.csv", "a,b\n");
  EXPECT_EQ(slurp(d / "out.csv"), "a,b\n");
  {
    tc::geo::AtomicFile f(d / "never.csv");
    f.write("half");
  }
  EXPECT_EQ(namesIn(d.path()), std::vector<std::string>{"out.csv"});
}

// --- defect 2: the flight's -o pattern is no printf format ------------------------------------

TEST(HostileFiles, FlightPatternAcceptsOnlyOneZeroPaddedNumber) {
  tc::test::TempDir d;
  writeText(d / "f.csv", kFlight);
  for (const char* bad : {"f_%s.png", "f_%n.png", "f_%%.png", "f_%d_%d.png", "f_%5d.png", "f_%x.png", "f_%0d.png",
                          "f_%05d.bmp", "f_%.png", "f_%"}) {
    const Finished r =
        runLimited({"render", olindaStore(), "--flight", "f.csv", "--size", "32x24", "-o", bad}, d.path());
    expectOneLineError(r, std::string("-o: '") + bad + "'");
    EXPECT_EQ(namesIn(d.path()), std::vector<std::string>{"f.csv"}) << bad;  // nothing rendered, nothing written
  }
}

// --- defect 4: outputs in a directory that does not exist fail before the work ------------------

TEST(HostileFiles, OutputsInAMissingDirectoryFailBeforeTheWork) {
  tc::test::TempDir d;
  writeText(d / "f.csv", kFlight);
  const auto t0 = std::chrono::steady_clock::now();
  Finished r = runLimited({"bench", olindaStore(), "--flight", "f.csv", "--sizes", "32x24", "--warmup", "1", "--csv",
                           "/nonexistent/b.csv", "--json", "/nonexistent/b.json"},
                          d.path());
  expectOneLineError(r, "--csv: /nonexistent/b.csv: cannot write: the directory /nonexistent does not exist");
  EXPECT_EQ(r.out, "");  // failed before the flights: no device line, no table
  r = runLimited({"bench", olindaStore(), "--flight", "f.csv", "--json", "/nonexistent/b.json"}, d.path());
  expectOneLineError(r, "--json: /nonexistent/b.json: cannot write");
  r = runLimited({"bench", olindaStore(), "--flight", "f.csv", "--frames-csv", "f.csv/x.csv"}, d.path());
  expectOneLineError(r, "--frames-csv: f.csv/x.csv: cannot write: f.csv is not a directory");
  r = runLimited({"render", olindaStore(), "--camera", "-8.05,-34.9,900,0,-30", "-o", "/nonexistent/a.png"}, d.path());
  expectOneLineError(r, "-o: /nonexistent/a.png: cannot write: the directory /nonexistent does not exist");
  EXPECT_EQ(r.out, "");
  r = runLimited({"render", olindaStore(), "--camera", "-8.05,-34.9,900,0,-30", "--exr", "/nonexistent/a.exr"},
                 d.path());
  expectOneLineError(r, "--exr: /nonexistent/a.exr: cannot write");
  r = runLimited({"render", olindaStore(), "--flight", "f.csv", "-o", "/nonexistent/f_%03d.png"}, d.path());
  expectOneLineError(r, "-o: /nonexistent/f_000.png: cannot write: the directory /nonexistent does not exist");
  r = runLimited({"render", olindaStore(), "--flight", "f.csv", "-o", "f.csv/frames"}, d.path());
  expectOneLineError(r, "f.csv/frames: cannot create the frames' directory");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
  EXPECT_EQ(namesIn(d.path()), std::vector<std::string>{"f.csv"});
}

// --- defect 5: --force replaces only a store, and keeps its colour layers -----------------------

TEST(HostileFiles, ForceReplacesOnlyAStore) {
  tc::test::TempDir d;
  fs::create_directory(d / "DIR");
  writeText(d / "DIR/t.txt", "the user's");
  Finished r = runLimited({"build", olindaDem(), "-o", "DIR", "--force", "--quiet"}, d.path());
  expectOneLineError(r, "DIR: is not a terracast store (has no manifest.txt); --force replaces only a store");
  EXPECT_EQ(slurp(d / "DIR/t.txt"), "the user's");
  // A manifest.txt that is not a store's manifest does not make it one.
  writeText(d / "DIR/manifest.txt", "shopping list\n");
  r = runLimited({"build", olindaDem(), "-o", "DIR", "--force", "--quiet"}, d.path());
  expectOneLineError(r, "DIR: is not a terracast store (its manifest.txt is not a terracast manifest)");
  EXPECT_EQ(slurp(d / "DIR/t.txt"), "the user's");
  // A plain file.
  writeText(d / "notes.txt", "mine");
  r = runLimited({"build", olindaDem(), "-o", "notes.txt", "--force", "--quiet"}, d.path());
  expectOneLineError(r, "notes.txt: exists and is not a terracast store (not a directory)");
  EXPECT_EQ(slurp(d / "notes.txt"), "mine");
  // The same for a colour layer's destination.
  ASSERT_EQ(runLimited({"build", olindaDem(), "-o", "s.tcs", "--quiet"}, d.path()).rc, 0);
  fs::create_directories(d / "s.tcs/color/keep.tcs");
  writeText(d / "s.tcs/color/keep.tcs/t.txt", "the user's");
  r = runLimited({"build", "--color", landsat(), "--color-bands", "3,2,1", "--color-name", "keep", "-o", "s.tcs",
                  "--force", "--quiet"},
                 d.path());
  expectOneLineError(r, "keep.tcs: is not a terracast store (has no manifest.txt)");
  EXPECT_EQ(slurp(d / "s.tcs/color/keep.tcs/t.txt"), "the user's");
  // A store is replaced (and nothing is left beside it).
  r = runLimited({"build", olindaDem(), "-o", "s.tcs", "--force", "--quiet", "--tile-size", "64"}, d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(tc::clipmap::Store::open(d / "s.tcs").manifest().tileW, 64);
  EXPECT_TRUE(leftovers(d.path()).empty());
}

TEST(HostileFiles, ForceRebuildKeepsTheColourLayers) {
  tc::test::TempDir d;
  Finished r = runLimited({"build", olindaDem(), "-o", "s.tcs", "--quiet", "--color", landsat(), "--color-bands",
                           "3,2,1", "--color-name", "landsat"},
                          d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  r = runLimited(
      {"build", "--color", landsat(), "--color-bands", "1,2,3", "--color-name", "other", "-o", "s.tcs", "--quiet"},
      d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string before = slurp(d / "s.tcs/color/landsat.tcs/manifest.txt");
  ASSERT_FALSE(before.empty());
  // Rebuilt with another tile size: both layers are still there, byte for byte.
  r = runLimited({"build", olindaDem(), "-o", "s.tcs", "--force", "--quiet", "--tile-size", "64"}, d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(tc::clipmap::Store::open(d / "s.tcs").manifest().tileW, 64);
  EXPECT_EQ(slurp(d / "s.tcs/color/landsat.tcs/manifest.txt"), before);
  EXPECT_NO_THROW(tc::clipmap::Store::open(d / "s.tcs/color/landsat.tcs", tc::clipmap::Texel::Rgba8Srgb));
  EXPECT_NO_THROW(tc::clipmap::Store::open(d / "s.tcs/color/other.tcs", tc::clipmap::Texel::Rgba8Srgb));
  r = runLimited({"info", "s.tcs"}, d.path());
  EXPECT_NE(r.out.find("colour layer  landsat:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("colour layer  other:"), std::string::npos) << r.out;
  // Rebuilt with --color of the same name: that one is the new one, the other is kept.
  r = runLimited({"build", olindaDem(), "-o", "s.tcs", "--force", "--quiet", "--color", landsat(), "--color-bands",
                  "3,2,1", "--color-name", "landsat", "--color-tile-size", "64"},
                 d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(tc::clipmap::Store::open(d / "s.tcs/color/landsat.tcs", tc::clipmap::Texel::Rgba8Srgb).manifest().tileW, 64);
  EXPECT_NO_THROW(tc::clipmap::Store::open(d / "s.tcs/color/other.tcs", tc::clipmap::Texel::Rgba8Srgb));
  EXPECT_TRUE(leftovers(d.path()).empty());
  // Heights in another CRS (geographic N57E011 onto the UTM 25S layers): refused before the
  // build, the store untouched.
  r = runLimited({"build", tc::test::dataDir() + "/N57E011.hgt", "-o", "s.tcs", "--force", "--quiet"}, d.path());
  expectOneLineError(r,
                     "s.tcs: its colour layers landsat (UTM 25S), other (UTM 25S) would not line up with heights "
                     "in EPSG:4326");
  EXPECT_NE(r.err.find("move s.tcs/color away"), std::string::npos) << r.err;
  EXPECT_EQ(tc::clipmap::Store::open(d / "s.tcs").manifest().crs.kind, tc::geo::CrsKind::Utm);
  EXPECT_TRUE(leftovers(d.path()).empty());
}

// --- defect 8, the writing side: colour-layer names -----------------------------------------

TEST(HostileFiles, ColourLayerNamesAreCheckedBeforeAnythingIsWritten) {
  tc::test::TempDir d;
  ASSERT_EQ(runLimited({"build", olindaDem(), "-o", "s.tcs", "--quiet"}, d.path()).rc, 0);
  const std::string longName(300, 'a');
  for (const std::string& name :
       {std::string(""), std::string("a/b"), std::string(".."), std::string("x\x1b[2J"), longName}) {
    // Added to a store, and built with one.
    Finished r = runLimited({"build", "--color", landsat(), "--color-name", name, "-o", "s.tcs"}, d.path());
    expectOneLineError(r, "--color-name");
    r = runLimited({"build", olindaDem(), "-o", "t.tcs", "--color", landsat(), "--color-name", name}, d.path());
    expectOneLineError(r, "--color-name");
    EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
    EXPECT_EQ(namesIn(d.path()), std::vector<std::string>{"s.tcs"}) << name.size();
    EXPECT_FALSE(fs::exists(d / "s.tcs/color")) << name.size();
  }
  // 64 characters is the limit.
  const Finished r = runLimited(
      {"build", "--color", landsat(), "--color-name", std::string(64, 'b'), "-o", "s.tcs", "--quiet"}, d.path());
  EXPECT_EQ(r.rc, 0) << r.err;
}

// --- defects 3 and 8: a full disk while building ----------------------------------------------

TEST(HostileFiles, AFullDiskWhileBuildingLeavesNothing) {
  tc::test::TempDir d;
  // The colour layer's level file (512 x 512 x 4 bytes) passes the 600 KB limit: the build fails,
  // naming it, and leaves neither the store nor its colour working directory.
  Finished r =
      runLimited({"build", olindaDem(), "-o", "s.tcs", "--color", landsat(), "--color-name", "l7"}, d.path(), 600000);
  expectOneLineError(r, "File too large");
  EXPECT_NE(r.err.find("level_00.rgba"), std::string::npos) << r.err;
  EXPECT_TRUE(namesIn(d.path()).empty()) << testing::PrintToString(namesIn(d.path()));
  // Heights: a 512 x 512 level 0 (1 MiB) past a 600 KB limit.
  r = runLimited({"build", "synthetic:fractal:512x512", "-o", "h.tcs"}, d.path(), 600000);
  expectOneLineError(r, "File too large");
  EXPECT_TRUE(namesIn(d.path()).empty()) << testing::PrintToString(namesIn(d.path()));
  // Adding a colour layer to a store.
  ASSERT_EQ(runLimited({"build", olindaDem(), "-o", "s.tcs", "--quiet", "--tile-size", "32"}, d.path()).rc, 0);
  r = runLimited({"build", "--color", landsat(), "-o", "s.tcs", "--color-name", "l7"}, d.path(), 600000);
  expectOneLineError(r, "File too large");
  EXPECT_TRUE(leftovers(d / "s.tcs/color").empty());
  EXPECT_FALSE(fs::exists(d / "s.tcs/color/l7.tcs"));
  EXPECT_TRUE(leftovers(d.path()).empty());
}

// --- defect 12: interrupts --------------------------------------------------------------------

namespace {

/// Waits (up to 120 s) until a name starting with `prefix` appears in dir.
bool waitForName(const std::string& dir, const std::string& prefix) {
  for (int i = 0; i < 12000; ++i) {
    for (const std::string& n : namesIn(dir))
      if (n.rfind(prefix, 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

}  // namespace

TEST(HostileFiles, SignalsDuringABuildRemoveItsWorkingDirectories) {
  for (const int sig : {SIGHUP, SIGINT, SIGTERM}) {
    tc::test::TempDir d;
    // Heights: a synthetic source large enough to take a while.
    tc::test::Child c = tc::test::spawnTerracast({"build", "synthetic:fractal:6000x6000", "-o", "big.tcs"}, d.path());
    ASSERT_TRUE(waitForName(d.path(), "big.tcs.partial-"));
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    ::kill(c.pid, sig);
    Finished r = tc::test::finish(c);
    expectOneLineError(r, "build interrupted");
    EXPECT_TRUE(namesIn(d.path()).empty()) << strsignal(sig) << ": " << testing::PrintToString(namesIn(d.path()));
    // The colour layer (the Blue Marble, 4096 x 2048, built before the heights).
    c = tc::test::spawnTerracast({"build", tc::test::dataDir() + "/etopo5.tif", "-o", "e.tcs", "--color",
                                  tc::test::dataDir() + "/earth-blue-marble.jpg", "--color-extent", "-180,-90,180,90",
                                  "--color-name", "bm", "--color-tile-size", "256"},
                                 d.path());
    ASSERT_TRUE(waitForName(d.path(), "e.tcs.color-partial-"));
    ::kill(c.pid, sig);
    r = tc::test::finish(c);
    expectOneLineError(r, "build interrupted");
    EXPECT_TRUE(namesIn(d.path()).empty()) << strsignal(sig) << ": " << testing::PrintToString(namesIn(d.path()));
  }
}

TEST(HostileFiles, APartialDirectoryNeverOpensAsAStore) {
  tc::test::TempDir d;
  // What a build killed just before its final rename leaves: every file, under the partial name.
  ASSERT_EQ(
      runLimited({"build", olindaDem(), "-o", "s.tcs", "--quiet", "--color", landsat(), "--color-name", "l7"}, d.path())
          .rc,
      0);
  fs::rename(d / "s.tcs", d / "s.tcs.partial-4242");
  Finished r = runLimited({"info", "s.tcs.partial-4242"}, d.path());
  expectOneLineError(r, "s.tcs.partial-4242: is an unfinished build");
  r = runLimited({"info", "s.tcs.partial-4242/color/l7.tcs"}, d.path());
  expectOneLineError(r, "is an unfinished build");
  // ... and a colour layer's working directory, complete.
  fs::create_directory(d / "s.tcs.color-partial-4242");
  fs::copy(d / "s.tcs.partial-4242/color/l7.tcs", d / "s.tcs.color-partial-4242/l7.tcs");
  r = runLimited({"info", "s.tcs.color-partial-4242/l7.tcs"}, d.path());
  expectOneLineError(r, "is an unfinished build");
  r = runLimited({"render", "s.tcs.partial-4242", "--camera", "-8.05,-34.9,900,0,-30", "-o", "a.png"}, d.path());
  expectOneLineError(r, "is an unfinished build");
  // A store whose name merely contains the word opens.
  fs::rename(d / "s.tcs.partial-4242", d / "partial-s.tcs");
  EXPECT_EQ(runLimited({"info", "partial-s.tcs"}, d.path()).rc, 0);
}

TEST(HostileFiles, KilledAtAnyMomentABuildLeavesACompleteStoreOrNone) {
  // SIGKILL (no handler can run) at random moments of a build with a colour layer and of a
  // --force rebuild: afterwards the destination is either absent or a complete store (the old or
  // the new one, with its colour layer), and whatever else is left never opens as a store.
  std::mt19937 rng(11);
  tc::test::TempDir d;
  const std::vector<std::string> args{"build",   olindaDem(), "-o",      "s.tcs",        "--quiet",
                                      "--force", "--color",   landsat(), "--color-name", "l7"};
  // How long one build takes here: the kills are spread over that time.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(runLimited(args, d.path()).rc, 0);
  const int buildUs = int(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  fs::remove_all(d / "s.tcs");
  int complete = 0, absent = 0;
  for (int k = 0; k < 16; ++k) {
    tc::test::Child c = tc::test::spawnTerracast(args, d.path());
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(0, buildUs)(rng)));
    ::kill(c.pid, SIGKILL);
    tc::test::finish(c);
    if (fs::exists(d / "s.tcs")) {
      ++complete;
      EXPECT_NO_THROW(tc::clipmap::Store::open(d / "s.tcs")) << k;
      EXPECT_NO_THROW(tc::clipmap::Store::open(d / "s.tcs/color/l7.tcs", tc::clipmap::Texel::Rgba8Srgb)) << k;
    } else {
      ++absent;
    }
    for (const std::string& n : namesIn(d.path()))
      if (n != "s.tcs") {
        EXPECT_THROW(tc::clipmap::Store::open(d / n), tc::Error) << n;
        for (const std::string inner : {"/color/l7.tcs", "/l7.tcs"})
          if (fs::exists(d / n + inner)) {
            EXPECT_THROW(tc::clipmap::Store::open(d / n + inner), tc::Error) << n << inner;
          }
        fs::remove_all(d / n);  // the user's clean-up of a killed build
      }
  }
  std::printf("killed builds (a build takes %.2f s here): %d left a complete store, %d none\n", buildUs / 1e6, complete,
              absent);
}
