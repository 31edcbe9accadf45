// Pareto plots drawn on the CPU (app/cli/ParetoPlot): the front, nice ticks, where points land,
// text in the title band, degenerate data, and the PNG round trip through OpenImageIO.
// TC_PLOT_EXAMPLE=PATH also writes an example plot there, to look at.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include "app/cli/ParetoPlot.h"
#include "geo/Error.h"

using namespace tc;
using namespace tc::cli;

namespace {

std::array<unsigned char, 3> pixel(const std::vector<unsigned char>& img, const PlotSpec& s, double x, double y) {
  const size_t i = (size_t(std::floor(y)) * size_t(s.width) + size_t(std::floor(x))) * 4;
  return {img[i], img[i + 1], img[i + 2]};
}

size_t darkPixels(const std::vector<unsigned char>& img, const PlotSpec& s, int y0, int y1) {
  size_t n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < s.width; ++x) {
      const unsigned char* p = &img[(size_t(y) * size_t(s.width) + size_t(x)) * 4];
      n += p[0] < 100 && p[1] < 100 && p[2] < 100 ? 1 : 0;
    }
  return n;
}

PlotPoint pt(double x, double y, int series = 0) {
  PlotPoint p;
  p.x = x, p.y = y, p.series = series;
  return p;
}

/// A frame-time / error plot like the one the bench reports draw.
PlotSpec example() {
  PlotSpec s;
  s.title = "Refinement: frame time vs. height error";
  s.xLabel = "frame time (ms)";
  s.yLabel = "max height error (m)";
  s.series = {"steps", "refine", "lod bias"};
  s.logY = true;
  const double xs[] = {2.1, 2.9, 3.6, 4.8, 6.5, 9.0, 12.5};
  for (int i = 0; i < 7; ++i) {
    s.points.push_back(pt(xs[i], 40.0 / std::pow(1.9, i), 0));
    s.points.push_back(pt(xs[i] * 1.15 + 0.3, 55.0 / std::pow(2.3, i), 1));
    s.points.push_back(pt(xs[i] * 0.9 + 1.0, 30.0 / std::pow(1.6, i) + 0.5, 2));
  }
  s.points[7].label = "default";
  s.points[7].highlight = true;
  s.points.push_back(pt(15.0, 0.0, 1));  // exact: clamped onto the log axis minimum
  s.points.back().label = "exact";
  return s;
}

}  // namespace

TEST(ParetoFront, KeepsNonDominatedSortedByX) {
  std::vector<PlotPoint> p = {pt(4, 1),       pt(1, 5), pt(3, 4), pt(2, 3),   pt(2, 3),
                              pt(4, 2),       pt(5, 1), pt(3, 3), pt(2, 3.5), pt(std::nan(""), 0),
                              pt(0, INFINITY)};
  // (3,4), (3,3), (2,3.5): dominated by (2,3); (4,2): by (4,1); (5,1): same y, larger x than (4,1).
  EXPECT_EQ(paretoFront(p), (std::vector<size_t>{1, 3, 4, 0}));
  EXPECT_TRUE(paretoFront({}).empty());
  EXPECT_EQ(paretoFront({pt(7, 7)}), std::vector<size_t>{0});
  // Same x: only the least y; identical points both kept, in index order.
  EXPECT_EQ(paretoFront({pt(1, 2), pt(1, 1), pt(1, 1), pt(0.5, 9)}), (std::vector<size_t>{3, 1, 2}));
}

