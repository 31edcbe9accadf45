#include "app/render/CameraGround.h"

#include <algorithm>
#include <cstdio>

namespace tc::render {

double groundClearanceM(const geo::Georef& georef) { return std::max(2.0, 0.05 * georef.metresPerColumn()); }

double lowestAltitudeM(const clipmap::Store& store, const geo::LatLon& ll, double heightScale) {
  return store.groundHeight(ll) * heightScale + groundClearanceM(store.manifest().georef());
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

}  // namespace tc::render
