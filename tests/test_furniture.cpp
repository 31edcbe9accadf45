// Map furniture (issue 16, app/draw/Furniture.h) laid out and painted on the CPU: the parts'
// names, positions in every notation read back through --goto's parser, the scale bar's length
// against a ground of known metres per pixel, the legend's colours against the colour map, the
// north arrow against the heading.
#include <gtest/gtest.h>

#include <GeographicLib/Geodesic.hpp>

#include <cmath>
#include <string>

#include "app/draw/Canvas.h"
#include "app/draw/Furniture.h"
#include "geo/Error.h"
#include "geo/Goto.h"
#include "layers/Colormap.h"

using namespace tc;
using draw::FurnitureLayout;
using draw::FurnitureScene;
using draw::Notation;

namespace {

/// A ground seen straight down with `mpp` metres per pixel: pixel (px, py) lies (px - cx) * mpp
/// east and (cy - py) * mpp north of (lat0, lon0) along geodesics (exact on the ellipsoid).
FurnitureScene planeScene(int w, int h, double lat0, double lon0, double mpp) {
  FurnitureScene s;
  s.width = w;
  s.height = h;
  s.ground = [=](int px, int py) -> std::optional<draw::GroundPoint> {
    const GeographicLib::Geodesic& g = GeographicLib::Geodesic::WGS84();
    double lat = 0, lon = 0, azi = 0, lat1 = 0, lon1 = 0;
    g.Direct(lat0, lon0, 0, (h / 2 - py) * mpp, lat1, lon1, azi);
    g.Direct(lat1, lon1, 90, (px - w / 2) * mpp, lat, lon, azi);
    return draw::GroundPoint{lat, lon, 100.0};
  };
  return s;
}

double geodesicM(const geo::LatLon& a, double lat, double lon) {
  double d = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.latDeg, a.lonDeg, lat, lon, d);
  return d;
}

}  // namespace

TEST(Furniture, PartsParseAndPrintBack) {
  EXPECT_EQ(draw::parseFurniture("none"), 0u);
  EXPECT_EQ(draw::parseFurniture("all"), unsigned(draw::kAllFurniture));
  EXPECT_EQ(draw::parseFurniture("north, scale"), unsigned(draw::kNorthArrow | draw::kScaleBar));
  EXPECT_EQ(draw::formatFurniture(draw::kNorthArrow | draw::kScaleBar), "scale,north");
  EXPECT_EQ(draw::formatFurniture(draw::kAllFurniture), "all");
  for (unsigned p = 0; p <= draw::kAllFurniture; ++p) EXPECT_EQ(draw::parseFurniture(draw::formatFurniture(p)), p);
  try {
    draw::parseFurniture("legend,compass");
    FAIL() << "compass is no part";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'legend,compass' is not none, all"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("('compass' is not one of them)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("legend, scale, north, readout"), std::string::npos) << e.what();
  }
  EXPECT_THROW(draw::parseNotation("degrees"), Error);
  EXPECT_EQ(draw::parseNotation("mgrs"), Notation::Mgrs);
}

TEST(Furniture, PlacemarksParseAndPrintBack) {
  const std::vector<draw::Placemark> p =
      draw::parsePlacemarks("57.7,11.97,Gothenburg, the city; -8.0084 , -34.875 ,Olinda");
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[0].text, "Gothenburg, the city");
  EXPECT_DOUBLE_EQ(p[1].lonDeg, -34.875);
  EXPECT_EQ(draw::parsePlacemarks(draw::formatPlacemarks(p)), p);
  EXPECT_TRUE(draw::parsePlacemarks("").empty());
  for (const char* bad : {"57.7", "91,0,x", "nan,0,x", "1,2e400,x", "57.7,11.97,a;5,y"}) {
    try {
      draw::parsePlacemarks(bad);
      FAIL() << bad;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("'" + std::string(bad) + "' is not LAT,LON,TEXT", 0), 0u) << e.what();
    }
  }
}

