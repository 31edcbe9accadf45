#include "app/draw/Furniture.h"

#include <GeographicLib/Geodesic.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "geo/Error.h"

namespace tc::draw {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Rgb kWhite{255, 255, 255}, kBlack{0, 0, 0}, kPanel{20, 20, 24}, kNorthRed{200, 30, 30};
constexpr float kPanelAlpha = 0.6f;

std::string fmt(const char* f, auto... args) {
  char b[128];
  std::snprintf(b, sizeof b, f, args...);
  return b;
}

/// 1, 2 or 5 times a power of ten, at most x (x > 0).
double niceBelow(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= x) return m * p;
  return p;
}

/// 1, 2 or 5 times a power of ten, at least x (x > 0).
double niceAbove(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= x * (1 - 1e-12)) return m * p;
  return 10 * p;
}

std::string distanceText(double m) {
  if (m >= 1000) return fmt("%g km", m / 1000);
  if (m >= 1) return fmt("%g m", m);
  return fmt("%g cm", m * 100);
}

std::string heightText(double m) {
  if (std::abs(m) < 0.05) m = 0;  // no "-0.0 m" on the sea
  return std::abs(m) >= 10 ? fmt("%.0f m", m) : fmt("%.1f m", m);
}

/// A camera's height: metres up to 10 km, then kilometres (a globe seen from 10,000 km).
std::string altitudeText(double m) { return std::abs(m) < 1e4 ? heightText(m) : fmt("%.0f km", m / 1000); }

/// A legend label: no more digits than the tick step needs.
std::string tickText(double v, double step) {
  const int digits = step >= 1 ? 0 : int(std::ceil(-std::log10(step) - 1e-9));
  if (std::abs(v) < step * 1e-9) v = 0;  // no "-0"
  return fmt("%.*f", digits, v);
}

class Builder {
 public:
  explicit Builder(FurnitureLayout& l) : l_(l) {}
  void rect(float x0, float y0, float x1, float y1, Rgb c, float a = 1) {
    FurnitureItem it;
    it.kind = FurnitureItem::Rect;
    it.x0 = x0, it.y0 = y0, it.x1 = x1, it.y1 = y1, it.colour = c, it.alpha = a;
    l_.items.push_back(it);
  }
  void line(float x0, float y0, float x1, float y1, float w, Rgb c, float a = 1) {
    FurnitureItem it;
    it.kind = FurnitureItem::Line;
    it.x0 = x0, it.y0 = y0, it.x1 = x1, it.y1 = y1, it.width = w, it.colour = c, it.alpha = a;
    l_.items.push_back(it);
  }
  void triangle(float x0, float y0, float x1, float y1, float x2, float y2, Rgb c, float a = 1) {
    FurnitureItem it;
    it.kind = FurnitureItem::Triangle;
    it.x0 = x0, it.y0 = y0, it.x1 = x1, it.y1 = y1, it.x2 = x2, it.y2 = y2, it.colour = c, it.alpha = a;
    l_.items.push_back(it);
  }
  void text(float x, float y, std::string s, Rgb c) {
    FurnitureItem it;
    it.kind = FurnitureItem::Text;
    it.x0 = x, it.y0 = y, it.colour = c, it.text = std::move(s);
    l_.items.push_back(std::move(it));
  }

 private:
  FurnitureLayout& l_;
};

/// Metres per pixel across the image centre: the geodesic between the ground of two pixels
/// `k` either side of the centre on its row, over 2k; k from 16 px down to 1 where a ray misses.
double centreMetresPerPixel(const FurnitureScene& s) {
  const int cx = s.width / 2, cy = s.height / 2;
  for (int k = std::min(16, std::max(1, s.width / 4)); k >= 1; k /= 2) {
    const auto a = s.ground(cx - k, cy), b = s.ground(cx + k, cy);
    if (!a || !b) continue;
    double d = 0;
    GeographicLib::Geodesic::WGS84().Inverse(a->latDeg, a->lonDeg, b->latDeg, b->lonDeg, d);
    if (d > 0 && std::isfinite(d)) return d / (2.0 * k);
  }
  return kNaN;
}

