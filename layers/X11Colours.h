#pragma once
// The X11 colour names (X.Org's rgb.txt, compiled in: layers/X11Colours.inc, made by
// scripts/gen_x11_colours.py), as GMT colour tables and README's "X11 names" use them.

#include <array>
#include <optional>
#include <string_view>

namespace tc::layers {

/// sRGB 0..255 of an X11 colour name, case- and space-insensitive ("SeaGreen", "sea green");
/// nullopt for a name X11 does not have. Any thread.
std::optional<std::array<int, 3>> x11Colour(std::string_view name);

}  // namespace tc::layers
