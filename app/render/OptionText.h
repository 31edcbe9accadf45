#pragma once
// Internal to the options model (RenderOptions.cpp, OptionTable.cpp): value text and the table.

#include <string>
#include <vector>

#include "app/render/RenderOptions.h"

namespace tc::render::detail {

inline constexpr const char* kLodNames[] = {"paper", "pixel", "exact", "auto"};  // LodMode's order
inline constexpr const char* kModeNames[] = {"colormap", "textured", "split", "l_low", "l_opt", "l_tex", "steps"};
inline constexpr const char* kRefineNames[] = {"none", "linear", "bicubic", "auto"};  // RefineMode's order
inline constexpr const char* kTraversalNames[] = {"pyramid", "march"};  // Traversal's order
inline constexpr const char* kLodTestNames[] = {"faces", "depth"};     // LodTest's order
inline constexpr const char* kEarthNames[] = {"flat", "globe", "auto"};  // EarthModel's order
static_assert(TC_LOD_EXACT == 2 && TC_MODE_STEPS == 6 && TC_REFINE_BICUBIC == 2, "names follow ShaderEnums.h order");

template <size_t N>
int indexOf(const char* const (&names)[N], const std::string& s) {
  for (size_t i = 0; i < N; ++i)
    if (s == names[i]) return int(i);
  return -1;
}

/// A colour map range's ends (metres): beyond any height, scaled; (HI - LO) stays finite.
inline constexpr double kMaxRangeM = 1e9;
/// The shortest text that reads back to the same double ("1.5", "50", not "5e+01").
std::string fmt(double v);
/// Strict: the whole text is one finite number.
bool parseNumber(const std::string& s, double& out);
/// Every option, in help order (OptionTable.cpp).
std::vector<OptionSpec> makeTable();
/// Whether `v` is a valid text for the option (type, range, choices).
bool checkValue(const OptionSpec& s, const std::string& v);

}  // namespace tc::render::detail
