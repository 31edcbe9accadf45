// GMT colour tables: parsing (continuous, discrete, categorical, HSV, B/F, hinge, normalised
// master tables and their RANGE), evaluation in the table's colour space, and clear one-line
// errors for malformed files. Reads Debian gmt-common's tables from data/cpt/ (fetch_data.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "geo/Error.h"
#include "layers/Colormap.h"
#include "tests/TestSupport.h"

using namespace tc;
using layers::Colormap;

namespace {

std::string write(const test::TempDir& d, const std::string& name, const std::string& text) {
  const std::string p = d / name;
  std::ofstream(p) << text;
  return p;
}

/// sRGB 8-bit of a linear colour, as the shader writes it.
std::array<int, 3> srgb8(const layers::Rgb& lin) {
  return {int(std::lround(layers::linearToSrgb(lin[0]) * 255)), int(std::lround(layers::linearToSrgb(lin[1]) * 255)),
          int(std::lround(layers::linearToSrgb(lin[2]) * 255))};
}

std::string errorOf(const std::string& path) {
  try {
    layers::loadCpt(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Colormap, ContinuousSlicesInterpolateInSrgbValuesAsGmtDoes) {
  test::TempDir d;
  const Colormap m =
      layers::loadCpt(write(d, "c.cpt", "# COLOR_MODEL = RGB\n0 0/0/0 100 200/100/0\n100 red 200 blue\n"));
  ASSERT_EQ(m.slices.size(), 2u);
  EXPECT_FALSE(m.normalised);
  EXPECT_EQ(srgb8(m.linearAt(0)), (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(srgb8(m.linearAt(50)), (std::array<int, 3>{100, 50, 0}));  // halfway in sRGB values
  EXPECT_EQ(srgb8(m.linearAt(150)), (std::array<int, 3>{128, 0, 128}));
  EXPECT_EQ(srgb8(m.linearAt(-5)), (std::array<int, 3>{0, 0, 0}));     // below: the first colour (no B)
  EXPECT_EQ(srgb8(m.linearAt(500)), (std::array<int, 3>{0, 0, 255}));  // above: the last (no F)
}

TEST(Colormap, DiscreteCategoricalBackgroundForegroundAndThreeNumberColours) {
  test::TempDir d;
  const Colormap disc = layers::loadCpt(
      write(d, "d.cpt", "0 10 20 30 50 10 20 30\n50 white 80 white ; a label\nB black\nF 255 0 0\nN gray\n"));
  EXPECT_EQ(srgb8(disc.linearAt(10)), (std::array<int, 3>{10, 20, 30}));
  EXPECT_EQ(srgb8(disc.linearAt(49.9)), (std::array<int, 3>{10, 20, 30}));
  EXPECT_EQ(srgb8(disc.linearAt(50)), (std::array<int, 3>{255, 255, 255}));  // z0 <= z < z1
  EXPECT_EQ(srgb8(disc.linearAt(-1)), (std::array<int, 3>{0, 0, 0}));
  EXPECT_EQ(srgb8(disc.linearAt(81)), (std::array<int, 3>{255, 0, 0}));
  const Colormap cat = layers::loadCpt(write(d, "k.cpt", "0 green\n1 #0000ff\n2 gray50\n"));
  EXPECT_EQ(srgb8(cat.linearAt(1.2)), (std::array<int, 3>{0, 0, 255}));
  EXPECT_EQ(srgb8(cat.linearAt(2.5)), (std::array<int, 3>{127, 127, 127}));  // X11 gray50
}

TEST(Colormap, HsvTablesInterpolateHue) {
  test::TempDir d;
  const Colormap m = layers::loadCpt(write(d, "h.cpt", "# COLOR_MODEL = hsv\n0 0-1-1 1 240-1-1\n"));
  EXPECT_EQ(m.model, layers::ColorModel::Hsv);
  EXPECT_EQ(srgb8(m.linearAt(0)), (std::array<int, 3>{255, 0, 0}));
  EXPECT_EQ(srgb8(m.linearAt(0.5)), (std::array<int, 3>{0, 255, 0}));  // hue 120, not a red-blue mix
  EXPECT_EQ(srgb8(m.linearAt(1)), (std::array<int, 3>{0, 0, 255}));
}

TEST(Colormap, HardHingeMasterTablesKeepSeaLevelAtZeroWhenStretched) {
  const std::string globe = std::string(TC_DATA_DIR) + "/cpt/gmt/globe.cpt";
  const Colormap g = layers::loadCpt(globe);
  EXPECT_TRUE(g.normalised);
  EXPECT_TRUE(g.hardHinge);
  ASSERT_TRUE(g.range);
  EXPECT_EQ(g.range->first, -10000);
  EXPECT_EQ(g.range->second, 10000);
  // The data's range by default (as grdimage), each side of the hinge on its own.
  const Colormap byData = g.fitted(std::nullopt, -10376, 7833);
  EXPECT_DOUBLE_EQ(byData.slices.front().z0, -10376);
  EXPECT_DOUBLE_EQ(byData.slices.back().z1, 7833);
  EXPECT_EQ(srgb8(byData.linearAt(7833 / 2.0)), srgb8(g.linearAt(0.5)));
  EXPECT_EQ(srgb8(byData.linearAt(-10376 / 2.0)), srgb8(g.linearAt(-0.5)));
  const Colormap asym = g.fitted(std::pair{-4000.0, 2000.0}, 0, 0);
  EXPECT_DOUBLE_EQ(asym.slices.front().z0, -4000);
  EXPECT_DOUBLE_EQ(asym.slices.back().z1, 2000);
  // The colours just below and above 0 m are the table's own sea and land colours there.
  EXPECT_EQ(srgb8(asym.linearAt(-1e-6)), srgb8(g.linearAt(-1e-9)));
  EXPECT_EQ(srgb8(asym.linearAt(0)), srgb8(g.linearAt(0)));
  EXPECT_EQ(srgb8(asym.linearAt(1000)), srgb8(g.linearAt(0.5)));
  EXPECT_EQ(srgb8(asym.linearAt(-2000)), srgb8(g.linearAt(-0.5)));
  // A range entirely above sea level uses the land half only.
  const Colormap land = g.fitted(std::pair{0.0, 160.0}, 0, 0);
  EXPECT_DOUBLE_EQ(land.slices.front().z0, 0);
  EXPECT_EQ(srgb8(land.linearAt(80)), srgb8(g.linearAt(0.5)));
}

TEST(Colormap, HardHingeTableFittedBelowSeaLevelUsesTheSeaHalfOnly) {
  // A range entirely below 0 m (a bathymetry-only grid): the table's sea half stretched over it,
  // its 0 at the range's top, its deepest colour at the range's bottom; no land slice is left.
  const Colormap g = layers::loadCpt(std::string(TC_DATA_DIR) + "/cpt/gmt/globe.cpt");
  ASSERT_TRUE(g.hardHinge);
  const double lo = -6000, hi = -1000;
  const Colormap sea = g.fitted(std::pair{lo, hi}, 0, 0);
  ASSERT_FALSE(sea.slices.empty());
  EXPECT_DOUBLE_EQ(sea.slices.front().z0, lo);
  EXPECT_DOUBLE_EQ(sea.slices.back().z1, hi);
  for (const layers::ColorSlice& sl : sea.slices) {
    EXPECT_GE(sl.z0, lo);
    EXPECT_LE(sl.z1, hi);
  }
  // Table z (normalised, -1 .. 0) maps linearly onto lo .. hi: hi - z * (hi - lo).
  for (const double z : {-0.975, -0.725, -0.475, -0.225, -0.025}) {  // inside its slices
    SCOPED_TRACE(z);
    EXPECT_EQ(srgb8(sea.linearAt(hi + z * (hi - lo))), srgb8(g.linearAt(z)));
  }
  // The deep end is darker than the shallow end (globe's sea goes from navy to light blue).
  const auto deep = srgb8(sea.linearAt(lo + 1)), shallow = srgb8(sea.linearAt(hi - 1));
  EXPECT_LT(deep[0] + deep[1] + deep[2], shallow[0] + shallow[1] + shallow[2]);
}

TEST(Colormap, EveryDebianGmtTableParses) {
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(TC_DATA_DIR) + "/cpt")) {
    if (e.path().extension() != ".cpt") continue;
    SCOPED_TRACE(e.path().string());
    const Colormap m = layers::loadCpt(e.path().string());
    EXPECT_FALSE(m.slices.empty());
    ++n;
  }
  EXPECT_GE(n, 100);
}

TEST(Colormap, NamesResolveThroughTheSearchPath) {
  EXPECT_EQ(layers::resolveColormap("default", 9000).name, "default");
  EXPECT_EQ(layers::resolveColormap("etopo1", 9000).name, "etopo1");
  EXPECT_EQ(layers::resolveColormap("relief.cpt", 9000).name, "relief");
  try {
    layers::resolveColormap("no-such-table", 9000);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no colour table 'no-such-table'"), std::string::npos) << e.what();
  }
}

TEST(Colormap, MalformedTablesGiveOneLineNamingFileAndLine) {
  test::TempDir d;
  struct Case {
    const char* text;
    const char* want;
  };
  const Case cases[] = {
      {"0 red 10 notacolour\n", "line 1: unknown colour name 'notacolour'"},
      {"# c\n0 red 10\n", "line 2: expected 'z0 colour z1 colour'"},
      {"0 red ten blue\n", "line 1: 'ten' is not a height"},
      {"10 red 0 blue\n", "line 1: the slice's upper height is not above its lower one"},
      {"0 300/0/0 10 blue\n", "line 1: colour component 300"},
      {"0 red 10 blue\n5 red 20 blue\n", "slices overlap"},
      {"# only comments\n", "no colour slices"},
      {"0 p200/16 10 blue\n", "line 1: pattern fills are not supported"},
      {"0 10/20/30/40 10 blue\n", "line 1: CMYK colours are not supported"},
      {"# COLOR_MODEL = CMYK\n", "line 1: COLOR_MODEL CMYK is not supported"},
      {"0 red\n1 red 2 blue\n", "mixes categorical keys with slices"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string p = write(d, "bad" + std::to_string(i++) + ".cpt", c.text);
    const std::string e = errorOf(p);
    EXPECT_NE(e.find(p + ": "), std::string::npos) << e;
    EXPECT_NE(e.find(c.want), std::string::npos) << "got: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  EXPECT_NE(errorOf(d / "missing.cpt").find("missing.cpt: no such colour table"), std::string::npos);
}