TEST(Furniture, PositionsInEveryNotationReadBackThroughGoto) {
  // Gothenburg, Olinda (south and west), across the antimeridian, beyond UTM's 84 N (UPS), the
  // south polar cap.
  const double places[][2] = {{57.7, 11.97}, {-8.0084, -34.875}, {-16.5, 179.999}, {86.2, -40.5}, {-89.5, 120}};
  for (const auto& p : places)
    for (Notation n : {Notation::Decimal, Notation::Dms, Notation::Utm, Notation::Mgrs}) {
      const std::string t = draw::formatPosition(p[0], p[1], n);
      geo::LatLon back;
      ASSERT_NO_THROW(back = geo::parseGoto(t)) << t;
      // Decimal: 1e-6 deg; DMS: 0.1"; UTM and MGRS: truncated to the metre.
      EXPECT_LT(geodesicM(back, p[0], p[1]), n == Notation::Dms ? 3.1 : 1.5) << draw::toString(n) << " " << t;
    }
  EXPECT_EQ(draw::formatPosition(57.7, 11.97, Notation::Decimal), "57.700000°N 11.970000°E");
  EXPECT_EQ(draw::formatPosition(57.7, 11.97, Notation::Dms), "57°42'00.0\"N 011°58'12.0\"E");
  EXPECT_EQ(draw::formatPosition(57.7, 11.97, Notation::Utm).substr(0, 4), "32N ");
  EXPECT_EQ(draw::formatPosition(57.7, 11.97, Notation::Mgrs).substr(0, 3), "32V");  // zone and band
}

TEST(Furniture, ScaleBarIsARoundLengthAtTheCentresMetresPerPixel) {
  for (double mpp : {0.1, 3.7, 30.0, 912.5, 25000.0}) {
    FurnitureScene s = planeScene(1280, 720, 57.7, 11.97, mpp);
    const FurnitureLayout l = draw::layoutFurniture(s, draw::kScaleBar, Notation::Decimal);
    EXPECT_NEAR(l.metresPerPixel, mpp, 1e-6 * mpp);
    // 1, 2 or 5 times a power of ten, the longest within a fifth of the width.
    const double p = std::pow(10.0, std::floor(std::log10(l.scaleBarM) + 1e-9)), m = l.scaleBarM / p;
    EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9) << l.scaleBarM;
    EXPECT_LE(l.scaleBarPx, 0.2 * 1280 + 1e-9);
    EXPECT_GT(l.scaleBarPx, 0.2 * 1280 / 2.5);
    EXPECT_NEAR(l.scaleBarPx * mpp, l.scaleBarM, 1e-6 * l.scaleBarM);
    // Painted: the bar's white frame spans scaleBarPx + 2 columns on the bar's middle row.
    draw::Canvas cv(1280, 720, std::vector<uint8_t>(size_t(1280) * 720 * 4, 0));
    draw::paintFurniture(l, cv);
    int first = -1, last = -1, y = -1;
    for (const draw::FurnitureItem& it : l.items)  // the first rect after the panel: the frame
      if (it.kind == draw::FurnitureItem::Rect && it.colour == draw::Rgb{255, 255, 255} && y < 0)
        y = int(std::lround((it.y0 + it.y1) / 2));
    ASSERT_GE(y, 0);
    for (int x = 0; x < 1280; ++x) {
      const uint8_t* px = &cv.pixels()[(size_t(y) * 1280 + size_t(x)) * 4];
      if (px[0] == 255 && px[1] == 255 && px[2] == 255) {
        if (first < 0) first = x;
        last = x;
      }
    }
    EXPECT_NEAR(last - first + 1, l.scaleBarPx + 2, 1.01) << mpp;
  }
  // The label names the length: "2 km" for 10 m a pixel on 1280 columns (256 px -> 2560 m -> 2 km).
  const FurnitureLayout l = draw::layoutFurniture(planeScene(1280, 720, 0, 0, 10), draw::kScaleBar, Notation::Decimal);
  EXPECT_DOUBLE_EQ(l.scaleBarM, 2000);
  bool label = false;
  for (const draw::FurnitureItem& it : l.items) label |= it.kind == draw::FurnitureItem::Text && it.text == "2 km";
  EXPECT_TRUE(label);
  // Sky at the centre: no bar.
  FurnitureScene sky = planeScene(1280, 720, 0, 0, 10);
  sky.ground = [](int, int) { return std::optional<draw::GroundPoint>(); };
  const FurnitureLayout none = draw::layoutFurniture(sky, draw::kScaleBar | draw::kReadout, Notation::Decimal);
  EXPECT_TRUE(std::isnan(none.metresPerPixel));
  EXPECT_EQ(none.readout.substr(0, 11), "centre: sky");
}

