#pragma once
// Colour maps for untextured DSMs (§3.5): height in metres -> linear-light RGB. A map is a list
// of slices [z0, z1) with a colour at each end, interpolated in the table's own colour space as
// GMT does (RGB in sRGB values, or HSV); the built-in map interpolates in linear light. GMT
// `.cpt` tables are read by name or path: continuous and discrete slices, categorical keys,
// B/F/N, COLOR_MODEL RGB/HSV, normalised "master" tables with their RANGE, HARD_HINGE at sea
// level, X11 colour names (layers/X11Colours.h).

#include <array>
#include <iosfwd>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "shaders/ShaderEnums.h"

namespace tc::layers {

using Rgb = std::array<float, 3>;

/// The shader interpolates in the same model (colormap.glsl): the values are ShaderEnums.h's.
enum class ColorModel { LinearRgb = TC_CMAP_LINEAR_RGB, SrgbRgb = TC_CMAP_SRGB_RGB, Hsv = TC_CMAP_HSV };

struct ColorSlice {
  double z0 = 0, z1 = 0;
  Rgb c0{}, c1{};  ///< in the map's model: linear or sRGB 0..1, or HSV (h in degrees, s, v 0..1)
};

struct Colormap {
  std::string name;
  ColorModel model = ColorModel::LinearRgb;
  std::vector<ColorSlice> slices;                  ///< sorted by z0, not overlapping
  Rgb below{}, above{};                            ///< linear light: below the first slice (B), above the last (F)
  bool normalised = false;                         ///< z in [0, 1] or [-1, 1]: stretch to a range before use
  bool hardHinge = false;                          ///< the table's z = 0 is sea level (0 m) whatever the range
  std::optional<std::pair<double, double>> range;  ///< the table's RANGE = lo/hi (default range)

  /// Linear-light colour at height z (metres); what the shader computes.
  Rgb linearAt(double z) const;
  /// This map over metres: a normalised table is stretched to `userRange`, else to the data's
  /// [dataMin, dataMax] as GMT's grdimage does (its RANGE is makecpt's default, kept for
  /// reference) — each side of a hard hinge separately, so z = 0 stays at 0 m; an absolute
  /// table is rescaled only when a userRange is given.
  Colormap fitted(std::optional<std::pair<double, double>> userRange, double dataMin, double dataMax) const;
};

/// The default pseudo-topographic map with bathymetry: deep blues to light cyan below sea level,
/// a hinge at 0 m (0 m and below is water, as SRTM's sea), then green lowlands, yellow-brown
/// uplands, grey rock and white peaks. Land tints are stretched to hMaxM when the data stays
/// below 6500 m, so a 160 m coastal DEM shows its relief.
Colormap builtinTopoColormap(double hMaxM);

/// Parses a GMT colour table; tc::Error "PATH: line N: ..." on anything it cannot read.
Colormap loadCpt(const std::string& path);
/// loadCpt's parser on an open stream (`path` names it in messages and gives the map its name).
Colormap parseCpt(std::istream& in, const std::string& path);

/// `--colormap` argument -> a map: "default" (or empty) is the built-in; an existing path is
/// read; otherwise NAME[.cpt] is looked up in $TERRACAST_CPT_PATH (':'-separated), the repository's
/// data/cpt/ (filled by scripts/fetch_data.sh from Debian's gmt-common) and /usr/share/gmt/cpt,
/// each also in its gmt/ subdirectory.
Colormap resolveColormap(const std::string& nameOrPath, double hMaxM);

/// "LO/HI" (metres) -> a range; tc::Error when it does not parse or LO >= HI.
std::pair<double, double> parseRange(const std::string& s, const std::string& what);

/// sRGB-encoded 0..1 to linear light (IEC 61966-2-1) and back.
float srgbToLinear(float v);
float linearToSrgb(float v);
/// HSV (h in degrees, s, v in 0..1) to RGB 0..1 in the same encoding.
Rgb hsvToRgb(const Rgb& hsv);

}  // namespace tc::layers
