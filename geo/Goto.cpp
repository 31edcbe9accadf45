#include "geo/Goto.h"

#include <cmath>

#include <GeographicLib/GeoCoords.hpp>
#include <GeographicLib/Math.hpp>

#include "geo/Error.h"

namespace tc::geo {

LatLon parseGoto(const std::string& text) {
  std::string s = text;
  // "lat, lon" is what people paste; GeoCoords wants whitespace between the two.
  for (char& c : s)
    if (c == ',' || c == ';') c = ' ';
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) throw Error("--goto: empty position");
  try {
    const GeographicLib::GeoCoords g(s);
    double lon = GeographicLib::Math::AngNormalize(g.Longitude());
    if (lon >= 180) lon -= 360;
    return {g.Latitude(), lon};
  } catch (const std::exception& e) {
    throw Error("--goto: '" + text + "' is not a position (" + e.what() + ")");
  }
}

CameraPose lookAtPose(const Georef& georef, glm::dvec3 t, double rangeM, double headingDeg, double pitchDeg) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  // The grid heading at the target; the same grid heading at the camera (convergence differs
  // between the two places in UTM), so the optical axis is the straight line through t.
  const double gridHeading = headingDeg - georef.gridConvergenceDeg(georef.gridToGeo({t.x, t.y}));
  const double h = gridHeading * kDeg, p = pitchDeg * kDeg;
  const glm::dvec3 f{std::sin(h) * std::cos(p), std::cos(h) * std::cos(p), std::sin(p)};  // local east, north, up
  const glm::dvec3 c{t.x - rangeM * f.x / georef.metresPerColumn(), t.y + rangeM * f.y / georef.metresPerRow(),
                     t.z - rangeM * f.z};
  const LatLon ll = georef.gridToGeo({c.x, c.y});
  return {ll.latDeg, ll.lonDeg, c.z, gridHeading + georef.gridConvergenceDeg(ll), pitchDeg, 0};
}

}  // namespace tc::geo
