#include "app/cli/ParetoPlot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <imgui.h>

#include "app/draw/Canvas.h"
#include "geo/AtomicFile.h"
#include "geo/Error.h"

namespace tc::cli {

namespace {

using Rgb = draw::Rgb;

constexpr Rgb TEXT_COLOUR{25, 25, 25};
constexpr Rgb AXIS_COLOUR{70, 70, 70};
constexpr Rgb GRID_COLOUR{220, 220, 220};
constexpr Rgb GRID_MINOR_COLOUR{240, 240, 240};
constexpr Rgb FRONT_COLOUR{80, 80, 80};
constexpr Rgb RING_COLOUR{0, 0, 0};
constexpr Rgb LEGEND_BORDER{160, 160, 160};
constexpr Rgb WHITE{255, 255, 255};

/// Okabe & Ito (2008), "Color Universal Design": distinguishable under the common colour-vision
/// deficiencies. Black is left out (the highlight ring is black); yellow last (weak on white).
constexpr std::array<Rgb, 7> PALETTE{
    {{0, 114, 178}, {230, 159, 0}, {0, 158, 115}, {213, 94, 0}, {204, 121, 167}, {86, 180, 233}, {240, 228, 66}}};

constexpr int MAX_SIZE = 16384;

using draw::Canvas;
using draw::Font;

bool finitePoint(const PlotPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

struct Range {
  double lo, hi;
};

/// From the data: linear, 5 % padding each side (all equal: ±10 % of the value, or ±1 at 0; none:
/// 0..1); log, 5 % padding in decades rounded out to half decades (none positive: 1..10).
Range autoRange(const std::vector<double>& vs, bool log) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : vs) {
    if (log && !(v > 0)) continue;
    const double t = log ? std::log10(v) : v;
    lo = std::min(lo, t), hi = std::max(hi, t);
  }
  if (log) {
    if (lo > hi) return {1, 10};
    const double pad = (hi - lo) * 0.05;
    double a = std::floor((lo - pad) * 2) / 2, b = std::ceil((hi + pad) * 2) / 2;
    if (b <= a) a -= 0.5, b += 0.5;
    a = std::max(a, -307.0), b = std::min(b, 308.0);  // pow(10, ·) stays a normal double
    return {std::pow(10.0, a), std::pow(10.0, b)};
  }
  if (lo > hi) return {0, 1};
  const double span = hi - lo;
  if (!(span > 0) || !std::isfinite(span)) {
    const double half = lo != 0 ? std::abs(lo) * 0.1 : 1;
    return {lo - half, lo + half};
  }
  return {lo - span * 0.05, hi + span * 0.05};
}

Range axisRange(const std::vector<double>& vs, bool log, std::optional<double> fixedLo, std::optional<double> fixedHi) {
  const Range a = autoRange(vs, log);
  auto usable = [&](std::optional<double> v) { return v && std::isfinite(*v) && (!log || *v > 0); };
  const Range r{usable(fixedLo) ? *fixedLo : a.lo, usable(fixedHi) ? *fixedHi : a.hi};
  return r.lo < r.hi && std::isfinite(r.hi - r.lo) ? r : a;
}

/// The least 1, 2 or 5 × 10^k at or above `raw`.
double niceStep(double raw) {
  const double e = std::floor(std::log10(raw)), f = raw / std::pow(10.0, e);
  return (f <= 1 + 1e-9 ? 1 : f <= 2 + 1e-9 ? 2 : f <= 5 + 1e-9 ? 5 : 10) * std::pow(10.0, e);
}

std::string format(const char* fmt, auto... args) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string linearLabel(double v, double step) {
  if (std::abs(v) < step * 1e-6) v = 0;  // k * step rounding: no "-0" or "1e-17"
  if (std::max(std::abs(v), step) >= 1e7 || step < 1e-5) return format("%g", v);
  return format("%.*f", std::max(0, int(-std::floor(std::log10(step) + 1e-9))), v);
}

/// m × 10^k: plain decimals from 0.0001 to 900000, else "2e-7".
std::string logLabel(int m, int k) {
  if (k >= -4 && k <= 5) return format("%.*f", std::max(0, -k), m * std::pow(10.0, k));
  return format("%de%d", m, k);
}

std::vector<AxisTick> linearTicks(double lo, double hi) {
  std::vector<AxisTick> ticks;
  const double step = niceStep((hi - lo) / 8);  // at most 8 steps: 4 to 9 ticks
  if (!(step > 0) || !std::isfinite(step)) return ticks;
  const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
  for (double k = k0; k <= k1 && ticks.size() < 100; ++k) ticks.push_back({k * step, linearLabel(k * step, step)});
  return ticks;
}

/// The sub-pixel rectangle [x0, x1) x [y0, y1).
struct Box {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool inside(const Box& o) const { return x0 >= o.x0 && y0 >= o.y0 && x1 <= o.x1 && y1 <= o.y1; }
};

/// Everything renderPlot places: the mapping, the ticks, the text scale and spacing.
struct Layout {
  PlotMapping map;
  std::vector<AxisTick> xTicks, yTicks;
  int scale = 1, titleScale = 1;  // text: font texels per pixel
  int unit = 4, tick = 3;         // spacing and tick length, pixels
};

Layout makeLayout(const PlotSpec& spec) {
  if (spec.width < 1 || spec.height < 1 || spec.width > MAX_SIZE || spec.height > MAX_SIZE)
    throw Error("plot: size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                " is outside 1..16384");
  const Font& font = Font::instance();
  Layout l;
  // 2 at 1280x800: 26 px text, readable in a report at full size.
  l.scale = std::clamp(int(std::lround(std::min(spec.width / 640.0, spec.height / 400.0))), 1, 4);
  l.titleScale = l.scale + (l.scale >= 2 ? 1 : 0);
  l.unit = 4 * l.scale, l.tick = 3 * l.scale;
  std::vector<double> xs, ys;
  for (const PlotPoint& p : spec.points)
    if (finitePoint(p)) xs.push_back(p.x), ys.push_back(p.y);
  PlotMapping& m = l.map;
  const Range rx = axisRange(xs, spec.logX, spec.xMin, spec.xMax), ry = axisRange(ys, spec.logY, spec.yMin, spec.yMax);
  m.xMin = rx.lo, m.xMax = rx.hi, m.yMin = ry.lo, m.yMax = ry.hi, m.logX = spec.logX, m.logY = spec.logY;
  l.xTicks = axisTicks(m.xMin, m.xMax, m.logX);
  l.yTicks = axisTicks(m.yMin, m.yMax, m.logY);

  const int lh = font.lineHeight(l.scale), u = l.unit;
  int yTickW = 0, xTickHalf = 0;
  for (const AxisTick& t : l.yTicks) yTickW = std::max(yTickW, font.width(t.label, l.scale));
  for (const AxisTick& t : l.xTicks) xTickHalf = std::max(xTickHalf, font.width(t.label, l.scale) / 2);
  // The title band does not depend on whether there is a title: plots of one report line up.
  m.titleBottom = u + font.lineHeight(l.titleScale) + u / 2;
  m.top = m.titleBottom + lh / 2 + u;
  m.left = u + (spec.yLabel.empty() ? 0 : lh + u) + yTickW + u + l.tick;
  m.bottom = spec.height - (l.tick + u / 2 + lh + (spec.xLabel.empty() ? 0 : u + lh) + u);
  m.right = spec.width - std::max(2 * u, xTickHalf + u);
  // A tiny image: the plot takes it all (no room for margins), never an empty or inverted rectangle.
  if (m.right - m.left < 2) m.left = 0, m.right = spec.width;
  if (m.bottom - m.top < 2) m.top = 0, m.bottom = spec.height, m.titleBottom = 0;
  return l;
}

}  // namespace

std::vector<size_t> paretoFront(const std::vector<PlotPoint>& points) {
  std::vector<size_t> idx;
  for (size_t i = 0; i < points.size(); ++i)
    if (finitePoint(points[i])) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    const PlotPoint &p = points[a], &q = points[b];
    if (p.x != q.x) return p.x < q.x;
    if (p.y != q.y) return p.y < q.y;
    return a < b;
  });
  // In (x, y) order the last kept point has the least y so far: a point is dominated exactly when
  // its y is not below it, unless it is that same point again.
  std::vector<size_t> front;
  for (size_t i : idx) {
    const PlotPoint& p = points[i];
    const PlotPoint* last = front.empty() ? nullptr : &points[front.back()];
    if (!last || p.y < last->y || (p.x == last->x && p.y == last->y)) front.push_back(i);
  }
  return front;
}

