#pragma once
// A viewshed (issue 16): which level-0 cells around an observer it sees. Every cell centre within
// the radius is a target; its line of sight is tested exactly against the ground lineOfSight
// uses (level 0 bilinear between cell centres, the line straight in ECEF, bent by refraction):
// the line is cut at every patch edge of that surface, and on each patch the clearance is a
// quadratic in the line's parameter (bilinear ground along a straight track, a linear line), so
// its minimum is found in closed form, not sampled. The track's geodetic place and height are
// exact (GeographicLib, PROJ) at a node about every level-0 cell and linear between (off by
// under 0.1 mm over a 100 m cell). On the CPU, on every core.

#include <cstdint>
#include <string>
#include <vector>

#include "app/measure/Ground.h"

namespace tc::measure {

struct ViewshedSpec {
  geo::LatLon observer;
  double observerHeightM = 2;  ///< above the ground (above the ellipsoid with `absolute`)
  double targetHeightM = 0;    ///< above the ground at every target
  bool absolute = false;
  double radiusM = 10000;  ///< along the geodesic from the observer to a cell centre
  double refraction = 1.0 / 7.0;
  int threads = 0;  ///< 0: every core
};

/// The answer for each cell of a window of level 0 around the observer.
struct Viewshed {
  enum : uint8_t { kOutOfRange = 0, kInvisible = 1, kVisible = 2 };
  int64_t col0 = 0, row0 = 0, width = 0, height = 0;  ///< the window, in level-0 cells
  std::vector<uint8_t> cells;                         ///< row-major, width x height
  double observerHeightM = 0;                         ///< above the ellipsoid
  int64_t visible = 0, invisible = 0;
  /// Work, independent of the machine: track nodes (geodetic conversions) and patch tests.
  int64_t nodes = 0, patches = 0;
  double seconds = 0;
  uint8_t at(int64_t col, int64_t row) const { return cells[size_t((row - row0) * width + (col - col0))]; }
};

/// The viewshed of `spec`. Throws tc::Error when the observer stands on nodata (and not `absolute`).
Viewshed viewshed(const GroundModel& ground, const ViewshedSpec& spec);


/// The geoid's height (EGM96, m) over a window of the grid, sampled at its cell centres and
/// bilinear between (EGM96 is a 15' grid: bilinear over a level-0 cell is exact to far under a mm).
struct GeoidWindow {
  int64_t col0 = 0, row0 = 0, width = 0, height = 0;
  std::vector<float> n;
  double at(glm::dvec2 g) const;
};
/// EGM96 over the window's cell centres for a geoid store; empty (undulation 0) for an ellipsoidal one.
GeoidWindow geoidWindow(const GroundModel& ground, int64_t col0, int64_t row0, int64_t width, int64_t height);

/// One target's sight over the patches, the kernel of viewshed(): whether the line from `from` to
/// `to` (ECEF) clears the ground everywhere but its first and last millimetre, and its lowest
/// clearance a node or more from either end (+inf where no ground is under it). `cellM`: the
/// spacing of the exact nodes; `geoid`: the undulation for a geoid store (nullptr or empty: 0).
struct PatchSight {
  bool visible = true;
  double minClearanceM = 0;
  int64_t nodes = 0, patches = 0;
};
PatchSight sightOverPatches(const GroundModel& ground, glm::dvec3 from, glm::dvec3 to, double refraction, double cellM,
                            const GeoidWindow* geoid);

/// What the CPU and GPU paths share: the window (v, its cells out of range), each cell centre's
/// place, EGM96 there, the observer (ECEF), the targets (ECEF, where in range), the node spacing.
struct ViewshedSetup {
  Viewshed v;
  std::vector<geo::LatLon> places;
  GeoidWindow geoid;
  double cellM = 0;
  glm::dvec3 from{0};
  std::vector<glm::dvec3> targets;
  std::vector<uint8_t> inRange;
  int threads = 1;
};
ViewshedSetup setupViewshed(const GroundModel& ground, const ViewshedSpec& spec);

/// Writes the viewshed as a georeferenced single-band Byte GeoTIFF (DEFLATE) on the store's grid
/// and CRS: `values` for visible, invisible and out of range (gdal_viewshed's -vv -iv -ov), with
/// `nodata` as its nodata tag when >= 0. Atomically: nothing at `path` unless whole.
void writeViewshedTiff(const std::string& path, const GroundModel& ground, const Viewshed& v, const int values[3],
                       int nodata);

}  // namespace tc::measure
