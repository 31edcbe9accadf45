#pragma once
// The options model: every render, image and streaming option in one table (name, type, unit,
// default, valid range, help). The command line (app/cli), the screenshot sidecar's JSON, the
// viewer's HUD and script commands all read and write RenderOptions through this table, so a bad
// value anywhere is the same one-line error: "--NAME: 'VALUE' is not ... (valid: RANGE)".
//
// Adding an option: a field in RenderOptions, one row in optionTable() (RenderOptions.cpp), and
// its use (a shader parameter in render/ShaderParams.h, or the caster, or the clipmap config).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "app/draw/Furniture.h"
#include "app/render/DisplayTransform.h"
#include "clipmap/ClipmapCache.h"
#include "shaders/ShaderEnums.h"

namespace tc::render {

/// §3.4: where a ray stops descending. Auto (the default): from --max-error (effectiveLod).
enum class LodMode { Paper = TC_LOD_PAPER, Pixel = TC_LOD_PIXEL, Exact = TC_LOD_EXACT, Auto = 3 };
/// What a hit pixel shows (issue 4): the colour map, the imagery, both, the paper's Fig. 5 level
/// views, or a heat map of traversal steps per ray.
enum class ViewMode {
  Colormap = TC_MODE_COLORMAP,
  Textured = TC_MODE_TEXTURED,
  Split = TC_MODE_SPLIT,
  LLow = TC_MODE_L_LOW,
  LOpt = TC_MODE_L_OPT,
  LTex = TC_MODE_L_TEX,
  Steps = TC_MODE_STEPS
};
/// §3.6 surface refinement (shaders/refine.glsl; the CPU reference's Refine.h).
/// Auto (the default): per hit, linear where the hit cell covers more than --max-error pixels on
/// screen, none elsewhere (on the globe too; the globe refines linear only: bicubic casts a geographic store flat).
enum class RefineMode {
  None = TC_REFINE_NONE,
  Linear = TC_REFINE_LINEAR,
  Bicubic = TC_REFINE_BICUBIC,
  Auto = TC_REFINE_AUTO
};
/// The walk (issue 14): the max pyramid, or bench sweep's baseline (a), level 0 marched in steps of
/// half a cell (relief mapping: no pyramid, no LOD; the flat and curved frames only).
enum class Traversal { Pyramid = TC_TRAVERSAL_PYRAMID, March = TC_TRAVERSAL_MARCH };
/// How the walk measures a cell against the LOD rule (issue 14's A/B of l_opt's cost): the
/// paper's projected faces per box, or a per-level depth threshold computed once a frame from an
/// upper bound of the face area at a depth (never coarser than faces; flat and curved frames).
enum class LodTest { Faces = TC_LOD_TEST_FACES, Depth = TC_LOD_TEST_DEPTH };
/// The earth model (issue 12, docs/GLOBE.md): the flat local frame, rays on the WGS84 ellipsoid
/// (shaders/globe.glsl; geographic stores), or auto, the default: the globe for a geographic
/// store, the flat frame for a projected one (render::earthFor decides, per store).
enum class EarthModel { Flat = 0, Globe = 1, Auto = 2 };

LodMode parseLodMode(const std::string& s);  ///< throws tc::Error naming the choices
ViewMode parseViewMode(const std::string& s);
RefineMode parseRefineMode(const std::string& s);
EarthModel parseEarthModel(const std::string& s);
const char* toString(LodMode m);
const char* toString(ViewMode m);
const char* toString(RefineMode m);
const char* toString(EarthModel m);
const char* toString(Traversal t);
const char* toString(LodTest t);
struct RenderOptions;
/// The rule the shader runs: auto is the pixel rule biased by log2(max-error), so a level-l
/// cell ends the descent when it covers at most max-error pixels (exact at max-error 0).
LodMode effectiveLod(const RenderOptions& o);
/// The bias that rule runs with: lodBias, plus log2(max-error) for auto.
double effectiveLodBias(const RenderOptions& o);

/// "lod auto, refine auto, max-error 1 px" (what render and the HUD say a frame was cast with).
std::string accuracyText(const RenderOptions& o);

/// The view modes that need a colour layer.
bool needsColorLayer(ViewMode m);

/// One colour layer of the stack (--layers NAME[:OPACITY][:off]).
struct LayerChoice {
  std::string name;     ///< STORE/color/NAME.tcs
  double opacity = 1;   ///< 0..1, times the layer's own coverage (alpha)
  bool visible = true;  ///< off: kept (resident, in the HUD's list) but not drawn
  bool operator==(const LayerChoice&) const = default;
};
/// At most this many colour layers are drawn at once (shaders/params.glsl's MAX_COLOR_LAYERS).
inline constexpr int kMaxDrawnLayers = 4;
/// "a,b:0.5,c:0.3:off": bottom first. Throws tc::Error "--layers: ..." naming the bad part.
std::vector<LayerChoice> parseLayers(const std::string& text);
/// The canonical text parseLayers reads back identically ("" for none).
std::string formatLayers(const std::vector<LayerChoice>& layers);

struct RenderOptions {
  RenderOptions();  ///< the defaults (reader and copy threads from the core count)
  // Image.
  double fovDeg = 50;  ///< vertical field of view
  int width = 1280, height = 720;
  // Traversal.
  /// The one accuracy knob (issue 14): the largest screen-space geometric error accepted, in
  /// pixels. With lod and refine at auto it decides, per ray, where the descent stops (a cell
  /// of at most this many pixels), where the hit is refined (a cell of more) and, with earth
  /// auto, whether a projected store's frame is curved (the flat frame's error over half of it).
  double maxErrorPx = 1;
  LodMode lod = LodMode::Auto;
  double lodBias = 0;  ///< added to the rule's level, auto's included
  double heightScale = 1;
  int stepCap = 0;      ///< 0 = the paper's 2 * max(n, m)
  int activeTiles = 0;  ///< static renders: 0 = every tile resident; else an N x N active area per level
  RefineMode refine = RefineMode::Auto;
  int refineSteps = 0;  ///< bicubic: fixed steps through a cell's box; 0 = from the cell's size on screen / max-error
  EarthModel earth = EarthModel::Auto;  ///< globe: geographic stores only; auto: the globe where it can be
  Traversal traversal = Traversal::Pyramid;
  LodTest lodTest = LodTest::Faces;
  // Shading and colour.
  ViewMode mode = ViewMode::Colormap;
  double sunAzimuthDeg = 315, sunElevationDeg = 40, ambient = 0.30;
  bool shade = true;                 ///< hillshade; off = flat colours
  std::string colormap = "default";  ///< built-in, a GMT .cpt path, or a table name (layers/Colormap.h)
  std::optional<std::pair<double, double>> colormapRange;  ///< metres; stretches the table
  /// The colour layers drawn over the colour map, bottom first; empty = every colour layer of the
  /// store, coarsest at the bottom, opaque (resolveLayers).
  std::vector<LayerChoice> layers;
  DisplayOptions display;  ///< OCIO display transform (built-in sRGB by default)
  // Map furniture (issue 16): draw::FurniturePart bits; renders draw none unless asked, the viewer
  // its own default (ViewCommand); the notation of the read-out and the viewer's cursor.
  unsigned furniture = 0;
  draw::Notation coords = draw::Notation::Decimal;
  std::vector<draw::Placemark> placemarks;  ///< drawn where seen, whatever `furniture` says
  std::string placemarksFile;  ///< an OGR file of named points, more placemarks (render::placemarksOf reads it)
  // Streaming. Stream through the clipmap (active/clip areas, reader threads, per-frame upload
  // budget) instead of making every tile resident. Fixed at construction of a RayCaster.
  bool streaming = false;
  clipmap::ClipmapConfig clip;
  int uploadThreads = 1;  ///< threads copying a frame's tiles into the upload ring (GL thread included)
};

/// How an option is written: its value's shape on the command line and in JSON.
enum class OptionType {
  Real,    ///< a finite number in [min, max]
  Int,     ///< an integer in [min, max]
  Choice,  ///< one of `choices`
  OnOff,   ///< on | off (JSON: true | false)
  Flag,    ///< present or not (CLI: --NAME with no value; JSON: true | false)
  Text,    ///< free text (a name or a path); `nonEmpty` refuses ""
  Size,    ///< WIDTHxHEIGHT, each in [min, max]
  Sun,     ///< AZIMUTH,ELEVATION in degrees
  Range,   ///< LO/HI (metres), or "auto"
};

/// Where an option may be set.
enum OptionScope : unsigned {
  kCli = 1,     ///< render / view / bench command lines
  kJson = 2,    ///< stored in and read from the screenshot sidecar
  kScript = 4,  ///< `set NAME VALUE` in a viewer script or the HUD
};

struct OptionSpec {
  const char* name;   ///< "lod-bias": CLI --lod-bias, JSON "lod_bias", script "set lod-bias"
  const char* group;  ///< help section
  OptionType type;
  const char* unit;  ///< "deg", "m", "MiB", ... ("" for none)
  const char* help;
  double min = 0, max = 0;             ///< Real, Int, Size
  std::vector<const char*> choices{};  ///< Choice
  unsigned scope = kCli | kJson | kScript;
  bool nonEmpty = false;  ///< Text
  std::string (*get)(const RenderOptions&) = nullptr;
  void (*set)(RenderOptions&, const std::string&) = nullptr;  ///< the checked text, parsed

