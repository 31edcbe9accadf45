#pragma once
// Extreme cameras (issue 11): a deterministic set of hostile poses per store — altitudes from
// 1 cm to 40,000 km above the ground, grazing and vertical views, poles and the antimeridian,
// grid, tile and level corners, inside the DSM's box, far outside it — each rendered by the GPU
// ray caster and cast pixel by pixel by the double-precision CPU reference
// (app/reference/CpuRayCaster.h). What `terracast bench extremes` prints and tests/test_extremes.cpp
// asserts: no NaN in the output, no crash, hit masks equal to the reference's. Main (GL) thread only.

#include <cstdint>
#include <string>
#include <vector>

#include "app/reference/CpuRayCaster.h"
#include "app/render/RayCaster.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::bench {

/// The kinds of store the cameras are made for: each kind has its own edges (poles and the
/// antimeridian on a global grid, grid edges elsewhere, the UTM zone's limits).
enum class StoreKind { Global, Regional, Utm };
StoreKind storeKind(const geo::Georef& g);
const char* toString(StoreKind k);

/// One extreme camera.
struct ExtremeCamera {
  int index = 0;
  std::string category;
  geo::CameraPose pose;
  double fovDeg = 50;
  render::LodMode lod = render::LodMode::Paper;
  double col = 0, row = 0;  ///< where the pose was meant to be on the grid (level-0 columns, rows)
};

/// `count` cameras for store m (with its pyramid, for the ground height under a position),
/// generated from `seed` alone (a fixed 64-bit generator, no std distributions): the same
/// arguments give the same cameras on every platform. Categories cycle with the index, so any
/// count of at least the category count covers all of them.
std::vector<ExtremeCamera> extremeCameras(const reference::HeightPyramid& pyr, int count, uint64_t seed);

/// One camera rendered and compared. `error`: the camera or the render was refused with an
/// exception (its text); the pixel counts are then 0.
struct CameraResult {
  ExtremeCamera camera;
  int pixels = 0;
  int nanPixels = 0;  ///< a value written as NaN/inf where the frame promises a number
  int maskAgree = 0;  ///< GPU hit == reference hit
  int gpuHits = 0, cpuHits = 0;
  int bothHit = 0, posWithinCell = 0;  ///< of both hit: col and row within one cell of the coarser level
  bool misplaced = false;  ///< the renderer's camera is not where the pose was meant to be (col, row)
  bool lifted = false;     ///< below the ground: lifted above it first, as `render` and `view` do
  std::string error;
  double agreement() const { return pixels ? double(maskAgree) / double(pixels) : 1.0; }
};

/// Renders each camera with `caster` (the store's, options set per camera) at width x height and
/// casts the same pose with the reference. Never throws for a camera: an exception becomes its
/// `error`.
/// A camera below the ground is lifted above it first (render::liftAboveGround), as `render` and
/// `view` do, and both casts see the lifted camera: the ray caster itself does not define rays
/// that start inside the terrain.
std::vector<CameraResult> runExtremeCameras(render::RayCaster& caster, const clipmap::Store& store,
                                            const reference::HeightPyramid& pyr,
                                            const std::vector<ExtremeCamera>& cameras, int width, int height);

/// The one refusal that is the right answer: a camera further from a UTM zone than its frame
/// reaches (35 degrees of longitude from the central meridian), refused with one line saying so.
bool refusedAsDesigned(const CameraResult& r);

/// A row of the table: the results of one store (or one category of it).
struct ExtremeSummary {
  int cameras = 0, refused = 0, misplaced = 0;
  int64_t pixels = 0, nanPixels = 0, maskAgree = 0;
  double minAgreement = 1;
  int worst = -1;  ///< index into the results of the camera with the lowest agreement
  double meanAgreement() const { return pixels ? double(maskAgree) / double(pixels) : 1.0; }
};
/// Summarises results; `filter` keeps a result (all when empty).
ExtremeSummary summarise(const std::vector<CameraResult>& results, const std::string& category = "");

/// The thresholds of issue 11: no NaN, no refused camera, pixel-weighted agreement >= 99.9 %.
inline constexpr double kMinMaskAgreement = 0.999;

/// "lat,lon,alt,heading,pitch,roll" with enough digits to reproduce the pose (--camera).
std::string poseText(const geo::CameraPose& p);

}  // namespace tc::bench