double PlotMapping::pixelX(double x) const {
  const double t = logX ? (std::log10(std::max(x, xMin)) - std::log10(xMin)) / (std::log10(xMax) - std::log10(xMin))
                        : (x - xMin) / (xMax - xMin);
  return left + t * (right - left);
}

double PlotMapping::pixelY(double y) const {
  const double t = logY ? (std::log10(std::max(y, yMin)) - std::log10(yMin)) / (std::log10(yMax) - std::log10(yMin))
                        : (y - yMin) / (yMax - yMin);
  return bottom - t * (bottom - top);
}

PlotMapping plotMapping(const PlotSpec& spec) { return makeLayout(spec).map; }

std::vector<AxisTick> axisTicks(double lo, double hi, bool log) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) return {};
  if (!log) return linearTicks(lo, hi);
  if (!(lo > 0)) return {};
  const double l0 = std::log10(lo), l1 = std::log10(hi), span = l1 - l0;
  const bool sub = span <= 3.3;                             // 1, 2, 5 per decade
  const int every = std::max(1, int(std::ceil(span / 8)));  // else every n-th decade labelled
  std::vector<AxisTick> ticks;
  size_t labelled = 0;
  for (int k = int(std::floor(l0)); k <= int(std::ceil(l1)); ++k)
    for (int mant = 1; mant <= (sub ? 9 : 1); ++mant) {
      const double v = mant * std::pow(10.0, k);
      if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9)) continue;
      const bool label = sub ? (mant == 1 || mant == 2 || mant == 5) : ((k % every + every) % every == 0);
      ticks.push_back({v, label ? logLabel(mant, k) : std::string()});
      labelled += label ? 1 : 0;
    }
  // Less than a decade and no two of 1, 2, 5 in it: linear nice steps read better.
  if (labelled < 2) return linearTicks(lo, hi);
  return ticks;
}