Rgb srgb8(const layers::Rgb& linear) {
  Rgb c{};
  for (size_t i = 0; i < 3; ++i)
    c[i] = static_cast<unsigned char>(std::lround(std::clamp(layers::linearToSrgb(linear[i]), 0.0f, 1.0f) * 255));
  return c;
}

/// The ground's spacing (metres) between pixel (px, py) and its four neighbours, the largest; NaN
/// where none of them sees ground.
double footprintM(const FurnitureScene& s, int px, int py, const GroundPoint& g) {
  double f = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
    const auto n = s.ground(px + dx, py + dy);
    if (!n) continue;
    double d = 0;
    GeographicLib::Geodesic::WGS84().Inverse(g.latDeg, g.lonDeg, n->latDeg, n->lonDeg, d);
    f = std::isnan(f) ? d : std::max(f, d);
  }
  return f;
}

/// The placemarks: a marker where each is seen, its label beside it unless it would overlap an
/// earlier label (in the scene's order) or leave the image.
void layoutPlacemarks(const FurnitureScene& s, FurnitureLayout& l, Builder& b, const Font& font, int ts, float lh,
                      float pad) {
  struct Box {
    float x0, y0, x1, y1;
  };
  std::vector<Box> taken;
  for (const Placemark& p : s.placemarks) {
    FurnitureLayout::PlacemarkState st;
    const auto at = s.project ? s.project(p) : std::nullopt;
    if (at && at->first >= 0 && at->second >= 0 && at->first < s.width && at->second < s.height) {
      st.x = at->first;
      st.y = at->second;
      st.onImage = true;
      const int px = int(std::floor(st.x)), py = int(std::floor(st.y));
      if (const auto g = s.ground ? s.ground(px, py) : std::nullopt) {
        double d = 0;
        GeographicLib::Geodesic::WGS84().Inverse(g->latDeg, g->lonDeg, p.latDeg, p.lonDeg, d);
        const double f = footprintM(s, px, py, *g);
        st.seen = std::isfinite(f) && d <= 2.5 * f + 1.0;
      }
    }
    if (st.seen) {
      const float x = float(st.x), y = float(st.y), r = 4.0f * float(ts);
      b.rect(x - r - 1, y - r - 1, x + r + 1, y + r + 1, kBlack, 0.8f);
      b.rect(x - r, y - r, x + r, y + r, kWhite);
      b.rect(x - r + 2, y - r + 2, x + r - 2, y + r - 2, kNorthRed);
      st.x0 = x - r - 1, st.y0 = y - r - 1, st.x1 = x + r + 1, st.y1 = y + r + 1;
      const float w = float(font.width(p.text, ts));
      const Box box{x + r + pad / 2, y - lh / 2 - pad / 2, x + r + pad / 2 + w + pad, y + lh / 2 + pad / 2};
      bool free = !p.text.empty() && box.x1 <= float(s.width) && box.y0 >= 0 && box.y1 <= float(s.height);
      for (const Box& t : taken) free = free && (box.x1 <= t.x0 || box.x0 >= t.x1 || box.y1 <= t.y0 || box.y0 >= t.y1);
      if (free) {
        taken.push_back(box);
        b.rect(box.x0, box.y0, box.x1, box.y1, kPanel, kPanelAlpha);
        b.text(box.x0 + pad / 2, box.y0 + pad / 2, p.text, kWhite);
        st.labelled = true;
        st.x1 = box.x1, st.y0 = std::min(st.y0, box.y0), st.y1 = std::max(st.y1, box.y1);
      }
    }
    l.placemarks.push_back(st);
  }
}

}  // namespace

