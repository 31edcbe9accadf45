#include "app/draw/Canvas.h"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "geo/Error.h"

namespace tc::draw {

namespace {

/// Pixel coordinates far off the canvas (a point outside a plot's fixed axis ranges) are pulled in
/// to this bound before any int conversion; only axis-aligned segments are drawn, whose shape this
/// keeps.
constexpr double COORD_LIMIT = 1e6;

double clampCoord(double v) { return std::clamp(v, -COORD_LIMIT, COORD_LIMIT); }

/// Calls f(code point) for each character of UTF-8 `s`; a malformed byte gives '?'.
template <class F>
void forEachCodepoint(std::string_view s, F f) {
  for (size_t i = 0; i < s.size();) {
    const unsigned c = static_cast<unsigned char>(s[i]);
    const size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool ok = n > 0 && i + n <= s.size();
    unsigned cp = n == 1 ? c : c & (0x7Fu >> n);
    for (size_t k = 1; ok && k < n; ++k) {
      const unsigned b = static_cast<unsigned char>(s[i + k]);
      ok = (b & 0xC0) == 0x80;
      cp = (cp << 6) | (b & 0x3F);
    }
    f(ok ? cp : unsigned('?'));
    i += ok ? n : 1;
  }
}

}  // namespace

Canvas::Canvas(int w, int h) : w_(w), h_(h), px_(size_t(w) * size_t(h) * 4, 255) { resetClip(); }

Canvas::Canvas(int w, int h, std::vector<uint8_t> rgba) : w_(w), h_(h), px_(std::move(rgba)) {
  if (w < 0 || h < 0 || px_.size() != size_t(w) * size_t(h) * 4)
    throw Error("canvas: the image is not " + std::to_string(w) + " x " + std::to_string(h) + " RGBA8 pixels");
  resetClip();
}

void Canvas::clip(int x0, int y0, int x1, int y1) {
  cx0_ = std::max(0, x0);
  cy0_ = std::max(0, y0);
  cx1_ = std::min(w_, x1);
  cy1_ = std::min(h_, y1);
}

void Canvas::blend(int x, int y, Rgb c, double a) {
  if (x < cx0_ || y < cy0_ || x >= cx1_ || y >= cy1_ || !(a > 0)) return;
  a = std::min(a, 1.0);
  uint8_t* p = &px_[(size_t(y) * size_t(w_) + size_t(x)) * 4];
  for (int i = 0; i < 3; ++i) p[i] = static_cast<uint8_t>(std::lround(p[i] + (c[size_t(i)] - p[i]) * a));
}

void Canvas::fillRect(int x0, int y0, int x1, int y1, Rgb c, double a) {
  for (int y = std::max(y0, cy0_); y < std::min(y1, cy1_); ++y)
    for (int x = std::max(x0, cx0_); x < std::min(x1, cx1_); ++x) blend(x, y, c, a);
}

template <class F>
void Canvas::forBox(double x0, double y0, double x1, double y1, F f) {
  const int ix0 = std::max(cx0_, int(std::floor(x0)) - 1), iy0 = std::max(cy0_, int(std::floor(y0)) - 1);
  const int ix1 = std::min(cx1_, int(std::ceil(x1)) + 1), iy1 = std::min(cy1_, int(std::ceil(y1)) + 1);
  for (int y = iy0; y < iy1; ++y)
    for (int x = ix0; x < ix1; ++x) f(x, y);
}

void Canvas::line(double x0, double y0, double x1, double y1, double width, Rgb c, double a) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1)) return;
  x0 = clampCoord(x0), y0 = clampCoord(y0), x1 = clampCoord(x1), y1 = clampCoord(y1);
  const double hw = width / 2, dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  forBox(std::min(x0, x1) - hw, std::min(y0, y1) - hw, std::max(x0, x1) + hw, std::max(y0, y1) + hw, [&](int x, int y) {
    const double px = x + 0.5, py = y + 0.5;
    const double t = len2 > 0 ? std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(px - (x0 + t * dx), py - (y0 + t * dy));
    blend(x, y, c, a * std::min(1.0, hw + 0.5 - d));
  });
}

void Canvas::annulus(double cx, double cy, double rIn, double rOut, Rgb c, double a) {
  if (!std::isfinite(cx) || !std::isfinite(cy)) return;
  cx = clampCoord(cx), cy = clampCoord(cy);
  forBox(cx - rOut, cy - rOut, cx + rOut, cy + rOut, [&](int x, int y) {
    const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
    const double cover = rIn > 0 ? std::min(rOut + 0.5 - d, d - rIn + 0.5) : rOut + 0.5 - d;
    blend(x, y, c, a * std::min(1.0, cover));
  });
}