TEST(AxisTicks, NiceLinearAndLogValues) {
  auto values = [](const std::vector<AxisTick>& t, bool labelledOnly) {
    std::vector<std::string> v;
    for (const AxisTick& k : t)
      if (!labelledOnly || !k.label.empty()) v.push_back(k.label);
    return v;
  };
  EXPECT_EQ(values(axisTicks(0, 1, false), false),
            (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  EXPECT_EQ(values(axisTicks(-0.05, 1.05, false), false),
            (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
  EXPECT_EQ(values(axisTicks(3, 47, false), false), (std::vector<std::string>{"10", "20", "30", "40"}));
  EXPECT_EQ(values(axisTicks(0, 2000, false), false), (std::vector<std::string>{"0", "500", "1000", "1500", "2000"}));
  const auto lg = axisTicks(1, 1000, true);
  EXPECT_EQ(values(lg, true), (std::vector<std::string>{"1", "2", "5", "10", "20", "50", "100", "200", "500", "1000"}));
  EXPECT_EQ(lg.size(), 28u);  // 1..9 in three decades, then 1000
  EXPECT_DOUBLE_EQ(lg[1].value, 2);
  EXPECT_EQ(values(axisTicks(1e-6, 1e6, true), true),
            (std::vector<std::string>{"1e-6", "0.0001", "0.01", "1", "100", "10000", "1e6"}));  // every 2nd decade
  EXPECT_TRUE(axisTicks(1, 1, false).empty());
  EXPECT_TRUE(axisTicks(0, 1, true).empty());
}

TEST(RenderPlot, MiddlePointLandsAtTheMappingInTheSeriesColour) {
  PlotSpec s;
  s.series = {"a", "b"};
  s.points = {pt(1, 10, 1), pt(2, 20, 1), pt(3, 30, 1)};
  s.drawFront = false;
  const PlotMapping m = plotMapping(s);
  // Auto range with symmetric 5 % padding: the middle point is the centre of the plot rectangle.
  EXPECT_NEAR(m.xMin, 0.9, 1e-12);
  EXPECT_NEAR(m.xMax, 3.1, 1e-12);
  EXPECT_NEAR(m.pixelX(2), (m.left + m.right) / 2.0, 1e-9);
  EXPECT_NEAR(m.pixelY(20), (m.top + m.bottom) / 2.0, 1e-9);
  const auto img = renderPlot(s);
  ASSERT_EQ(img.size(), size_t(s.width) * size_t(s.height) * 4);
  EXPECT_EQ(pixel(img, s, m.pixelX(2), m.pixelY(20)), seriesColour(1));
  EXPECT_EQ(pixel(img, s, m.pixelX(1), m.pixelY(10)), seriesColour(1));
  EXPECT_NE(seriesColour(0), seriesColour(1));
  // Between the points: background (white or a light grid line), not a marker.
  const auto bg = pixel(img, s, m.pixelX(1.5) + 3, m.pixelY(15) + 3);
  EXPECT_GE(bg[0], 200);
  EXPECT_EQ(img[3], 255);
  EXPECT_EQ(img.back(), 255);
}

TEST(RenderPlot, FixedRangesAndHighlight) {
  PlotSpec s;
  s.width = 640, s.height = 400;
  s.xMin = 0, s.xMax = 10, s.yMin = 0, s.yMax = 100;
  s.points = {pt(5, 50, 2)};
  s.points[0].highlight = true;
  s.points[0].label = "default";
  const PlotMapping m = plotMapping(s);
  EXPECT_EQ(m.xMax, 10);
  EXPECT_EQ(m.yMax, 100);
  EXPECT_DOUBLE_EQ(m.pixelX(0), m.left);
  EXPECT_DOUBLE_EQ(m.pixelY(100), m.top);
  const auto img = renderPlot(s);
  const double x = m.pixelX(5), y = m.pixelY(50);
  EXPECT_EQ(pixel(img, s, x, y), seriesColour(2));
  // The ring: black about 4 px out from the centre at this size (radius 4.5 px, ring 1 px).
  const auto ring = pixel(img, s, x + 4, y);
  EXPECT_LT(int(ring[0]) + ring[1] + ring[2], 200);
  // The label right of the marker: dark text pixels in a band there.
  size_t dark = 0;
  for (int yy = int(y) - 6; yy < int(y) + 6; ++yy)
    for (int xx = int(x) + 6; xx < int(x) + 60; ++xx) {
      const unsigned char* p = &img[(size_t(yy) * size_t(s.width) + size_t(xx)) * 4];
      dark += p[0] < 100 && p[1] < 100 && p[2] < 100 ? 1 : 0;
    }
  EXPECT_GT(dark, 20u);
}

TEST(RenderPlot, TitleBandHasTextOnlyWithATitle) {
  PlotSpec s = example();
  const PlotMapping m = plotMapping(s);
  ASSERT_GT(m.titleBottom, 20);
  ASSERT_LT(m.titleBottom, m.top);
  EXPECT_GT(darkPixels(renderPlot(s), s, 0, m.titleBottom), 200u);
  s.title.clear();
  EXPECT_EQ(plotMapping(s).titleBottom, m.titleBottom);
  EXPECT_EQ(darkPixels(renderPlot(s), s, 0, m.titleBottom), 0u);
}

TEST(RenderPlot, LogAxesClampZeroToTheMinimum) {
  PlotSpec s;
  s.logX = s.logY = true;
  s.points = {pt(0, 0, 3), pt(-1, 5), pt(1, 1e-3), pt(100, 1), pt(std::nan(""), 1), pt(5, INFINITY)};
  const PlotMapping m = plotMapping(s);
  EXPECT_GT(m.xMin, 0);
  EXPECT_GT(m.yMin, 0);
  EXPECT_LE(m.xMin, 1);
  EXPECT_GE(m.xMax, 100);
  EXPECT_LE(m.yMin, 1e-3);
  // Whole or half decades.
  EXPECT_NEAR(std::fmod(std::log10(m.xMin) * 2 + 1000, 1), 0, 1e-9);
  EXPECT_NEAR(std::fmod(std::log10(m.yMax) * 2 + 1000, 1), 0, 1e-9);
  EXPECT_DOUBLE_EQ(m.pixelX(0), m.left);
  EXPECT_DOUBLE_EQ(m.pixelY(-3), m.bottom);
  const auto img = renderPlot(s);
  ASSERT_EQ(img.size(), size_t(s.width) * size_t(s.height) * 4);
  // (0, 0) is drawn, in the corner of the axes, not dropped.
  EXPECT_EQ(pixel(img, s, m.left + 0.5, m.bottom - 0.5), seriesColour(3));
}

TEST(RenderPlot, DegenerateDataDrawsWithoutFailing) {
  PlotSpec s;
  s.width = 320, s.height = 200;
  PlotMapping m = plotMapping(s);  // no points: 0..1
  EXPECT_EQ(m.xMin, 0);
  EXPECT_EQ(m.xMax, 1);
  EXPECT_EQ(m.yMin, 0);
  EXPECT_EQ(m.yMax, 1);
  EXPECT_LT(m.left, m.right);
  EXPECT_EQ(renderPlot(s).size(), 320u * 200u * 4u);
  s.logX = s.logY = true;
  m = plotMapping(s);
  EXPECT_EQ(m.xMin, 1);
  EXPECT_EQ(m.xMax, 10);
  EXPECT_EQ(renderPlot(s).size(), 320u * 200u * 4u);

  s = PlotSpec{};
  s.points = {pt(3, 3)};
  m = plotMapping(s);
  EXPECT_LT(m.xMin, 3);
  EXPECT_GT(m.xMax, 3);
  EXPECT_EQ(pixel(renderPlot(s), s, m.pixelX(3), m.pixelY(3)), seriesColour(0));
  s.points = {pt(0, 0), pt(0, 0), pt(0, 0)};  // all equal, at zero: front of three identical points
  m = plotMapping(s);
  EXPECT_LT(m.xMin, 0);
  EXPECT_GT(m.xMax, 0);
  EXPECT_EQ(pixel(renderPlot(s), s, m.pixelX(0), m.pixelY(0)), seriesColour(0));
  s.points = {pt(std::nan(""), 1), pt(1, -INFINITY)};  // nothing finite: as empty
  EXPECT_EQ(plotMapping(s).xMax, 1);
  EXPECT_EQ(renderPlot(s).size(), size_t(s.width) * size_t(s.height) * 4);
  // A far-away point outside fixed ranges, and a tiny image.
  s.points = {pt(1e300, -1e300), pt(0.5, 0.5)};
  s.xMin = 0, s.xMax = 1, s.yMin = 0, s.yMax = 1;
  EXPECT_EQ(renderPlot(s).size(), size_t(s.width) * size_t(s.height) * 4);
  s.width = 3, s.height = 2;
  EXPECT_EQ(renderPlot(s).size(), 3u * 2u * 4u);
  s.width = 0;
  EXPECT_THROW(renderPlot(s), Error);
}

TEST(WritePlotPng, RoundTripsThroughOiio) {
  const auto dir = std::filesystem::temp_directory_path() / ("tc_test_plot_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "plot.png").string();
  PlotSpec s = example();
  s.width = 800, s.height = 500;
  writePlotPng(path, s);
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& is = in->spec();
  EXPECT_EQ(is.width, 800);
  EXPECT_EQ(is.height, 500);
  ASSERT_EQ(is.nchannels, 4);
  std::vector<unsigned char> back(size_t(is.width) * size_t(is.height) * 4);
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, back.data())) << in->geterror();
  in->close();
  EXPECT_TRUE(back == renderPlot(s));
  std::filesystem::remove_all(dir);
}

TEST(WritePlotPng, ErrorsNameTheFile) {
  PlotSpec s;
  s.width = 64, s.height = 48;
  for (const std::string path : {"/nonexistent/dir/p.png", "/tmp/tc_test_plot.unknownext"}) {
    try {
      writePlotPng(path, s);
      ADD_FAILURE() << path << ": no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path));
  }
}

TEST(WritePlotPng, ExampleWhenAsked) {
  const char* out = std::getenv("TC_PLOT_EXAMPLE");
  if (!out) GTEST_SKIP() << "set TC_PLOT_EXAMPLE=PATH to write an example plot";
  writePlotPng(out, example());
}

// connect: each series as a line in point order, broken at a non-finite point, no markers.
TEST(RenderPlot, ConnectDrawsLinesBrokenAtGaps) {
  PlotSpec s;
  s.series = {"ground"};
  s.connect = true;
  s.drawFront = false;
  s.points = {pt(0, 0, 0), pt(1, 1, 0)};
  const PlotMapping m = plotMapping(s);
  auto img = renderPlot(s);
  EXPECT_EQ(pixel(img, s, m.pixelX(0.5), m.pixelY(0.5)), seriesColour(0));  // on the line
  EXPECT_GE(pixel(img, s, m.pixelX(0.5) + 4, m.pixelY(0.5) + 4)[0], 200);   // beside it: background
  // A gap between the two points: nothing at the middle.
  s.points = {pt(0, 0, 0), pt(0.5, std::nan(""), 0), pt(1, 1, 0)};
  img = renderPlot(s);
  EXPECT_GE(pixel(img, s, m.pixelX(0.5), m.pixelY(0.5))[0], 200);
  // No marker at a point: beside the line's end, off the line, where a marker covers it.
  const double bx = m.pixelX(1) + 1.5, by = m.pixelY(1) + 1.5;
  EXPECT_GE(pixel(img, s, bx, by)[1], 150);
  s.connect = false;
  EXPECT_LT(pixel(renderPlot(s), s, bx, by)[1], 150);
}
