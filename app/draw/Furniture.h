#pragma once
// Map furniture (issue 16): a colour legend of the active colour map with its units, a scale bar,
// a north arrow and a read-out of the centre (position in the notation asked for, ground height,
// camera height above ground, heading). Laid out once as a list of primitives, so the CPU (renders:
// `render --furniture`, flights, screenshots) and the viewer (Dear ImGui's draw list) draw the same
// thing; every number on it comes from the frame itself (the scale from the ground two pixels
// apart at the centre, measured on the ellipsoid), never from a guess about the camera.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/draw/Canvas.h"
#include "layers/Colormap.h"

namespace tc::draw {

/// A labelled place (--placemark LAT,LON,TEXT, or a point of a vector file): drawn where the ray
/// cast sees it, on the ground there.
struct Placemark {
  double latDeg = 0, lonDeg = 0;
  std::string text;
  bool operator==(const Placemark&) const = default;
};
/// "LAT,LON,TEXT;LAT,LON,TEXT..." (decimal degrees; the text may hold commas, not ';'). Throws
/// tc::Error "'TEXT' is not LAT,LON,TEXT... (in 'ITEM': why)".
std::vector<Placemark> parsePlacemarks(const std::string& text);
inline constexpr const char* kPlacemarkValues = "LAT,LON,TEXT[;LAT,LON,TEXT...] in decimal degrees";
/// What parsePlacemarks reads back identically ("" for none).
std::string formatPlacemarks(const std::vector<Placemark>& placemarks);

/// What may be drawn: a bit each.
enum FurniturePart : unsigned {
  kLegend = 1,
  kScaleBar = 2,
  kNorthArrow = 4,
  kReadout = 8,
  kAllFurniture = kLegend | kScaleBar | kNorthArrow | kReadout
};

/// The name nearest to a misspelt one among candidates ("" for none near): the options model's.
using NearestName = std::function<std::string(const std::string& bad, const std::vector<std::string>& candidates)>;
/// "none", "all", or a comma list of legend, scale, north, readout (any order, repeats allowed).
/// Throws tc::Error "'TEXT' is not none, all, or a comma list of ... ('PART' is not one of them;
/// did you mean NEAREST?)", the hint where `nearest` finds one.
unsigned parseFurniture(const std::string& text, const NearestName& nearest = {});
/// What parseFurniture reads back identically: "none", "all" or the parts in the order above.
std::string formatFurniture(unsigned parts);
/// The valid values, for help and errors.
inline constexpr const char* kFurnitureValues = "none, all, or a comma list of legend, scale, north, readout";

/// How positions are written (the read-out, the viewer's cursor).
enum class Notation { Decimal, Dms, Utm, Mgrs };
inline constexpr const char* kNotationNames[] = {"decimal", "dms", "utm", "mgrs"};
const char* toString(Notation n);
/// Throws tc::Error naming the choices.
Notation parseNotation(const std::string& text);
/// A position in a notation, each precise to about a metre: decimal "57.700000°N 11.970000°E",
/// DMS "57°42'00.0\"N 011°58'12.0\"E", UTM/UPS "32N 424254 6395672" (zone, hemisphere, easting,
/// northing), MGRS "32VPK2425495672". Each reads back through --goto.
std::string formatPosition(double latDeg, double lonDeg, Notation n);

struct GroundPoint {
  double latDeg = 0, lonDeg = 0, heightM = 0;
};

/// What the furniture shows, from one frame.
struct FurnitureScene {
  int width = 0, height = 0;
  /// The ground a pixel's ray hit (pixel (px, py), row 0 at the top), or nothing where it missed.
  std::function<std::optional<GroundPoint>(int px, int py)> ground;
  /// The pixel the read-out describes (the viewer: the cursor), under `readoutLabel`; unset: the
  /// image centre, "centre".
  std::optional<std::pair<int, int>> readoutAt;
  std::string readoutLabel = "centre";
  double headingDeg = 0;                     ///< the camera's true heading (clockwise from north)
  std::optional<double> cameraAboveGroundM;  ///< the camera's height above the ground under it
  /// The colour map the heights were drawn with (fitted to metres); null: no legend (imagery).
  const layers::Colormap* colormap = nullptr;
  double legendLoM = 0, legendHiM = 1;  ///< the heights the legend spans
  std::string legendTitle = "height (m)";
  /// Placemarks, in priority order (an earlier one keeps its label where two would overlap), and
  /// where each projects: the pixel (continuous, (0, 0) the top-left corner) of its ground point,
  /// or nothing behind the camera or off the grid.
  std::vector<Placemark> placemarks;
  std::function<std::optional<std::pair<double, double>>(const Placemark&)> project;
};

/// One thing to draw, in order (later over earlier). Coordinates in pixels, (0, 0) the image's
/// top-left corner; a rect spans [x0, x1) x [y0, y1); text's (x0, y0) is its top-left corner.
struct FurnitureItem {
  enum Kind { Rect, Line, Triangle, Text } kind = Rect;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0, x2 = 0, y2 = 0;  ///< triangle: three corners; line: two ends
  float width = 1;                                       ///< line width
  Rgb colour{255, 255, 255};
  float alpha = 1;
  std::string text;
};

struct FurnitureLayout {
  std::vector<FurnitureItem> items;
  int textScale = 1;  ///< the font's integer scale (13 px glyphs times this)
  /// What it measured, NaN / empty where not drawn (for tests and the sidecar).
  double metresPerPixel = 0;  ///< horizontally at the image centre, on the ellipsoid
  double scaleBarM = 0;       ///< the bar's length in metres (1, 2 or 5 times a power of ten)
  double scaleBarPx = 0;      ///< and in pixels
  double northDeg = 0;        ///< the arrow, clockwise from the image's up
  std::string readout;        ///< the read-out's text, lines joined by '\n'
  /// The legend's colour bar: [x0, x1) x [y0, y1), legendHiM at the top row, legendLoM at the bottom.
  int legendX0 = 0, legendY0 = 0, legendX1 = 0, legendY1 = 0;
  /// Each placemark (the scene's order): on the image, seen (the ray through its pixel meets the
  /// ground there, not terrain in front of it), and labelled (its label did not overlap an
  /// earlier one's).
  struct PlacemarkState {
    double x = 0, y = 0;
    bool onImage = false, seen = false, labelled = false;
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< what is drawn of it (marker and label): the viewer's click target
  };
  std::vector<PlacemarkState> placemarks;
};

/// Lays the parts out on a scene, and the scene's placemarks (whatever the parts: a placemark is
/// drawn where asked for). A placemark is seen where the ground the pixel under it sees (scene.ground)
/// lies within 2.5 pixel footprints (the ground's spacing between that pixel and its neighbours)
/// plus a metre of the placemark: terrain in front of it hides it. (textScale 0: from the image's height, 13 px text up
/// to 720 rows, 26 px up to 1440...). Parts that cannot be drawn are left out: the scale bar and the read-out's
/// position where the centre sees sky, the legend without a colour map.
FurnitureLayout layoutFurniture(const FurnitureScene& scene, unsigned parts, Notation notation, int textScale = 0);

/// Draws the layout onto an image (the text with Font's pixel font).
void paintFurniture(const FurnitureLayout& layout, Canvas& canvas);

}  // namespace tc::draw
