// Issue 11, the writing side of the commands that render (llvmpipe): on a full disk (a file-size
// limit in the child, writes fail with EFBIG) PNG, EXR, flight frames and bench CSV/JSON fail
// with exit 1 naming the file and leave no file behind; a valid frame pattern writes every frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/HostileSupport.h"
#include "tests/TestSupport.h"

namespace fs = std::filesystem;
using tc::test::Finished;
using tc::test::namesIn;
using tc::test::runLimited;

namespace {

std::string olindaStore() { return tc::test::storeDir() + "/olinda.tcs"; }
const std::vector<std::string> kCamera = {"--camera", "-8.07,-34.9,600,20,-12", "--size", "160x120"};
const std::string kFlight = "0,-8.07,-34.9,600,20,-12,0\n1,-8.0,-34.87,300,45,-8,0\n";

std::vector<std::string> cat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

void expectDiskFull(const Finished& r, const std::string& file) {
  EXPECT_EQ(r.rc, 1) << "signal " << r.signal << ": " << r.err;
  EXPECT_EQ(tc::test::lineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(file + ": write failed: File too large"), std::string::npos) << r.err;
}

}  // namespace

TEST(HostileFilesGpu, AFullDiskLeavesNoImage) {
  tc::test::TempDir d;
  // The 160 x 120 PNG is some tens of KB; 2000 bytes is not enough for it.
  Finished r = runLimited(cat({"render", olindaStore(), "-o", "a.png"}, kCamera), d.path(), 2000);
  expectDiskFull(r, "a.png");
  EXPECT_TRUE(namesIn(d.path()).empty()) << testing::PrintToString(namesIn(d.path()));
  r = runLimited(cat({"render", olindaStore(), "--exr", "a.exr"}, kCamera), d.path(), 2000);
  expectDiskFull(r, "a.exr");
  EXPECT_TRUE(namesIn(d.path()).empty()) << testing::PrintToString(namesIn(d.path()));
  // Without the limit: the image, the sidecar, nothing else.
  r = runLimited(cat({"render", olindaStore(), "-o", "a.png", "--sidecar", "--quiet"}, kCamera), d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(namesIn(d.path()), (std::vector<std::string>{"a.png", "a.png.json"}));
  EXPECT_GT(fs::file_size(d / "a.png"), 2000u);
}

TEST(HostileFilesGpu, AFullDiskStopsAFlightWithoutEmptyFrames) {
  tc::test::TempDir d;
  std::ofstream(d / "f.csv") << kFlight;
  const Finished r = runLimited(
      {"render", olindaStore(), "--flight", "f.csv", "--step", "0.5", "--size", "160x120", "-o", "f_%03d.png"},
      d.path(), 2000);
  expectDiskFull(r, "f_000.png");
  EXPECT_EQ(namesIn(d.path()), std::vector<std::string>{"f.csv"});
}

TEST(HostileFilesGpu, AFlightPatternWritesEveryFrame) {
  tc::test::TempDir d;
  std::ofstream(d / "f.csv") << kFlight;
  Finished r = runLimited(
      {"render", olindaStore(), "--flight", "f.csv", "--step", "0.5", "--size", "32x24", "-o", "f_%03d.png", "--quiet"},
      d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(namesIn(d.path()), (std::vector<std::string>{"f.csv", "f_000.png", "f_001.png", "f_002.png"}));
  r = runLimited(
      {"render", olindaStore(), "--flight", "f.csv", "--step", "0.5", "--size", "32x24", "-o", "g%d.png", "--quiet"},
      d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "g0.png") && fs::exists(d / "g2.png"));
  r = runLimited(
      {"render", olindaStore(), "--flight", "f.csv", "--step", "0.5", "--size", "32x24", "-o", "frames", "--quiet"},
      d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(namesIn(d / "frames"), (std::vector<std::string>{"frame_00000.png", "frame_00001.png", "frame_00002.png"}));
}

TEST(HostileFilesGpu, AFullDiskLeavesNoBenchOutput) {
  tc::test::TempDir d;
  std::ofstream(d / "f.csv") << kFlight;
  const std::vector<std::string> bench = {"bench",  olindaStore(), "--flight", "f.csv", "--sizes", "32x24",
                                          "--step", "0.5",         "--warmup", "1",     "--quiet"};
  // The CSV row is some 300 bytes: past a 100-byte limit.
  Finished r = runLimited(cat(bench, {"--csv", "b.csv"}), d.path(), 100);
  expectDiskFull(r, "b.csv");
  r = runLimited(cat(bench, {"--json", "b.json"}), d.path(), 100);
  expectDiskFull(r, "b.json");
  r = runLimited(cat(bench, {"--frames-csv", "fr.csv"}), d.path(), 100);
  expectDiskFull(r, "fr.csv");
  EXPECT_EQ(namesIn(d.path()), std::vector<std::string>{"f.csv"});
  r = runLimited(cat(bench, {"--csv", "b.csv", "--json", "b.json"}), d.path());
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(namesIn(d.path()), (std::vector<std::string>{"b.csv", "b.json", "f.csv"}));
}
