#pragma once
// A camera above the terrain: the one rule `render` and the viewer keep (issue 11). Below the
// ground every ray starts inside the heights and the image shows nothing true, so a camera put
// there is lifted to a small clearance above the ground under it, and the user is told.

#include <string>

#include "app/render/RenderOptions.h"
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

/// A goto (`render --goto`, the viewer's goto): the pose that puts `place` on the ground
/// (Store::placeOnGround, its tc::Error "WHAT: PLACE is outside STORE") on the screen centre from
/// `rangeM` metres, the line of sight arriving with true heading and pitch. On the globe
/// (earthFor(o)) exact in ECEF (geo::lookAtGlobe: the antimeridian and the poles are no
/// seam); in the flat frame geo::lookAtPose, and where that frame is curved (frameModel) aimed at
/// where the place appears, its drop s^2/2R lower.
geo::CameraPose gotoPose(const clipmap::Store& store, const geo::LatLon& place, double rangeM, double headingDeg,
                         double pitchDeg, const RenderOptions& o, const std::string& what);

/// What a store shows first (the viewer's start and `o`, `render` without a camera): on the globe
/// a store around the whole earth is the whole globe, straight down on 20 N 0 E (Europe and
/// Africa), from where the disc fills 90 % of the narrower field of view (about 2.9
/// earth radii from the centre at 50 degrees); any other store is seen straight down over its
/// centre, high enough to see all of it.
geo::CameraPose overviewPose(const clipmap::Store& store, const RenderOptions& o);

}  // namespace tc::render
