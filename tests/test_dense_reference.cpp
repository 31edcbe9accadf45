// The dense reference's ray search (issue 14): skipping what its own max pyramid proves empty
// finds the same crossing as checking every 1/16-cell sample, bit for bit, on the real stores'
// camera sets and on rays that graze the terrain, start below it, look straight down or leave
// through the box's edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "app/bench/BenchViewSet.h"
#include "app/bench/RefineQuality.h"
#include "app/reference/CpuRayCaster.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

struct Count {
  int rays = 0, hits = 0, same = 0;
};

Count compare(const bench::DenseBounds& b, const geo::Camera& cam, int stride) {
  Count c;
  for (int py = 0; py < cam.height; py += stride)
    for (int px = 0; px < cam.width; px += stride) {
      const glm::dvec3 o = cam.posGrid, d = cam.localToGridDir(cam.rayLocal(px + 0.5, py + 0.5));
      const double fast = b.crossing(o, d), slow = b.crossingMarched(o, d);
      ++c.rays;
      c.hits += slow >= 0;
      c.same += fast == slow;
      if (fast != slow) ADD_FAILURE() << "pixel " << px << "," << py << ": " << fast << " against " << slow;
    }
  return c;
}

}  // namespace

TEST(DenseReference, SkippingFindsTheMarchedCrossingBitForBit) {
  for (const char* name : {"olinda", "srtm3", "etopo5"}) {
    const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/" + name + ".tcs");
    const geo::Georef g = store.manifest().georef();
    const reference::HeightPyramid pyr(store);
    for (const bench::View& v :
         bench::loadViews(std::string(TC_SOURCE_DIR) + "/assets/bench/views_" + name + ".csv", g)) {
      SCOPED_TRACE(std::string(name) + " " + v.name);
      const bench::DenseBounds b(pyr, v.heightScale);
      EXPECT_GE(b.levels(), 2);
      const Count c = compare(b, geo::makeCamera(g, v.pose, 50, 64, 36), 1);
      EXPECT_EQ(c.same, c.rays);
      EXPECT_GT(c.hits, 0);
    }
  }
}

TEST(DenseReference, EdgeCasesOfTheSkip) {
  const clipmap::Store store = clipmap::Store::open(test::storeDir() + "/srtm3.tcs");
  const clipmap::Manifest& m = store.manifest();
  const reference::HeightPyramid pyr(store);
  const bench::DenseBounds b(pyr, 3);
  const double W = double(m.width), H = double(m.height), zTop = m.hMaxM * 3, zLow = m.hMinM * 3;
  // From 60 % of the top down to H_min at the far edge: grazing, and sure to cross.
  const double slopeX = (0.6 * zTop - zLow) / (W + 10), slopeY = (0.6 * zTop - zLow) / (H + 10);
  struct Ray {
    const char* what;
    glm::dvec3 o, d;
    bool hits;
  };
  const Ray rays[] = {
      {"straight down", {W * 0.37, H * 0.61, zTop + 100}, {0, 0, -1}, true},
      {"straight down on a level-1 corner", {512, 256, zTop + 100}, {0, 0, -1}, true},
      {"grazing, along a row", {-10, H * 0.5, zTop * 0.6}, glm::normalize(glm::dvec3(1, 0, -slopeX)), true},
      {"grazing, along a column", {W * 0.5, -10, zTop * 0.6}, glm::normalize(glm::dvec3(0, 1, -slopeY)), true},
      {"diagonal through level corners", {0.0, 0.0, zTop}, glm::normalize(glm::dvec3(1, 1, -(zTop - zLow) / std::min(W, H))), true},
      {"below the terrain", {W * 0.5, H * 0.5, zLow - 0.5}, glm::normalize(glm::dvec3(1, 0.3, 0.001)), true},
      {"up into the sky", {W * 0.5, H * 0.5, zTop + 1}, glm::normalize(glm::dvec3(1, 0.2, 0.1)), false},
      {"leaving through a corner", {W - 1, H - 1, zTop + 10}, glm::normalize(glm::dvec3(1, 1, -0.001)), false},
  };
  for (const Ray& r : rays) {
    SCOPED_TRACE(r.what);
    const double fast = b.crossing(r.o, r.d), slow = b.crossingMarched(r.o, r.d);
    EXPECT_EQ(fast, slow);
    EXPECT_EQ(slow >= 0, r.hits) << slow;
  }
}
