#pragma once
// Colour layers (issue 4): a colour raster becomes its own tile pyramid beside the heights, in
// STORE/color/NAME.tcs — a store with `texel rgba8-srgb` (docs/STORE.md): its own grid, tile size
// and level count, aligned with the heights by world coordinates, never by sample index. A parent
// texel is the average of its children in linear light, weighted by coverage (alpha).

#include <functional>
#include <string>
#include <vector>

#include "clipmap/PyramidBuilder.h"
#include "layers/ColorImage.h"

namespace tc::clipmap {

/// STORE/color/NAME.tcs
std::string colorLayerDir(const std::string& storeDir, const std::string& name);
/// The colour layers of a store, by name, sorted.
std::vector<std::string> listColorLayers(const std::string& storeDir);

/// Builds the pyramid of `source` at outDir (atomically, as buildStore), out of core: one band
/// of tile rows per level in memory (about 2 x width x tileSize x 4 bytes), so an image of any
/// size builds in bounded memory. `cancel` (may be null) is polled per band of rows, as
/// BuildOptions::cancel.
BuildStats buildColorLayer(layers::ColorSource& source, const std::string& outDir, int tileSize, bool force,
                           const std::atomic<bool>* cancel = nullptr);
/// The same for an image in memory.
BuildStats buildColorLayer(const layers::ColorImage& image, const std::string& outDir, int tileSize, bool force,
                           const std::atomic<bool>* cancel = nullptr);

/// Fills rows [row0, row0 + rows) of level `level` (ceil(width / 2^level) texels a row, sRGB
/// RGBA8, zeroed before: transparent) of a drawn layer.
using DrawLevelRows = std::function<void(int level, int64_t row0, int64_t rows, uint8_t* rgba)>;
/// A colour layer whose every level is drawn afresh by `draw` instead of reduced from the level
/// below (vector overlays: a line stays a line at every level, not averaged into its
/// surroundings); `grid` gives its size, CRS, transform and source name (its rows are not read).
/// Out of core as buildColorLayer.
BuildStats buildDrawnLayer(layers::ColorSource& grid, const DrawLevelRows& draw, const std::string& outDir,
                           int tileSize, bool force, const std::atomic<bool>* cancel = nullptr);

/// One 2x2 reduction of sRGB RGBA8 rows: each parent texel is the coverage-weighted mean of its
/// (up to four) children in linear light, re-encoded to sRGB; its alpha is their mean coverage.
void reduceLinear2x2(const uint8_t* child, int64_t childW, int64_t childRows, uint8_t* parent);

}  // namespace tc::clipmap
