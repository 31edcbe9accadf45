#pragma once
// Going to a place (issue 6): coordinates typed by a user, and the camera pose that puts a target
// on the screen centre.

#include <string>

#include "geo/Camera.h"
#include "geo/Georef.h"
#include "geo/Number.h"

namespace tc::geo {

/// Decimal degrees ("48.8584, 2.2945", "-8.05 -34.9"), DMS ("48°51'30\"N 2°17'40\"E",
/// "48:51:30N 2:17:40E", "48d51'30\"N 2d17'40\"E"), UTM/UPS ("31N 448252 5411933", "31U ..." with a
/// latitude band) and MGRS ("31UDQ4825111932"), through GeographicLib's GeoCoords. Longitudes are
/// normalised to [-180, 180). Throws tc::Error "--goto: 'TEXT' is not a position (reason)".
LatLon parseGoto(const std::string& text);

/// A goto's distance from its target (--range, the viewer's `goto ... @ RANGE`): from a street to
/// far beyond the Moon.
inline constexpr NumberRange kGotoRange{0.01, 1e9, "m"};

/// The pose whose optical axis passes through the grid point `target` (col, row, z in scaled
/// metres as the renderer's boxes are) from `rangeM` metres away, looking with true heading
/// `headingDeg` and pitch `pitchDeg` (< 0: down): the target lands exactly on the screen centre.
CameraPose lookAtPose(const Georef& georef, glm::dvec3 targetGrid, double rangeM, double headingDeg, double pitchDeg);

/// An animated goto: from one pose to another along the geodesic between the two camera
/// positions (GeographicLib), with an altitude arc that climbs for long hops (up to a third of the
/// distance, so a jump across a continent rises above it), headings and pitch along their short
/// arcs, eased in and out. at(duration()) is exactly `to`.
class GotoPath {
 public:
  /// seconds <= 0: a duration from the distance (1 s for a street, ~4 s across the globe).
  GotoPath(const CameraPose& from, const CameraPose& to, double seconds = 0);
  double duration() const { return duration_; }
  double distanceM() const { return distance_; }
  CameraPose at(double t) const;

 private:
  CameraPose from_, to_;
  double duration_ = 1, distance_ = 0, azimuth_ = 0, arc_ = 0;
};

}  // namespace tc::geo
