// The options table: one row per option (see RenderOptions.h and docs/ARCHITECTURE.md).
#include <cmath>
#include <cstdlib>

#include "app/render/OptionText.h"
#include "geo/Error.h"

namespace tc::render::detail {

namespace {

constexpr double kMiB = 1048576.0;

// Value parsers shared by the table's setters; each returns the parsed value of text that
// checkValue accepted (so parseNumber succeeds: the same strict parser read it there).
double real(const std::string& v) {
  double x = 0;
  parseNumber(v, x);
  return x;
}
int integer(const std::string& v) { return int(real(v)); }
std::pair<double, double> pair(const std::string& v, char sep) {
  const size_t k = v.find(sep);
  return {real(v.substr(0, k)), real(v.substr(k + 1))};
}
std::string onOff(bool b) { return b ? "on" : "off"; }
std::string mib(uint64_t bytes) { return fmt(double(bytes) / kMiB); }
uint64_t bytes(const std::string& v) { return uint64_t(std::llround(real(v) * kMiB)); }

/// Runs a parser whose errors do not name the option, naming it: "--NAME: ...".
template <class F>
void named(const char* option, F parse) {
  try {
    parse();
  } catch (const std::exception& e) {
    throw Error(std::string("--") + option + ": " + e.what());
  }
}

using O = RenderOptions;
using T = OptionType;
constexpr unsigned kAll = kCli | kJson | kScript, kCliJson = kCli | kJson;

}  // namespace

std::vector<OptionSpec> makeTable() {
  std::vector<OptionSpec> t = {
      // Image.
      {"fov",
       "image",
       T::Real,
       "deg",
       "vertical field of view",
       1,
       170,
       {},
       kAll,
       false,
       [](const O& o) { return fmt(o.fovDeg); },
       [](O& o, const std::string& v) { o.fovDeg = real(v); }},
      {"size",
       "image",
       T::Size,
       "px",
       "image size WIDTHxHEIGHT",
       1,
       16384,
       {},
       kCliJson,
       false,
       [](const O& o) { return std::to_string(o.width) + "x" + std::to_string(o.height); },
       [](O& o, const std::string& v) {
         const auto p = pair(v, 'x');
         o.width = int(p.first);
         o.height = int(p.second);
       }},
      // Traversal (§3.1-3.4, §3.6).
      {"max-error",
       "traversal",
       T::Real,
       "px",
       "the largest screen-space error accepted: rays stop descending at cells of at most this size on screen "
       "(--lod auto), hits on larger cells are refined (--refine auto), a projected store's frame is curved where "
       "flat would be off by half of it (--earth auto); 0 = exact with refinement everywhere (docs/ACCURACY.md)",
       0,
       64,
       {},
       kAll,
       false,
       [](const O& o) { return fmt(o.maxErrorPx); },
       [](O& o, const std::string& v) { o.maxErrorPx = real(v); }},
      {"lod",
       "traversal",
       T::Choice,
       "",
       "level-of-detail rule: auto (from --max-error), the paper's, the pixel rule (cells of about a pixel), or "
       "level 0 everywhere",
       0,
       0,
       {kLodNames[3], kLodNames[0], kLodNames[1], kLodNames[2]},
       kAll,
       false,
       [](const O& o) { return std::string(toString(o.lod)); },
       [](O& o, const std::string& v) { o.lod = LodMode(indexOf(kLodNames, v)); }},
      {"lod-bias",
       "traversal",
       T::Real,
       "levels",
       "added to the LOD rule's level (positive: coarser)",
       -16,
       16,
       {},
       kAll,
       false,
       [](const O& o) { return fmt(o.lodBias); },
       [](O& o, const std::string& v) { o.lodBias = real(v); }},
      {"height-scale",
       "traversal",
       T::Real,
       "x",
       "vertical exaggeration of the heights",
       0.001,
       10000,
       {},
       kAll,
       false,
       [](const O& o) { return fmt(o.heightScale); },
       [](O& o, const std::string& v) { o.heightScale = real(v); }},
      {"step-cap",
       "traversal",
       T::Int,
       "steps",
       "traversal steps per ray before giving up (0 = 2 max(n, m), the paper's)",
       0,
       10000000,
       {},
       kAll,
       false,
       [](const O& o) { return std::to_string(o.stepCap); },
       [](O& o, const std::string& v) { o.stepCap = integer(v); }},
      {"refine",
       "traversal",
       T::Choice,
       "",
       "surface refinement at the hit (§3.6): auto (linear where the hit cell covers more than --max-error pixels, "
       "none elsewhere and on the globe), none, linear or bicubic",
       0,
       0,
       {kRefineNames[3], kRefineNames[0], kRefineNames[1], kRefineNames[2]},
       kAll,
       false,
       [](const O& o) { return std::string(toString(o.refine)); },
       [](O& o, const std::string& v) { o.refine = RefineMode(indexOf(kRefineNames, v)); }},
      {"traversal",
       "traversal",
       T::Choice,
       "",
       "the walk: the max pyramid (§3.3-3.4), or march: level 0 in uniform steps of half a cell with early exit, "
       "the relief-mapping baseline of bench sweep (no pyramid, no LOD; flat or curved frame)",
       0,
       0,
       {kTraversalNames[0], kTraversalNames[1]},
       kAll,
       false,
       [](const O& o) { return std::string(toString(o.traversal)); },
       [](O& o, const std::string& v) { o.traversal = Traversal(indexOf(kTraversalNames, v)); }},
      {"lod-test",
       "traversal",
       T::Choice,
       "",
       "how a cell is measured against the LOD rule: faces (the paper's: the largest projected face of the cell's "
       "box) or depth (a distance per level, once a frame, from a bound of that face at a depth: never coarser; "
       "flat or curved frame)",
       0,
       0,
       {kLodTestNames[0], kLodTestNames[1]},
       kAll,
       false,
       [](const O& o) { return std::string(toString(o.lodTest)); },
       [](O& o, const std::string& v) { o.lodTest = LodTest(indexOf(kLodTestNames, v)); }},
      {"earth",
       "traversal",
       T::Choice,
       "",
       "earth model: auto (the globe for a geographic store; for a projected one its frame curved where that "
       "moves a pixel), globe (rays on the WGS84 ellipsoid; a projected store: curved always; docs/GLOBE.md) or "
       "flat (the store's local frame, as before the globe)",
       0,
       0,
       {kEarthNames[2], kEarthNames[1], kEarthNames[0]},
       kAll,
       false,
       [](const O& o) { return std::string(toString(o.earth)); },
       [](O& o, const std::string& v) { o.earth = EarthModel(indexOf(kEarthNames, v)); }},
      {"refine-steps",
       "traversal",
       T::Int,
       "steps",
       "bicubic refinement: fixed steps through a cell's box (0 = the cell's size on screen over --max-error, 2..64)",
       0,
       256,
       {},
       kAll,
       false,
       [](const O& o) { return std::to_string(o.refineSteps); },
       [](O& o, const std::string& v) { o.refineSteps = integer(v); }},
      {"active",
       "traversal",
       T::Int,
       "tiles",
       "a still without --stream: keep only an N x N active area per level resident (0 = every tile)",
       0,
       4096,
       {},
       kCliJson,
       false,
       [](const O& o) { return std::to_string(o.activeTiles); },
       [](O& o, const std::string& v) { o.activeTiles = integer(v); }},
      // Shading and colour (issue 4).
      {"mode",
       "shading",
       T::Choice,
       "",
       "what a hit shows: colour map, imagery, both, level views, steps per ray",
       0,
       0,
       {kModeNames[0], kModeNames[1], kModeNames[2], kModeNames[3], kModeNames[4], kModeNames[5], kModeNames[6]},
       kAll,
       false,
       [](const O& o) { return std::string(toString(o.mode)); },
       [](O& o, const std::string& v) { o.mode = ViewMode(indexOf(kModeNames, v)); }},
      {"colormap",
       "shading",
       T::Text,
       "",
       "colour table: default, a GMT .cpt path, or a table name (globe, etopo1...)",
       0,
       0,
       {},
       kAll,
       true,
       [](const O& o) { return o.colormap; },
       [](O& o, const std::string& v) { o.colormap = v; }},
      {"colormap-range",
       "shading",
       T::Range,
       "m",
       "heights the colour table is stretched to (auto: the data's)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) {
         return o.colormapRange ? fmt(o.colormapRange->first) + "/" + fmt(o.colormapRange->second)
                                : std::string("auto");
       },
       [](O& o, const std::string& v) {
         if (v == "auto")
           o.colormapRange.reset();
         else
           o.colormapRange = pair(v, '/');
       }},
      {"sun",
       "shading",
       T::Sun,
       "deg",
       "sun azimuth (clockwise from north) and elevation",
       -360,
       360,
       {},
       kAll,
       false,
       [](const O& o) { return fmt(o.sunAzimuthDeg) + "," + fmt(o.sunElevationDeg); },
       [](O& o, const std::string& v) {
         const auto p = pair(v, ',');
         o.sunAzimuthDeg = p.first;
         o.sunElevationDeg = p.second;
       }},
      {"ambient",
       "shading",
       T::Real,
       "",
       "ambient light fraction",
       0,
       1,
       {},
       kAll,
       false,
       [](const O& o) { return fmt(o.ambient); },
       [](O& o, const std::string& v) { o.ambient = real(v); }},
      {"shade",
       "shading",
       T::OnOff,
       "",
       "hillshade (off: flat colours)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return onOff(o.shade); },
       [](O& o, const std::string& v) { o.shade = v == "on"; }},
      {"layers",
       "shading",
       T::Text,
       "",
       "colour layers to drape, bottom first: NAME[:OPACITY][:off],... (STORE/color/NAME.tcs; "
       "empty: every layer of the store, coarsest at the bottom)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return formatLayers(o.layers); },
       [](O& o, const std::string& v) { o.layers = parseLayers(v); }},
      // Map furniture (issue 16).
      {"furniture",
       "map furniture",
       T::Text,
       "",
       "what is drawn over the image: none, all, or a comma list of legend (the colour map, in metres), scale "
       "(a scale bar at the centre), north (an arrow), readout (the centre's position and height, the camera's "
       "height above ground and heading)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return draw::formatFurniture(o.furniture); },
       [](O& o, const std::string& v) {
         named("furniture", [&] {
           o.furniture = draw::parseFurniture(v, [](const std::string& bad, const std::vector<std::string>& names) {
             return nearestName(bad, names);
           });
         });
       }},
      {"placemark",
       "map furniture",
       T::Text,
       "",
       "a labelled place LAT,LON,TEXT (decimal degrees), drawn on the ground where the ray cast sees it, hidden "
       "behind terrain, labels decluttered in the order given; give it again for more (scripts and sidecars: "
       "';' between places)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return draw::formatPlacemarks(o.placemarks); },
       [](O& o, const std::string& v) { named("placemark", [&] { o.placemarks = draw::parsePlacemarks(v); }); }},
      {"placemarks",
       "map furniture",
       T::Text,
       "",
       "an OGR vector file of points (GeoJSON, Shapefile, GeoPackage, KML; any CRS), each a placemark named by "
       "its field 'name' (or its first text field); drawn after the --placemark ones",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return o.placemarksFile; },
       [](O& o, const std::string& v) { o.placemarksFile = v; }},
      {"coords",
       "map furniture",
       T::Choice,
       "",
       "how positions are written in the read-out and the viewer's cursor: decimal degrees, DMS, UTM/UPS or MGRS",
       0,
       0,
       {draw::kNotationNames[0], draw::kNotationNames[1], draw::kNotationNames[2], draw::kNotationNames[3]},
       kAll,
       false,
       [](const O& o) { return std::string(draw::toString(o.coords)); },
       [](O& o, const std::string& v) { o.coords = draw::parseNotation(v); }},
      // Colour management (OpenColorIO).
      {"ocio-config",
       "colour management",
       T::Text,
       "",
       "OCIO config file (empty: $OCIO, else built-in sRGB)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return o.display.config; },
       [](O& o, const std::string& v) { o.display.config = v; }},
      {"display",
       "colour management",
       T::Text,
       "",
       "OCIO display (empty: the config's default)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return o.display.display; },
       [](O& o, const std::string& v) { o.display.display = v; }},
      {"view",
       "colour management",
       T::Text,
       "",
       "OCIO view (empty: the config's default)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return o.display.view; },
       [](O& o, const std::string& v) { o.display.view = v; }},
      {"ocio-input",
       "colour management",
       T::Text,
       "",
       "the renderer's working space in the config (empty: scene_linear)",
       0,
       0,
       {},
       kAll,
       false,
       [](const O& o) { return o.display.input; },
       [](O& o, const std::string& v) { o.display.input = v; }},
      // Streaming (issue 3).
      {"stream",
       "streaming",
       T::Flag,
       "",
       "a still: stream through the clipmap until settled (view and bench always do)",
       0,
       0,
       {},
       kCliJson,
       false,
       [](const O& o) { return onOff(o.streaming); },
       [](O& o, const std::string& v) { o.streaming = v == "on"; }},
      {"active-area",
       "streaming",
       T::Int,
       "tiles",
       "active area per level, tiles per side (in VRAM)",
       1,
       64,
       {},
       kCliJson,
       false,
       [](const O& o) { return std::to_string(o.clip.activeTiles); },
       [](O& o, const std::string& v) { o.clip.activeTiles = integer(v); }},
      {"clip-area",
       "streaming",
       T::Int,
       "tiles",
       "clip area per level, tiles per side (in RAM, >= active area)",
       1,
       64,
       {},
       kCliJson,
       false,
       [](const O& o) { return std::to_string(o.clip.clipTiles); },
       [](O& o, const std::string& v) { o.clip.clipTiles = integer(v); }},
      {"ram-budget",
       "streaming",
       T::Real,
       "MiB",
       "clip-area memory limit (0 = unchecked)",
       0,
       1e9,
       {},
       kCliJson,
       false,
       [](const O& o) { return mib(o.clip.ramBudgetBytes); },
       [](O& o, const std::string& v) { o.clip.ramBudgetBytes = bytes(v); }},
      {"vram-budget",
       "streaming",
       T::Real,
       "MiB",
       "active-area GPU memory limit (0 = unchecked)",
       0,
       1e9,
       {},
       kCliJson,
       false,
       [](const O& o) { return mib(o.clip.vramBudgetBytes); },
       [](O& o, const std::string& v) { o.clip.vramBudgetBytes = bytes(v); }},
      {"upload-budget",
       "streaming",
       T::Real,
       "MiB",
       "tile bytes uploaded per frame (at least one tile)",
       0.001,
       1e6,
       {},
       kCliJson,
       false,
       [](const O& o) { return mib(o.clip.uploadBytesPerFrame); },
       [](O& o, const std::string& v) { o.clip.uploadBytesPerFrame = bytes(v); }},
      {"workers",
       "streaming",
       T::Int,
       "threads",
       "tile reader threads (default: a quarter of the cores, 2..4)",
       1,
       64,
       {},
       kCliJson,
       false,
       [](const O& o) { return std::to_string(o.clip.workers); },
       [](O& o, const std::string& v) { o.clip.workers = integer(v); }},
      {"upload-threads",
       "streaming",
       T::Int,
       "threads",
       "threads copying tiles into the upload ring (default: a quarter of the cores, 1..4)",
       1,
       64,
       {},
       kCliJson,
       false,
       [](const O& o) { return std::to_string(o.uploadThreads); },
       [](O& o, const std::string& v) { o.uploadThreads = integer(v); }},
  };
  return t;
}

