// The viewshed on the GPU (issue 16) against the CPU's, cell by cell, on real terrain in both
// kinds of CRS: SRTM3 at Gothenburg (geographic, heights above the geoid) and the Olinda DEM
// (UTM 25S). The GPU walks the same patches from per-cell local frames instead of exact geodetic
// conversions; a cell may differ only where a sight line is a tie within micrometres (a target on
// a slope falling away along the line).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "app/measure/ViewshedGl.h"
#include "clipmap/Store.h"
#include "tests/GpuSupport.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {

void expectTheSame(const std::string& store, const geo::LatLon& observer, double height, double radius) {
  const clipmap::Store s = clipmap::Store::open(test::storeDir() + "/" + store);
  const measure::GroundModel ground(s);
  measure::ViewshedSpec spec;
  spec.observer = observer;
  spec.observerHeightM = height;
  spec.radiusM = radius;
  std::string renderer;
  const measure::Viewshed gl = measure::viewshedGl(ground, spec, &renderer);
  const measure::Viewshed cpu = measure::viewshed(ground, spec);
  ASSERT_EQ(gl.cells.size(), cpu.cells.size());
  int64_t differ = 0, range = 0;
  for (size_t k = 0; k < gl.cells.size(); ++k) {
    EXPECT_EQ(gl.cells[k] == measure::Viewshed::kOutOfRange, cpu.cells[k] == measure::Viewshed::kOutOfRange) << k;
    range += cpu.cells[k] != measure::Viewshed::kOutOfRange;
    differ += gl.cells[k] != cpu.cells[k];
  }
  std::printf("%s [%s]: %lld cells, %lld visible on the CPU, %lld on the GPU, %lld differ; nodes %lld / %lld\n",
              store.c_str(), renderer.c_str(), (long long)range, (long long)cpu.visible, (long long)gl.visible,
              (long long)differ, (long long)cpu.nodes, (long long)gl.nodes);
  EXPECT_GT(cpu.visible, range / 50);
  EXPECT_GT(cpu.invisible, range / 50);
  EXPECT_LE(double(differ), 0.001 * double(range));
  // The same nodes up to where a differing line stops: each sight line cut the same way.
  EXPECT_NEAR(double(gl.nodes), double(cpu.nodes), 0.002 * double(cpu.nodes));
}

}  // namespace

TEST(ViewshedGpu, AgreesWithTheCpuOnAGeographicStore) { expectTheSame("srtm3.tcs", {57.70, 11.97}, 30, 8000); }

TEST(ViewshedGpu, AgreesWithTheCpuOnAUtmStore) { expectTheSame("olinda.tcs", {-8.02, -34.90}, 10, 6000); }