void Canvas::triangle(double x0, double y0, double x1, double y1, double x2, double y2, Rgb c, double a) {
  if (!std::isfinite(x0 + y0 + x1 + y1 + x2 + y2)) return;
  x0 = clampCoord(x0), y0 = clampCoord(y0), x1 = clampCoord(x1), y1 = clampCoord(y1);
  x2 = clampCoord(x2), y2 = clampCoord(y2);
  const double area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
  if (area == 0) return;
  const double s = area > 0 ? 1 : -1;  // either winding
  const auto inside = [&](double px, double py) {
    const double e0 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) * s;
    const double e1 = ((x2 - x1) * (py - y1) - (px - x1) * (y2 - y1)) * s;
    const double e2 = ((x0 - x2) * (py - y2) - (px - x2) * (y0 - y2)) * s;
    return e0 >= 0 && e1 >= 0 && e2 >= 0;
  };
  forBox(std::min({x0, x1, x2}), std::min({y0, y1, y2}), std::max({x0, x1, x2}), std::max({y0, y1, y2}),
         [&](int x, int y) {
           int n = 0;
           for (int j = 0; j < 4; ++j)
             for (int i = 0; i < 4; ++i) n += inside(x + (i + 0.5) / 4, y + (j + 0.5) / 4) ? 1 : 0;
           blend(x, y, c, a * n / 16.0);
         });
}

const Font& Font::instance() {
  static const Font font;
  return font;
}

Font::Font() : atlas_(new ImFontAtlas) {
  ImFontConfig cfg;
  // ProggyClean's design size, no oversampling, snapped: one texel per font pixel (what
  // AddFontDefault does without a config; a config's defaults would oversample 3x horizontally).
  cfg.SizePixels = 13;
  cfg.OversampleH = cfg.OversampleV = 1;
  cfg.PixelSnapH = true;
  atlas_->Flags |= ImFontAtlasFlags_NoMouseCursors;
  font_ = atlas_->AddFontDefault(&cfg);
  atlas_->GetTexDataAsAlpha8(&tex_, &texW_, &texH_);
  if (!font_ || !tex_ || !font_->FindGlyph(ImWchar('?'))) {
    delete atlas_;
    throw Error("draw: Dear ImGui's font atlas did not build");
  }
}

Font::~Font() { delete atlas_; }

int Font::lineHeight(int scale) const { return int(std::lround(font_->FontSize)) * scale; }

int Font::width(std::string_view s, int scale) const {
  double w = 0;
  forEachCodepoint(s, [&](unsigned cp) { w += glyph(cp)->AdvanceX; });
  return int(std::lround(w)) * scale;
}

void Font::draw(Canvas& cv, int x, int y, std::string_view s, int scale, Rgb c, bool up) const {
  double pen = 0;
  forEachCodepoint(s, [&](unsigned cp) {
    const ImFontGlyph* g = glyph(cp);
    if (g->Visible) {
      // Font pixels of the glyph box, each sampled (nearest) from its texel: one texel each here.
      const int ox = int(std::lround(pen + double(g->X0))), oy = int(std::lround(g->Y0));
      const int gw = int(std::lround(g->X1 - g->X0)), gh = int(std::lround(g->Y1 - g->Y0));
      for (int fy = 0; fy < gh; ++fy)
        for (int fx = 0; fx < gw; ++fx) {
          const double u = g->U0 + (g->U1 - g->U0) * (fx + 0.5) / gw, v = g->V0 + (g->V1 - g->V0) * (fy + 0.5) / gh;
          const int tx = std::clamp(int(u * texW_), 0, texW_ - 1), ty = std::clamp(int(v * texH_), 0, texH_ - 1);
          const unsigned char a = tex_[size_t(ty) * size_t(texW_) + size_t(tx)];
          if (a == 0) continue;
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx) {
              const int lx = (ox + fx) * scale + sx, ly = (oy + fy) * scale + sy;
              if (up)
                cv.blend(x + ly, y - 1 - lx, c, a / 255.0);
              else
                cv.blend(x + lx, y + ly, c, a / 255.0);
            }
        }
    }
    pen += double(g->AdvanceX);
  });
}

const ImFontGlyph* Font::glyph(unsigned cp) const {
  const ImFontGlyph* g = cp <= 0xFFFF ? font_->FindGlyph(ImWchar(cp)) : nullptr;
  return g ? g : font_->FindGlyph(ImWchar('?'));
}

}  // namespace tc::draw