TEST(Furniture, LegendRowsAreTheColourMapsColours) {
  const layers::Colormap cm = layers::resolveColormap("default", 160).fitted(std::nullopt, -20, 160);
  FurnitureScene s = planeScene(1280, 720, 57.7, 11.97, 10);
  s.colormap = &cm;
  s.legendLoM = -20;
  s.legendHiM = 160;
  const FurnitureLayout l = draw::layoutFurniture(s, draw::kLegend, Notation::Decimal);
  ASSERT_GT(l.legendY1 - l.legendY0, 100);
  draw::Canvas cv(1280, 720, std::vector<uint8_t>(size_t(1280) * 720 * 4, 0));
  draw::paintFurniture(l, cv);
  const int x = (l.legendX0 + l.legendX1) / 2;
  for (double v : {-20.0, -5.0, 0.0, 0.5, 40.0, 100.0, 159.0, 160.0}) {
    const int y = l.legendY0 + int(std::lround((160 - v) / 180 * (l.legendY1 - l.legendY0 - 1)));
    const double vAtRow = 160 - 180 * double(y - l.legendY0) / double(l.legendY1 - l.legendY0 - 1);
    const layers::Rgb c = cm.linearAt(vAtRow);
    const uint8_t* px = &cv.pixels()[(size_t(y) * 1280 + size_t(x)) * 4];
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(double(px[k]), std::round(double(layers::linearToSrgb(c[size_t(k)])) * 255), 1)
          << v << " m, channel " << k;
  }
  // Water blue at the bottom, land above 0 m: the hinge is where the colour map has it.
  const uint8_t* bottom = &cv.pixels()[(size_t(l.legendY1 - 1) * 1280 + size_t(x)) * 4];
  EXPECT_GT(bottom[2], bottom[0]);
  // The tick labels are the round heights, in metres under the title.
  bool title = false, zero = false, hundred = false;
  for (const draw::FurnitureItem& it : l.items) {
    title |= it.text == "height (m)";
    zero |= it.text == "0";
    hundred |= it.text == "100";
  }
  EXPECT_TRUE(title && zero && hundred);
  // Without a colour map (imagery), no legend.
  s.colormap = nullptr;
  EXPECT_TRUE(draw::layoutFurniture(s, draw::kLegend, Notation::Decimal).items.empty());
}

