#pragma once
// The rules for the directories `terracast build` writes (issue 11): what counts as a build in
// progress (never opened as a store), what --force may replace (only a store), and the colour
// layers a --force rebuild keeps.

#include <string>

#include "geo/Georef.h"

namespace tc::clipmap {

/// True when a component of `path` is a build's working directory, NAME.partial-PID or
/// NAME.color-partial-PID: complete or not, it is never opened as a store (a build killed just
/// before its final rename leaves one with every file in it).
bool isPartialPath(const std::string& path);

/// The same grid CRS as far as alignment goes (kind, UTM zone, hemisphere; not the EPSG code or name).
bool sameCrs(const geo::Crs& a, const geo::Crs& b);

/// What --force may replace: a directory holding a manifest that parses (a height store or a
/// colour layer). Throws tc::Error "DIR: ..." saying what to do otherwise; nothing is touched.
void requireReplaceableStore(const std::string& dir);

/// For a --force rebuild of `oldStore` with heights in `crs`: throws tc::Error naming the colour
/// layers that are in another CRS (they would not line up) and what to do.
void checkColorLayersFit(const std::string& oldStore, const geo::Crs& crs);

/// Puts oldStore/color/ (every layer, as it is) into newStore/color/, by hard links where the
/// file system allows (the files are never rewritten in place), else by copies.
void carryColorLayers(const std::string& oldStore, const std::string& newStore);

}  // namespace tc::clipmap
