#pragma once
// The ground of a store for measurements (issue 16: line of sight, profiles): level 0 in memory,
// sampled as the renderer's refined surface, bilinear between the cell centres (nodata cells are
// no ground); heights above the geoid made ellipsoidal with EGM96 (PROJ, proj-data's grid) where
// a measurement needs them so. Any CRS the store has.

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "clipmap/Store.h"
#include "geo/Georef.h"

namespace tc::measure {

/// Level 0 of a store, sampled as the renderer's refined surface: all of it in memory, or only
/// the tiles that the samples touch (a line of sight or a profile across a store of any size).
class GroundModel {
 public:
  /// Whole: level 0 read at once (the viewshed's many threads sample it). Tiles: each level-0
  /// tile read when a sample first needs it and kept (up to ~256 MB, then the cache starts
  /// afresh); the store must outlive the model, and one thread samples it.
  enum class Load { Whole, Tiles };
  /// `seaSurface`: the sea's surface is ground, not its floor: heights below mean sea level are
  /// raised to it (0 in a geoid store; EGM96's geoid at the cell in an ellipsoidal one), for
  /// stores with bathymetry (ETOPO5) where a sight line over the sea would otherwise pass under water.
  /// Throws tc::Error naming the store and tile for a damaged tile (Tiles: when it is sampled).
  explicit GroundModel(const clipmap::Store& store, bool seaSurface = false, Load load = Load::Whole);
  /// The level-0 tiles read so far (Load::Tiles; 0 for Whole).
  int64_t tilesRead() const { return tilesRead_; }
  /// The ground height (metres above the ellipsoid) at a place: bilinear between the four cell centres around it
  /// (clamped at the grid's edges, wrapped across a 360-degree grid's seam); where some of the
  /// four are nodata, the nearest cell's height; NaN where that is nodata or off the grid.
  double heightAt(const geo::LatLon& ll) const;
  /// The same in the store's own heights (above the geoid where `info` says so): no EGM96.
  double storeHeightAt(const geo::LatLon& ll) const;
  /// The same at the place's grid point g (gridOf(ll)): one CRS transform for both uses.
  double heightAtGrid(glm::dvec2 g, const geo::LatLon& ll) const;
  double storeHeightAtGrid(glm::dvec2 g) const;
  /// The place's level-0 grid point (far off the grid where the CRS has no answer).
  glm::dvec2 gridOf(const geo::LatLon& ll) const;
  /// Whether the grid holds the place (its closed extent).
  bool holds(const geo::LatLon& ll) const;
  /// The smaller side (metres) of the level-0 cell at a place.
  double cellMetresAt(const geo::LatLon& ll) const;
  const geo::Georef& georef() const { return georef_; }
  int64_t width() const { return width_; }
  int64_t height() const { return height_; }
  /// Columns in 360 degrees where the grid wraps the globe (0: it does not).
  int64_t wrapColumns() const { return wrap_; }
  /// The store's heights are above the geoid (EGM96 makes them ellipsoidal).
  bool geoid() const { return geoid_; }
  /// The store's height of level-0 cell (col, row): wrapped across a 360-degree grid's seam,
  /// clamped at its edges; NaN on nodata.
  double cell(int64_t col, int64_t row) const { return sample(col, row); }

 private:
  double sample(int64_t col, int64_t row) const;
  double tileSample(int64_t col, int64_t row) const;
  void raiseToSea(float* h, int64_t col0, int64_t row0, int64_t w, int64_t rows, int64_t stride) const;
  bool onGrid(glm::dvec2 g) const;
  geo::Georef georef_;
  bool geoid_ = false;  ///< the store's heights are above the geoid
  bool sea_ = false;
  int64_t width_ = 0, height_ = 0, wrap_ = 0;
  std::vector<float> h_;  ///< Load::Whole: level 0
  // Load::Tiles: the store, the tiles read (by tx + ty * tilesX), the last one sampled.
  const clipmap::Store* store_ = nullptr;
  int tileW_ = 0, tileH_ = 0;
  int64_t tilesX_ = 0;
  mutable std::unordered_map<int64_t, std::vector<float>> tiles_;
  mutable int64_t lastKey_ = -1;
  mutable const float* last_ = nullptr;
  mutable int64_t tilesRead_ = 0;
};

}  // namespace tc::measure