TEST(Furniture, NorthArrowTurnsAgainstTheHeading) {
  // The red half of the needle points to north: up when looking north, left when looking east.
  const struct {
    double heading, dx, dy;
  } cases[] = {{0, 0, -1}, {90, -1, 0}, {180, 0, 1}, {270, 1, 0}, {-45, 0.7071, -0.7071}};
  for (const auto& c : cases) {
    FurnitureScene s = planeScene(640, 480, 0, 0, 10);
    s.headingDeg = c.heading;
    const FurnitureLayout l = draw::layoutFurniture(s, draw::kNorthArrow, Notation::Decimal);
    EXPECT_DOUBLE_EQ(l.northDeg, -c.heading);
    draw::Canvas cv(640, 480, std::vector<uint8_t>(size_t(640) * 480 * 4, 0));
    draw::paintFurniture(l, cv);
    double sx = 0, sy = 0, n = 0, wx = 0, wy = 0, wn = 0;
    for (int y = 0; y < 480; ++y)
      for (int x = 0; x < 640; ++x) {
        const uint8_t* p = &cv.pixels()[(size_t(y) * 640 + size_t(x)) * 4];
        if (p[0] > 150 && p[1] < 80) sx += x, sy += y, ++n;                  // the red half
        if (p[0] > 200 && p[1] > 200 && p[2] > 200) wx += x, wy += y, ++wn;  // the white half (and the N)
      }
    ASSERT_GT(n, 20);
    // From the white half's centre towards the red's: north.
    const double dx = sx / n - wx / wn, dy = sy / n - wy / wn, len = std::hypot(dx, dy);
    EXPECT_NEAR(dx / len, c.dx, 0.2) << c.heading;
    EXPECT_NEAR(dy / len, c.dy, 0.2) << c.heading;
  }
}

TEST(Furniture, ReadoutNamesThePlaceGroundCameraAndHeading) {
  FurnitureScene s = planeScene(1280, 720, 57.7, 11.97, 10);
  s.headingDeg = 359.7;
  s.cameraAboveGroundM = 5131.4;
  const FurnitureLayout l = draw::layoutFurniture(s, draw::kReadout, Notation::Dms);
  EXPECT_EQ(l.readout, "centre 57°42'00.0\"N 011°58'12.0\"E  ground 100 m\ncamera 5131 m above ground  heading 000°");
  s.cameraAboveGroundM = 10288387;
  s.headingDeg = -90;
  s.readoutAt = std::make_pair(640, 360);
  s.readoutLabel = "cursor";
  EXPECT_EQ(draw::layoutFurniture(s, draw::kReadout, Notation::Decimal).readout,
            "cursor 57.700000°N 11.970000°E  ground 100 m\ncamera 10288 km above ground  heading 270°");
}

TEST(Furniture, PlacemarkLabelsAreDeclutteredInTheOrderGiven) {
  // Three places on a plane seen straight down, the first two 3 px apart: the first keeps its
  // label, the second shows its marker only, the third (60 px below) its label.
  FurnitureScene s = planeScene(640, 480, 0, 0, 10);
  const std::pair<int, int> at[] = {{300, 200}, {303, 201}, {300, 260}};
  for (int k = 0; k < 3; ++k) {
    const draw::GroundPoint g = *s.ground(at[k].first, at[k].second);
    s.placemarks.push_back({g.latDeg, g.lonDeg, "place " + std::to_string(k)});
  }
  s.project = [&](const draw::Placemark& p) -> std::optional<std::pair<double, double>> {
    for (int k = 0; k < 3; ++k)
      if (p.text == "place " + std::to_string(k)) return std::make_pair(at[k].first + 0.5, at[k].second + 0.5);
    return std::nullopt;
  };
  const FurnitureLayout l = draw::layoutFurniture(s, 0, Notation::Decimal);
  ASSERT_EQ(l.placemarks.size(), 3u);
  for (const auto& p : l.placemarks) EXPECT_TRUE(p.onImage && p.seen);
  EXPECT_TRUE(l.placemarks[0].labelled);
  EXPECT_FALSE(l.placemarks[1].labelled);
  EXPECT_TRUE(l.placemarks[2].labelled);
  // A place whose pixel sees other ground (a ridge in front: here the plane 1 km off) is hidden.
  s.placemarks = {{0.05, 0.05, "behind"}};
  s.project = [](const draw::Placemark&) { return std::make_optional(std::make_pair(320.5, 240.5)); };
  const FurnitureLayout hidden = draw::layoutFurniture(s, 0, Notation::Decimal);
  EXPECT_TRUE(hidden.placemarks[0].onImage);
  EXPECT_FALSE(hidden.placemarks[0].seen);
}
