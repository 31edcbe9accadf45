#include "app/render/CameraGround.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/render/GlobeFrame.h"
#include "geo/Globe.h"
#include "geo/Goto.h"

namespace tc::render {

double groundClearanceM(const geo::Georef& georef) { return std::max(2.0, 0.05 * georef.metresPerColumn()); }

double lowestAltitudeM(const clipmap::Store& store, const geo::LatLon& ll, double heightScale) {
  return store.groundHeight(ll) * heightScale + groundClearanceM(store.georef());
}

std::string liftAboveGround(const clipmap::Store& store, geo::CameraPose& pose, double heightScale) {
  const geo::LatLon ll{pose.latDeg, pose.lonDeg};
  const double groundM = store.groundHeight(ll) * heightScale;
  if (!(pose.altM < groundM)) return "";
  const double liftedM = lowestAltitudeM(store, ll, heightScale);
  char b[192];
  std::snprintf(b, sizeof b, "the camera at %.2f m is below the ground (%.2f m) under it; lifted to %.2f m", pose.altM,
                groundM, liftedM);
  pose.altM = liftedM;
  return b;
}

geo::CameraPose gotoPose(const clipmap::Store& store, const geo::LatLon& place, double rangeM, double headingDeg,
                         double pitchDeg, const RenderOptions& o, const std::string& what) {
  const geo::Georef georef = store.georef();
  const glm::dvec3 target = store.placeOnGround(place, o.heightScale, what);
  if (castOnGlobe(o, georef))
    return geo::lookAtGlobe({place.latDeg, place.lonDeg, target.z}, rangeM, headingDeg, pitchDeg);
  const geo::CameraPose flat = geo::lookAtPose(georef, target, rangeM, headingDeg, pitchDeg);
  const geo::Camera cam = geo::makeCamera(georef, flat, o.fovDeg, o.width, o.height);
  const clipmap::Manifest& m = store.manifest();
  if (frameModel(earthFor(o, georef), georef, m.hMinM * o.heightScale, m.hMaxM * o.heightScale, cam,
                 o.maxErrorPx) != FrameModel::Curved)
    return flat;
  // The curved frame: the place appears lower by its drop at the camera's horizontal distance
  // (range cos(pitch)); aim at where it appears, so the bent line of sight meets it.
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const glm::dvec2 k = curvatureCoefficients(georef);
  const double s = rangeM * std::cos(pitchDeg * kDeg);
  const double gridHeading = (headingDeg - georef.gridConvergenceDeg(place)) * kDeg;
  const double drop = s * s * (k.x * std::pow(std::sin(gridHeading), 2) + k.y * std::pow(std::cos(gridHeading), 2));
  return geo::lookAtPose(georef, {target.x, target.y, target.z - drop}, rangeM, headingDeg, pitchDeg);
}

geo::CameraPose overviewPose(const clipmap::Store& store, const RenderOptions& o) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const geo::Georef georef = store.georef();
  const double halfFov = 0.5 * o.fovDeg * kDeg;
  // The narrower half angle of the view (a tall window is narrower across).
  const double halfNarrow = std::min(halfFov, std::atan(std::tan(halfFov) * double(o.width) / double(o.height)));
  const glm::dvec3 centre{double(georef.width()) / 2, double(georef.height()) / 2,
                          store.manifest().hMaxM * o.heightScale};
  const double extent = std::max(double(georef.width()) * georef.metresPerColumn(),
                                 double(georef.height()) * georef.metresPerRow());
  const double fitRange = 0.9 * extent / std::tan(halfNarrow) / 2;
  if (!castOnGlobe(o, georef)) return geo::lookAtPose(georef, centre, fitRange, 0, -90);
  const double a = geo::wgs84EquatorialRadiusM();
  const double globeRange = a / std::sin(0.9 * halfNarrow) - a;  // the disc's edge at 90 % of the half angle
  const geo::LatLon mid = georef.gridToGeo({centre.x, centre.y});
  if (georef.wrapsLongitude()) return geo::lookAtGlobe({20, 0, 0}, globeRange, 0, -90);  // Europe and Africa
  if (fitRange >= globeRange) return geo::lookAtGlobe({mid.latDeg, mid.lonDeg, 0}, globeRange, 0, -90);
  return geo::lookAtGlobe({mid.latDeg, mid.lonDeg, centre.z}, fitRange, 0, -90);
}

}  // namespace tc::render
