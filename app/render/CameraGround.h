#pragma once
// A camera above the terrain: the one rule `render` and the viewer keep (issue 11). Below the
// ground every ray starts inside the heights and the image shows nothing true, so a camera put
// there is lifted to a small clearance above the ground under it, and the user is told.

#include <string>

#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::render {

/// The clearance kept above the ground: 2 m, or 5 % of a cell on coarse grids (metres).
double groundClearanceM(const geo::Georef& georef);

/// The lowest altitude (metres) for a camera over `ll`: the level-0 ground under it (the data's
/// minimum off the grid or on nodata, as Store::groundHeight) times `heightScale`, plus the
/// clearance. Reads one tile; any thread.
double lowestAltitudeM(const clipmap::Store& store, const geo::LatLon& ll, double heightScale);

/// Lifts `pose` to lowestAltitudeM when it is below the ground under it (not merely within the
/// clearance); returns the message for the user ("the camera at ALT m is below the ground (H m)
/// under it; lifted to NEW m"), empty when the pose was left as it was.
std::string liftAboveGround(const clipmap::Store& store, geo::CameraPose& pose, double heightScale);

}  // namespace tc::render