bool checkValue(const OptionSpec& s, const std::string& v) {
  double x = 0, y = 0;
  switch (s.type) {
    case T::Real:
      return parseNumber(v, x) && x >= s.min && x <= s.max;
    case T::Int:
      return parseNumber(v, x) && x == std::floor(x) && x >= s.min && x <= s.max;
    case T::Choice:
      return std::any_of(s.choices.begin(), s.choices.end(), [&](const char* c) { return v == c; });
    case T::OnOff:
    case T::Flag:
      return v == "on" || v == "off";
    case T::Text:
      return !(s.nonEmpty && v.empty()) && v.find('\n') == std::string::npos;
    case T::Size:
    case T::Sun:
    case T::Range: {
      if (s.type == T::Range && v == "auto") return true;
      const char sep = s.type == T::Size ? 'x' : s.type == T::Sun ? ',' : '/';
      const size_t k = v.find(sep);
      if (k == std::string::npos || !parseNumber(v.substr(0, k), x) || !parseNumber(v.substr(k + 1), y)) return false;
      if (s.type == T::Size)
        return x == std::floor(x) && y == std::floor(y) && x >= s.min && y >= s.min && x <= s.max && y <= s.max;
      if (s.type == T::Sun) return x >= s.min && x <= s.max && y >= -90 && y <= 90;
      return x < y && std::abs(x) <= kMaxRangeM && std::abs(y) <= kMaxRangeM;
    }
  }
  return false;
}

}  // namespace tc::render::detail
