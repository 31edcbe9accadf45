#pragma once
// Drawing on the CPU into RGBA8 sRGB images: a canvas (coverage-blended rectangles, lines, discs,
// triangles, a clip rectangle) and Dear ImGui's built-in pixel font rasterised from its atlas (no
// OpenGL context, no ImGui context). What the plots (app/cli/ParetoPlot) and the map furniture
// drawn into renders (app/draw/Furniture) share. Every function may be called from any thread.

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

struct ImFont;
struct ImFontAtlas;
struct ImFontGlyph;

namespace tc::draw {

using Rgb = std::array<unsigned char, 3>;

/// An RGBA8 image (sRGB), with source-over blending of sRGB colours by coverage and a clip
/// rectangle. Blending in sRGB rather than linear light: good enough for 1–2 px strokes and text.
/// Alpha is left as it was (an opaque render stays opaque).
class Canvas {
 public:
  /// Opaque white.
  Canvas(int w, int h);
  /// Over an existing image of w x h RGBA8 pixels (row 0 at the top).
  Canvas(int w, int h, std::vector<uint8_t> rgba);

  int width() const { return w_; }
  int height() const { return h_; }

  void clip(int x0, int y0, int x1, int y1);
  void resetClip() { clip(0, 0, w_, h_); }

  /// Pixel (x, y) towards c by coverage a (clipped; a <= 0 or NaN: nothing).
  void blend(int x, int y, Rgb c, double a);
  /// [x0, x1) x [y0, y1) with coverage a.
  void fillRect(int x0, int y0, int x1, int y1, Rgb c, double a = 1);
  /// A segment `width` px wide with round caps; coverage from the distance of each pixel centre to
  /// the segment, so a 1 px line on a pixel centre (or 2 px on a pixel edge) is crisp.
  void line(double x0, double y0, double x1, double y1, double width, Rgb c, double a = 1);
  /// Pixels between radius rIn and rOut of (cx, cy), anti-aliased (rIn 0: a filled disc).
  void annulus(double cx, double cy, double rIn, double rOut, Rgb c, double a = 1);
  /// A filled triangle, anti-aliased (4 x 4 samples a pixel), with coverage a.
  void triangle(double x0, double y0, double x1, double y1, double x2, double y2, Rgb c, double a = 1);

  const std::vector<uint8_t>& pixels() const { return px_; }
  std::vector<uint8_t> take() { return std::move(px_); }

 private:
  template <class F>
  void forBox(double x0, double y0, double x1, double y1, F f);

  int w_, h_;
  std::vector<uint8_t> px_;
  int cx0_ = 0, cy0_ = 0, cx1_ = 0, cy1_ = 0;
};

/// Dear ImGui's embedded ProggyClean at its native 13 px, rasterised by ImFontAtlas on the CPU.
/// A bare ImFontAtlas needs no ImGui context (so the viewer's current context is never touched)
/// and no GPU. Built once per process (thread-safe static); read-only afterwards. Glyph texels are
/// drawn as scale x scale blocks: a pixel font stays crisp at integer scales. Covers Latin-1
/// (so "°" draws); other code points draw as '?'.
class Font {
 public:
  static const Font& instance();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;
  ~Font();

  int lineHeight(int scale) const;
  int width(std::string_view utf8, int scale) const;
  /// Text with its top-left corner at (x, y); `up`: rotated 90° anticlockwise (reading bottom to
  /// top) with (x, y) the bottom-left corner of the rotated box (y exclusive).
  void draw(Canvas& cv, int x, int y, std::string_view utf8, int scale, Rgb c, bool up = false) const;

 private:
  Font();
  const ImFontGlyph* glyph(unsigned cp) const;

  ImFontAtlas* atlas_ = nullptr;
  ImFont* font_ = nullptr;
  unsigned char* tex_ = nullptr;  // owned by atlas_
  int texW_ = 0, texH_ = 0;
};

}  // namespace tc::draw