FurnitureLayout layoutFurniture(const FurnitureScene& s, unsigned parts, Notation notation, int textScale) {
  FurnitureLayout l;
  l.metresPerPixel = l.scaleBarM = l.scaleBarPx = l.northDeg = kNaN;
  if (s.width <= 0 || s.height <= 0) return l;
  const int ts = textScale > 0 ? textScale : std::max(1, (s.height + 719) / 720);
  l.textScale = ts;
  const Font& font = Font::instance();
  const float lh = float(font.lineHeight(ts)), pad = 6.0f * float(ts), margin = 10.0f * float(ts);
  const float W = float(s.width), H = float(s.height);
  Builder b(l);
  float bottom = H - margin;  // the read-out and the scale bar stack up from the bottom-left

  if (parts & kReadout) {
    const auto [px, py] = s.readoutAt.value_or(std::make_pair(s.width / 2, s.height / 2));
    const std::optional<GroundPoint> c = s.ground ? s.ground(px, py) : std::nullopt;
    std::vector<std::string> lines;
    if (c)
      lines.push_back(s.readoutLabel + " " + formatPosition(c->latDeg, c->lonDeg, notation) + "  ground " +
                      heightText(c->heightM));
    else
      lines.push_back(s.readoutLabel + ": sky");
    std::string cam;
    if (s.cameraAboveGroundM) cam = "camera " + altitudeText(*s.cameraAboveGroundM) + " above ground  ";
    double h = std::fmod(s.headingDeg, 360.0);
    if (h < 0) h += 360;
    cam += fmt("heading %03.0f°", std::round(h) >= 360 ? 0.0 : std::round(h));
    lines.push_back(cam);
    float wMax = 0;
    for (const std::string& t : lines) wMax = std::max(wMax, float(font.width(t, ts)));
    const float boxH = float(lines.size()) * lh + 2 * pad;
    b.rect(margin, bottom - boxH, margin + wMax + 2 * pad, bottom, kPanel, kPanelAlpha);
    for (size_t i = 0; i < lines.size(); ++i) {
      b.text(margin + pad, bottom - boxH + pad + float(i) * lh, lines[i], kWhite);
      l.readout += (i ? "\n" : "") + lines[i];
    }
    bottom -= boxH + pad;
  }

  if ((parts & kScaleBar) && s.ground) {
    l.metresPerPixel = centreMetresPerPixel(s);
    if (std::isfinite(l.metresPerPixel)) {
      // The longest round length up to a fifth of the width (at least 40 px of text scale).
      const double maxPx = std::max(40.0 * ts, 0.2 * W);
      l.scaleBarM = niceBelow(maxPx * l.metresPerPixel);
      l.scaleBarPx = l.scaleBarM / l.metresPerPixel;
      const float barH = 5.0f * float(ts), x0 = margin + pad, len = float(l.scaleBarPx);
      const std::string label = distanceText(l.scaleBarM);
      const float boxW = std::max(len, float(font.width(label, ts))) + 2 * pad, boxH = lh + barH + 3 * pad;
      b.rect(margin, bottom - boxH, margin + boxW, bottom, kPanel, kPanelAlpha);
      const float by = bottom - pad - barH;
      // Four segments, black and white in turn, in a white frame (readable on any terrain).
      b.rect(x0 - 1, by - 1, x0 + len + 1, by + barH + 1, kWhite);
      for (int k = 0; k < 4; ++k)
        b.rect(x0 + len * float(k) / 4, by, x0 + len * float(k + 1) / 4, by + barH, k % 2 ? kWhite : kBlack);
      b.text(x0, bottom - boxH + pad, label, kWhite);
      bottom -= boxH + pad;
    }
  }

  float top = margin;  // the north arrow and the legend stack down from the top-right
  if (parts & kNorthArrow) {
    // A compass needle in a square box: red towards north, white away, the N beyond the red tip.
    // The needle turns with the heading (north is -heading clockwise from the image's up), as a
    // compass does; the box is large enough for the N on any side.
    l.northDeg = -s.headingDeg;
    const float r = 16.0f * float(ts), half = r + lh + pad;
    const float cx = W - margin - half, cy = top + half;
    const double a = l.northDeg * M_PI / 180.0;
    const float ux = float(std::sin(a)), uy = float(-std::cos(a));  // screen: y down
    const float vx = -uy, vy = ux;                                  // across the needle
    const float w = 0.32f * r;
    b.rect(cx - half, cy - half, cx + half, cy + half, kPanel, kPanelAlpha);
    b.triangle(cx + ux * r, cy + uy * r, cx + vx * w, cy + vy * w, cx - vx * w, cy - vy * w, kNorthRed);
    b.triangle(cx - ux * r, cy - uy * r, cx + vx * w, cy + vy * w, cx - vx * w, cy - vy * w, kWhite);
    const float tw = float(font.width("N", ts)), nr = r + 0.55f * lh;
    b.text(cx + ux * nr - tw / 2, cy + uy * nr - lh / 2, "N", kWhite);
    top += 2 * half + pad;
  }

  layoutPlacemarks(s, l, b, font, ts, lh, pad);

  if ((parts & kLegend) && s.colormap && s.legendHiM > s.legendLoM) {
    const double lo = s.legendLoM, hi = s.legendHiM;
    const double step = niceAbove((hi - lo) / 6);
    std::vector<double> ticks;
    for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push_back(v);
    float labelW = 0;
    for (double v : ticks) labelW = std::max(labelW, float(font.width(tickText(v, step), ts)));
    const float barW = 14.0f * float(ts), barH = std::max(4 * lh, std::min(0.25f * H, H - top - 4 * lh - margin));
    const float titleW = float(font.width(s.legendTitle, ts));
    const float boxW = std::max(titleW, barW + pad + labelW) + 2 * pad, boxH = lh + pad + barH + 2 * pad + lh / 2;
    const float x1 = W - margin, x0 = x1 - boxW, y0 = top;
    b.rect(x0, y0, x1, y0 + boxH, kPanel, kPanelAlpha);
    b.text(x0 + pad, y0 + pad, s.legendTitle, kWhite);
    const int bx0 = int(std::lround(x0 + pad)), by0 = int(std::lround(y0 + pad + lh + pad + lh / 4));
    const int bx1 = bx0 + int(barW), by1 = by0 + int(barH);
    l.legendX0 = bx0, l.legendY0 = by0, l.legendX1 = bx1, l.legendY1 = by1;
    for (int y = by0; y < by1; ++y) {  // one row each: hi at the top row's centre... lo at the bottom's
      const double f = by1 - by0 > 1 ? double(y - by0) / double(by1 - by0 - 1) : 0.0;
      b.rect(float(bx0), float(y), float(bx1), float(y + 1), srgb8(s.colormap->linearAt(hi + (lo - hi) * f)));
    }
    for (double v : ticks) {
      const float y = float(by0) + float((hi - v) / (hi - lo)) * float(by1 - by0 - 1) + 0.5f;
      b.line(float(bx1), y, float(bx1) + 4.0f * float(ts), y, float(ts), kWhite);
      b.text(float(bx1) + pad, y - lh / 2, tickText(v, step), kWhite);
    }
  }
  return l;
}

void paintFurniture(const FurnitureLayout& l, Canvas& cv) {
  const Font& font = Font::instance();
  for (const FurnitureItem& it : l.items) {
    switch (it.kind) {
      case FurnitureItem::Rect: {
        // Fractional edges rounded to pixels (the layout keeps its bars on whole pixels).
        cv.fillRect(int(std::lround(it.x0)), int(std::lround(it.y0)), int(std::lround(it.x1)), int(std::lround(it.y1)),
                    it.colour, it.alpha);
        break;
      }
      case FurnitureItem::Line:
        cv.line(it.x0, it.y0, it.x1, it.y1, it.width, it.colour, it.alpha);
        break;
      case FurnitureItem::Triangle:
        cv.triangle(it.x0, it.y0, it.x1, it.y1, it.x2, it.y2, it.colour, it.alpha);
        break;
      case FurnitureItem::Text:
        font.draw(cv, int(std::lround(it.x0)), int(std::lround(it.y0)), it.text, l.textScale, it.colour);
        break;
    }
  }
}

}  // namespace tc::draw
