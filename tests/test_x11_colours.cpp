// Issue 11 #14: colour tables take every X11 colour name (X.Org's rgb.txt, compiled in), with
// X11's exact values, in any case and with or without spaces.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>

#include "layers/Colormap.h"
#include "layers/X11Colours.h"
#include "tests/TestSupport.h"

using namespace tc;

namespace {
using Rgb8 = std::array<int, 3>;

// Names GMT's own tables do not use, which the old short table lacked, with rgb.txt's values.
struct Named {
  const char* name;
  Rgb8 rgb;
};
constexpr Named kBeyondGmt[] = {{"seagreen", {46, 139, 87}},
                                {"khaki", {240, 230, 140}},
                                {"sienna", {160, 82, 45}},
                                {"skyblue", {135, 206, 235}},
                                {"tomato", {255, 99, 71}}};

Rgb8 srgb8(const layers::Rgb& lin) {
  return {int(std::lround(layers::linearToSrgb(lin[0]) * 255)), int(std::lround(layers::linearToSrgb(lin[1]) * 255)),
          int(std::lround(layers::linearToSrgb(lin[2]) * 255))};
}
}  // namespace

TEST(X11Colours, NamesBeyondGmtsTablesHaveTheirX11Values) {
  for (const Named& n : kBeyondGmt) {
    SCOPED_TRACE(n.name);
    const auto c = layers::x11Colour(n.name);
    ASSERT_TRUE(c.has_value());
    EXPECT_EQ(*c, n.rgb);
  }
}

TEST(X11Colours, CaseAndSpacesDoNotMatter) {
  EXPECT_EQ(layers::x11Colour("sea green"), (Rgb8{46, 139, 87}));
  EXPECT_EQ(layers::x11Colour("SeaGreen"), (Rgb8{46, 139, 87}));
  EXPECT_EQ(layers::x11Colour("Sky Blue"), (Rgb8{135, 206, 235}));
  EXPECT_EQ(layers::x11Colour("LightGoldenrodYellow"), (Rgb8{250, 250, 210}));
  EXPECT_EQ(layers::x11Colour("grey50"), (Rgb8{127, 127, 127}));
  EXPECT_EQ(layers::x11Colour("gray100"), (Rgb8{255, 255, 255}));
  EXPECT_FALSE(layers::x11Colour("notacolour").has_value());
  EXPECT_FALSE(layers::x11Colour("gray101").has_value());
  EXPECT_FALSE(layers::x11Colour("").has_value());
}

// The same names in a GMT table: a categorical table of the five, read back in sRGB.
TEST(X11Colours, ColourTablesAcceptThem) {
  test::TempDir d;
  const std::string p = d / "x11.cpt";
  {
    std::ofstream f(p);
    for (int i = 0; i < 5; ++i) f << i << " " << kBeyondGmt[i].name << "\n";
  }
  const layers::Colormap m = layers::loadCpt(p);
  for (int i = 0; i < 5; ++i) {
    SCOPED_TRACE(kBeyondGmt[i].name);
    EXPECT_EQ(srgb8(m.linearAt(i + 0.5)), kBeyondGmt[i].rgb);
  }
}
