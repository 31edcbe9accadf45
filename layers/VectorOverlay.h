#pragma once
// Vector overlays (issue 16): lines and polygons from any OGR source (GeoJSON, Shapefile,
// GeoPackage, KML, ...; any CRS) drawn into an RGBA colour layer on a grid of the heights' CRS.
// Each pyramid level is rasterized afresh at its own texel size (clipmap::buildDrawnLayer), so a
// 2 px line is 2 px wide at every level instead of fading into its surroundings. GDAL's
// rasterizer draws the lines (every texel they touch) and fills the polygons (texels whose centre
// is inside); a line wider than a texel is the touched texels dilated by a disc.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geo/Georef.h"

namespace tc::layers {

struct VectorStyle {
  std::array<uint8_t, 4> stroke{255, 215, 0, 255};  ///< sRGB + alpha of lines and polygon outlines
  double width = 2;                                 ///< of a line, in texels or (widthMetres) metres
  bool widthMetres = false;
  bool filled = false;  ///< polygons filled with `fill`
  std::array<uint8_t, 4> fill{255, 255, 255, 128};
  double opacity = 1;  ///< multiplies every alpha
};

/// `stroke=COLOUR,width=N[px|m],fill=COLOUR|none,opacity=A` in any order, each optional; a
/// COLOUR is #RRGGBB, #RRGGBBAA or an X11 name. Throws tc::Error "--vector-style: ..." naming what
/// is wrong.
VectorStyle parseVectorStyle(const std::string& text);

class VectorOverlay {
 public:
  /// Reads the features of every layer of `path` that meet `area` (x min, y min, x max, y max in
  /// `crs`: the store's extent), cut to it (with a margin), into `crs` (a layer without a CRS is
  /// taken as WGS 84 longitude/latitude, as GeoJSON's). A feature the CRS cannot take (beyond a
  /// zone's domain) is skipped and counted. Throws tc::Error naming the file when OGR cannot open
  /// it, nothing drawable meets the area, or a layer's CRS cannot be transformed at all.
  VectorOverlay(const std::string& path, const VectorStyle& style, const geo::Crs& crs,
                const std::array<double, 4>& area);
  ~VectorOverlay();
  VectorOverlay(const VectorOverlay&) = delete;
  VectorOverlay& operator=(const VectorOverlay&) = delete;

  /// Draws rows [row0, row0 + rows) of a grid with transform `t` (the CRS's units; a level's),
  /// `width` texels a row, `texelMetres` the texel's size on the ground (for widths in metres),
  /// into `rgba` (sRGB RGBA8, transparent where nothing is drawn).
  void draw(const geo::GeoTransform& t, double texelMetres, int64_t width, int64_t row0, int64_t rows,
            uint8_t* rgba) const;

  size_t lines() const;
  size_t skipped() const;  ///< features that could not be transformed into the CRS
  size_t polygons() const;
  /// The features' extent in the CRS (x min, y min, x max, y max).
  std::array<double, 4> extent() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tc::layers
