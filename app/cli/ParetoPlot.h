#pragma once
// A labelled scatter / Pareto plot (frame time against an error, one colour per series) drawn on
// the CPU into an RGBA8 image and written as a PNG: axes with nice ticks, grid, legend, point
// labels and the Pareto front. Text comes from Dear ImGui's built-in font atlas, rasterised on the
// CPU (no OpenGL context, no ImGui context). Every function may be called from any thread.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace tc::cli {

struct PlotPoint {
  double x = 0, y = 0;     ///< data coordinates (x: frame time ms, y: an error)
  int series = 0;          ///< index into PlotSpec::series (colour + legend entry)
  std::string label;       ///< drawn next to the point when non-empty (e.g. "default", "exact")
  bool highlight = false;  ///< drawn larger with a black ring (the default setting)
};

struct PlotSpec {
  std::string title, xLabel, yLabel;
  std::vector<std::string> series;  ///< legend names, one colour each (seriesColour)
  std::vector<PlotPoint> points;    ///< non-finite points are skipped
  /// Log axes: points with x <= 0 / y <= 0 are clamped to the axis minimum, not dropped.
  bool logX = false, logY = false;
  bool drawFront = true;           ///< the Pareto front (minimise x and y) over all points, as a staircase
  /// A line plot: each series' points joined in their order (a non-finite point breaks the line),
  /// markers only for highlighted points (an elevation profile).
  bool connect = false;
  int width = 1280, height = 800;  ///< pixels, 1..16384 each
  /// Fixed axis ends in data units; unset: from the data with ~5 % padding (log: whole or half
  /// decades). An unusable value (min >= max, or <= 0 on a log axis) falls back to the automatic one.
  std::optional<double> xMin, xMax, yMin, yMax;
};

/// Indices of the points on the Pareto front (no other point has x <= and y <= with one strictly
/// <), sorted by x ascending (then by index). Ties: identical points both kept. Non-finite skipped.
std::vector<size_t> paretoFront(const std::vector<PlotPoint>& points);

/// Where renderPlot puts the data: the axis ranges and the plot rectangle, in continuous pixel
/// coordinates (pixel (i, j) covers [i, i+1) x [j, j+1), row 0 at the top).
struct PlotMapping {
  double xMin = 0, xMax = 1, yMin = 0, yMax = 1;  ///< axis ends in data units (> 0 on a log axis)
  bool logX = false, logY = false;
  int left = 0, top = 0, right = 1, bottom = 1;  ///< plot rectangle: xMin at left, yMax at top
  int titleBottom = 0;                           ///< rows [0, titleBottom) hold the title and nothing else
  /// Column / row of a data value (log axes: values <= 0 land on the axis minimum).
  double pixelX(double x) const;
  double pixelY(double y) const;
};

/// The mapping renderPlot(spec) uses (ranges, margins from the tick labels' widths).
PlotMapping plotMapping(const PlotSpec& spec);

struct AxisTick {
  double value = 0;   ///< data units
  std::string label;  ///< empty: an unlabelled minor tick (log axes: 3, 4, 6..9 × 10^k)
};
/// The ticks of an axis from lo to hi (lo < hi; log: lo > 0): 1/2/5 × 10^k steps, 4 to 9 of
/// them, on a linear axis; decades with 2 and 5 labelled when the axis spans at most ~3 decades,
/// else every decade (or every n-th), on a log axis.
std::vector<AxisTick> axisTicks(double lo, double hi, bool log);

/// sRGB colour of series i (Okabe–Ito palette, colour-blind friendly; wraps after 7).
std::array<unsigned char, 3> seriesColour(int series);

/// Draws the plot into width*height*4 bytes, row 0 at the top, sRGB, opaque white background.
/// Throws tc::Error for a size outside 1..16384.
std::vector<unsigned char> renderPlot(const PlotSpec& spec);

/// renderPlot, then PNG through OpenImageIO, written atomically; throws tc::Error naming the file.
void writePlotPng(const std::string& path, const PlotSpec& spec);

}  // namespace tc::cli