  std::string jsonKey() const;     ///< '-' -> '_'
  std::string validRange() const;  ///< "-16..16", "paper, pixel, exact", "on, off", ...
  /// Parses and checks `value`, then stores it; throws tc::Error "--NAME: 'VALUE' ... (valid: ...)".
  void apply(RenderOptions& o, const std::string& value) const;
  std::string value(const RenderOptions& o) const { return get(o); }
};

/// Every option, in help order.
const std::vector<OptionSpec>& optionTable();
/// By name ("lod-bias", "--lod-bias" or "lod_bias"); null if none.
const OptionSpec* findOption(std::string_view name);
/// The option nearest to a misspelt name (edit distance), for "did you mean" hints; "" if none close.
std::string nearestOption(std::string_view name, unsigned scope);
/// The candidate nearest to a misspelt name (leading dashes ignored); "" if none is close.
std::string nearestName(std::string_view name, const std::vector<std::string>& candidates);
/// Checks what no single option can: the clip area holds the active area.
void validate(const RenderOptions& o);
/// Checks the options against a store: a named colour layer exists, a mode that needs one has one.
void validateFor(const RenderOptions& o, const std::string& storePath);
/// The stack a store draws with these options: o.layers, or (empty) every colour layer of the
/// store, coarsest at the bottom (the finest kMaxDrawnLayers where it has more), opaque.
/// Throws tc::Error for a name the store lacks or more than kMaxDrawnLayers layers.
std::vector<LayerChoice> resolveLayers(const RenderOptions& o, const std::string& storePath);
/// validateFor for stores cast together (a StoreStack): each named layer in one of them at
/// least, and some colour layer among them for a mode that needs one.
void validateForStores(const RenderOptions& o, const std::vector<std::string>& storePaths);
/// The options store `storePath` is cast with among others: the named layers it has (the rest
/// are other stores'); a mode that drapes colour on a store with none of them is its colour map.
RenderOptions optionsForStore(const RenderOptions& o, const std::string& storePath);
/// The same from the store's colour layer names (clipmap::listColorLayers), read once by the caller.
RenderOptions optionsForStore(const RenderOptions& o, const std::vector<std::string>& layerNames);
/// Sets one option by name; unknown names and bad values throw one-line tc::Errors.
void setOption(RenderOptions& o, std::string_view name, const std::string& value);
/// The canonical text of an option's current value (what `apply` reads back identically).
std::string optionValue(const RenderOptions& o, std::string_view name);

}  // namespace tc::render