std::array<unsigned char, 3> seriesColour(int series) {
  const int n = int(PALETTE.size());
  return PALETTE[size_t((series % n + n) % n)];
}

std::vector<unsigned char> renderPlot(const PlotSpec& spec) {
  const Layout l = makeLayout(spec);
  const PlotMapping& m = l.map;
  const Font& font = Font::instance();
  const int s = l.scale, u = l.unit, lh = font.lineHeight(s);
  Canvas cv(spec.width, spec.height);
  const Box plot{m.left, m.top, m.right, m.bottom};

  // Grid, then the frame and its ticks. Lines on pixel centres (1 px) are crisp.
  auto col = [&](double px) { return std::clamp(std::floor(px), double(m.left), double(m.right - 1)) + 0.5; };
  auto row = [&](double py) { return std::clamp(std::floor(py), double(m.top), double(m.bottom - 1)) + 0.5; };
  for (const AxisTick& t : l.xTicks)
    cv.line(col(m.pixelX(t.value)), m.top, col(m.pixelX(t.value)), m.bottom - 1, 1,
            t.label.empty() ? GRID_MINOR_COLOUR : GRID_COLOUR);
  for (const AxisTick& t : l.yTicks)
    cv.line(m.left, row(m.pixelY(t.value)), m.right - 1, row(m.pixelY(t.value)), 1,
            t.label.empty() ? GRID_MINOR_COLOUR : GRID_COLOUR);
  cv.line(m.left + 0.5, m.top + 0.5, m.right - 0.5, m.top + 0.5, 1, AXIS_COLOUR);
  cv.line(m.left + 0.5, m.bottom - 0.5, m.right - 0.5, m.bottom - 0.5, 1, AXIS_COLOUR);
  cv.line(m.left + 0.5, m.top + 0.5, m.left + 0.5, m.bottom - 0.5, 1, AXIS_COLOUR);
  cv.line(m.right - 0.5, m.top + 0.5, m.right - 0.5, m.bottom - 0.5, 1, AXIS_COLOUR);
  int lastEnd = std::numeric_limits<int>::min();  // tick labels that would overlap are left out
  for (const AxisTick& t : l.xTicks) {
    if (t.label.empty()) continue;
    const double x = col(m.pixelX(t.value));
    cv.line(x, m.bottom, x, m.bottom + l.tick, 1, AXIS_COLOUR);
    const int w = font.width(t.label, s), x0 = int(std::lround(x)) - w / 2;
    if (x0 < lastEnd + u) continue;
    font.draw(cv, x0, m.bottom + l.tick + u / 2, t.label, s, TEXT_COLOUR);
    lastEnd = x0 + w;
  }
  lastEnd = std::numeric_limits<int>::max();
  for (const AxisTick& t : l.yTicks) {  // bottom to top
    if (t.label.empty()) continue;
    const double y = row(m.pixelY(t.value));
    cv.line(m.left - l.tick, y, m.left, y, 1, AXIS_COLOUR);
    const int y0 = int(std::lround(y)) - lh / 2;
    if (y0 + lh > lastEnd - u / 2) continue;
    font.draw(cv, m.left - l.tick - u / 2 - font.width(t.label, s), y0, t.label, s, TEXT_COLOUR);
    lastEnd = y0;
  }

  // The Pareto front as a staircase: the boundary of the region its points dominate.
  const std::vector<size_t> front = spec.drawFront ? paretoFront(spec.points) : std::vector<size_t>{};
  cv.clip(m.left, m.top, m.right, m.bottom);
  for (size_t i = 1; i < front.size(); ++i) {
    const PlotPoint &a = spec.points[front[i - 1]], &b = spec.points[front[i]];
    const double ax = m.pixelX(a.x), ay = m.pixelY(a.y), bx = m.pixelX(b.x), by = m.pixelY(b.y);
    cv.line(ax, ay, bx, ay, s, FRONT_COLOUR);
    cv.line(bx, ay, bx, by, s, FRONT_COLOUR);
  }
  cv.resetClip();

  // A line plot: each series joined in point order, broken at non-finite points.
  if (spec.connect) {
    cv.clip(m.left, m.top, m.right, m.bottom);
    for (size_t k = 0; k < spec.series.size() || (spec.series.empty() && k == 0); ++k) {
      const PlotPoint* prev = nullptr;
      for (const PlotPoint& p : spec.points) {
        if (p.series != int(k)) continue;
        if (!finitePoint(p)) {
          prev = nullptr;
          continue;
        }
        if (prev)
          cv.line(m.pixelX(prev->x), m.pixelY(prev->y), m.pixelX(p.x), m.pixelY(p.y), 1.5 * s, seriesColour(p.series));
        prev = &p;
      }
    }
    cv.resetClip();
  }

  // Markers (highlighted ones last, on top); points outside the axes are not drawn.
  const double r = 2.5 * s, rHigh = 4.5 * s;
  struct Marker {
    double x, y, r;
    const PlotPoint* p;
  };
  std::vector<Marker> markers;
  for (int pass = 0; pass < 2; ++pass)
    for (const PlotPoint& p : spec.points) {
      if (!finitePoint(p) || p.highlight != (pass == 1) || (spec.connect && !p.highlight)) continue;
      const double x = m.pixelX(p.x), y = m.pixelY(p.y);
      if (!(x >= m.left - 1 && x <= m.right + 1 && y >= m.top - 1 && y <= m.bottom + 1)) continue;
      markers.push_back({x, y, p.highlight ? rHigh : r, &p});
      cv.annulus(x, y, 0, markers.back().r, seriesColour(p.series));
      if (p.highlight) cv.annulus(x, y, rHigh - s, rHigh, RING_COLOUR);
    }

  // Legend: series names, then the front; in the plot corner that covers the fewest markers.
  std::vector<std::pair<std::string, int>> entries;  // name, series (-1: the front)
  for (size_t i = 0; i < spec.series.size(); ++i) entries.emplace_back(spec.series[i], int(i));
  if (front.size() >= 2) entries.emplace_back("Pareto front", -1);
  Box legend;
  if (!entries.empty()) {
    const int swatch = 6 * s, rowH = lh + u / 2;
    int nameW = 0;
    for (const auto& e : entries) nameW = std::max(nameW, font.width(e.first, s));
    const int w = u + swatch + u + nameW + u, h = u + int(entries.size()) * rowH + u / 2;
    const Box corners[4] = {{m.right - u - w, m.top + u, m.right - u, m.top + u + h},
                            {m.left + u, m.top + u, m.left + u + w, m.top + u + h},
                            {m.right - u - w, m.bottom - u - h, m.right - u, m.bottom - u},
                            {m.left + u, m.bottom - u - h, m.left + u + w, m.bottom - u}};
    size_t best = std::numeric_limits<size_t>::max();
    for (const Box& b : corners) {
      size_t n = 0;
      for (const Marker& k : markers)
        n += Box{int(k.x - k.r), int(k.y - k.r), int(k.x + k.r) + 1, int(k.y + k.r) + 1}.overlaps(b) ? 1 : 0;
      if (n < best) best = n, legend = b;
    }
    cv.fillRect(legend.x0, legend.y0, legend.x1, legend.y1, WHITE, 0.85);
    cv.line(legend.x0 + 0.5, legend.y0 + 0.5, legend.x1 - 0.5, legend.y0 + 0.5, 1, LEGEND_BORDER);
    cv.line(legend.x0 + 0.5, legend.y1 - 0.5, legend.x1 - 0.5, legend.y1 - 0.5, 1, LEGEND_BORDER);
    cv.line(legend.x0 + 0.5, legend.y0 + 0.5, legend.x0 + 0.5, legend.y1 - 0.5, 1, LEGEND_BORDER);
    cv.line(legend.x1 - 0.5, legend.y0 + 0.5, legend.x1 - 0.5, legend.y1 - 0.5, 1, LEGEND_BORDER);
    for (size_t i = 0; i < entries.size(); ++i) {
      const int y = legend.y0 + u + int(i) * rowH;
      const double cy = y + lh / 2.0, cx = legend.x0 + u + swatch / 2.0;
      if (entries[i].second >= 0)
        cv.annulus(cx, cy, 0, r, seriesColour(entries[i].second));
      else
        cv.line(legend.x0 + u, std::floor(cy), legend.x0 + u + swatch, std::floor(cy), s, FRONT_COLOUR);
      font.draw(cv, legend.x0 + u + swatch + u, y, entries[i].first, s, TEXT_COLOUR);
    }
  }

  // Point labels: right of the marker, else left, above, below: the first place inside the axes
  // that overlaps no other label, the legend or another marker (else the first inside the axes).
  std::vector<Box> placed;
  for (const Marker& k : markers) {
    if (k.p->label.empty()) continue;
    const int w = font.width(k.p->label, s), gap = int(std::ceil(k.r)) + u / 2;
    const int x = int(std::lround(k.x)), y = int(std::lround(k.y));
    const Box cand[4] = {{x + gap, y - lh / 2, x + gap + w, y - lh / 2 + lh},
                         {x - gap - w, y - lh / 2, x - gap, y - lh / 2 + lh},
                         {x - w / 2, y - gap - lh, x - w / 2 + w, y - gap},
                         {x - w / 2, y + gap, x - w / 2 + w, y + gap + lh}};
    const Box* pick = nullptr;
    for (const Box& b : cand) {
      if (!b.inside(plot)) continue;
      bool clear = !(legend.x1 > legend.x0 && b.overlaps(legend));
      for (const Box& o : placed) clear = clear && !b.overlaps(o);
      for (const Marker& o : markers)
        clear = clear &&
                (&o == &k || !b.overlaps({int(o.x - o.r), int(o.y - o.r), int(o.x + o.r) + 1, int(o.y + o.r) + 1}));
      if (clear) {
        pick = &b;
        break;
      }
      if (!pick) pick = &b;
    }
    if (!pick) pick = &cand[0];
    // A pale backing keeps the label readable over grid lines and the front.
    cv.fillRect(pick->x0 - 2, pick->y0, pick->x1 + 2, pick->y1, WHITE, 0.7);
    font.draw(cv, pick->x0, pick->y0, k.p->label, s, TEXT_COLOUR);
    placed.push_back(*pick);
  }

  // Title (centred on the image, left-aligned when too wide) and axis labels.
  if (!spec.title.empty()) {
    const int w = font.width(spec.title, l.titleScale);
    font.draw(cv, std::max(u, (spec.width - w) / 2), u, spec.title, l.titleScale, TEXT_COLOUR);
  }
  if (!spec.xLabel.empty()) {
    const int w = font.width(spec.xLabel, s);
    font.draw(cv, (m.left + m.right - w) / 2, m.bottom + l.tick + u / 2 + lh + u, spec.xLabel, s, TEXT_COLOUR);
  }
  if (!spec.yLabel.empty()) {
    const int w = font.width(spec.yLabel, s);
    font.draw(cv, u, (m.top + m.bottom + w) / 2, spec.yLabel, s, TEXT_COLOUR, true);
  }
  return cv.take();
}

void writePlotPng(const std::string& path, const PlotSpec& spec) {
  const std::vector<unsigned char> rgba = renderPlot(spec);
  // Encoded in memory (OIIO's IOVecOutput), written through geo's AtomicFile, as
  // app/render/ImageFiles.cpp does: OIIO's own file writes do not report a full disk.
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw fileError(path, "no image writer for this file type (" + OIIO::geterror() + ")");
  if (!out->supports("ioproxy"))
    throw fileError(path, std::string(out->format_name()) + " writer cannot write to memory");
  OIIO::ImageSpec is(spec.width, spec.height, 4, OIIO::TypeDesc::UINT8);
  is.attribute("oiio:ColorSpace", "sRGB");
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  bool ok = out->set_ioproxy(&proxy) && out->open(path, is) && out->write_image(OIIO::TypeDesc::UINT8, rgba.data());
  std::string err = ok ? "" : out->geterror();
  ok = out->close() && ok;
  if (!ok) throw fileError(path, "cannot encode the image: " + (err.empty() ? out->geterror() : err));
  geo::writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace tc::cli
