#include "geo/Globe.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Math.hpp>

#include <cmath>
#include <stdexcept>

#include <glm/geometric.hpp>

namespace tc::geo {

namespace {

const GeographicLib::Geocentric& earth() { return GeographicLib::Geocentric::WGS84(); }

double eccentricitySq() {
  const double f = GeographicLib::Constants::WGS84_f();
  return f * (2 - f);
}

}  // namespace

double wgs84EquatorialRadiusM() { return GeographicLib::Constants::WGS84_a(); }
double wgs84PolarRadiusM() { return GeographicLib::Constants::WGS84_a() * (1 - GeographicLib::Constants::WGS84_f()); }
double wgs84EccentricitySq() { return eccentricitySq(); }

glm::dvec3 ecefFromGeodetic(double latDeg, double lonDeg, double heightM) {
  glm::dvec3 p;
  earth().Forward(latDeg, lonDeg, heightM, p.x, p.y, p.z);
  return p;
}

Geodetic geodeticFromEcef(glm::dvec3 p) {
  Geodetic g;
  earth().Reverse(p.x, p.y, p.z, g.latDeg, g.lonDeg, g.heightM);
  return g;
}

EnuBasis enuBasis(double latDeg, double lonDeg) {
  // sincosd is exact at multiples of 90 degrees: at the poles cos(lat) is 0, not 6e-17, and
  // the basis is the limit along lonDeg without a special case.
  double sf = 0, cf = 1, sl = 0, cl = 1;
  GeographicLib::Math::sincosd(latDeg, sf, cf);
  GeographicLib::Math::sincosd(lonDeg, sl, cl);
  EnuBasis b;
  b.east = {-sl, cl, 0};
  b.north = {-sf * cl, -sf * sl, cf};
  b.up = {cf * cl, cf * sl, sf};
  return b;
}

double meridionalRadiusM(double latDeg) {
  const double e2 = eccentricitySq(), s = std::sin(latDeg * GeographicLib::Math::degree());
  return wgs84EquatorialRadiusM() * (1 - e2) / std::pow(1 - e2 * s * s, 1.5);
}

double primeVerticalRadiusM(double latDeg) {
  const double e2 = eccentricitySq(), s = std::sin(latDeg * GeographicLib::Math::degree());
  return wgs84EquatorialRadiusM() / std::sqrt(1 - e2 * s * s);
}

double GlobeCamera::tanHalfFovY() const { return std::tan(0.5 * fovYDeg * GeographicLib::Math::degree()); }

glm::dvec3 GlobeCamera::ray(double px, double py) const {
  const double ty = tanHalfFovY(), tx = ty * aspect();
  const double sx = (2.0 * px / double(width) - 1.0) * tx;
  const double sy = (1.0 - 2.0 * py / double(height)) * ty;
  return glm::normalize(forward + sx * right + sy * up);
}

bool GlobeCamera::project(glm::dvec3 p, glm::dvec2& screen) const {
  // The difference first: both are ~6.4e6 m, and the camera-relative vector keeps the digits.
  return projectPinhole(p - posEcef, right, up, forward, tanHalfFovY(), aspect(), screen);
}

GlobeCamera makeGlobeCamera(const CameraPose& pose, double fovYDeg, int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("image size must be positive");
  if (!(fovYDeg > 0 && fovYDeg < 179)) throw std::invalid_argument("fov must be in (0, 179)");
  if (!(std::abs(pose.latDeg) <= 90) || !std::isfinite(pose.lonDeg) || !std::isfinite(pose.altM))
    throw std::invalid_argument("camera pose is not a place on the Earth");
  GlobeCamera c;
  c.posEcef = ecefFromGeodetic(pose.latDeg, pose.lonDeg, pose.altM);
  c.fovYDeg = fovYDeg;
  c.width = width;
  c.height = height;
  // geo::makeCamera's composition with (east, north, up) for the local (x, y, z) axes.
  const EnuBasis b = enuBasis(pose.latDeg, pose.lonDeg);
  double sh = 0, ch = 1, sp = 0, cp = 1, sr = 0, cr = 1;
  GeographicLib::Math::sincosd(pose.headingDeg, sh, ch);
  GeographicLib::Math::sincosd(pose.pitchDeg, sp, cp);
  GeographicLib::Math::sincosd(pose.rollDeg, sr, cr);
  const glm::dvec3 f = sh * cp * b.east + ch * cp * b.north + sp * b.up;
  const glm::dvec3 rt = ch * b.east - sh * b.north;
  const glm::dvec3 u = glm::cross(rt, f);
  c.forward = f;
  c.right = cr * rt - sr * u;
  c.up = sr * rt + cr * u;
  return c;
}

namespace {

constexpr double kVertical = 1e-12;  // |horizontal part| of a unit forward below this: straight down or up

/// Heading and pitch (degrees) of a unit local (east, north, up) direction; false when it is
/// vertical (no heading).
bool headingPitch(const glm::dvec3& fl, double& headingDeg, double& pitchDeg) {
  const double horiz = std::hypot(fl.x, fl.y);
  pitchDeg = std::atan2(fl.z, horiz) / GeographicLib::Math::degree();
  if (horiz < kVertical) return false;
  headingDeg = std::atan2(fl.x, fl.y) / GeographicLib::Math::degree();
  return true;
}

glm::dvec3 inBasis(const EnuBasis& b, const glm::dvec3& v) { return {glm::dot(v, b.east), glm::dot(v, b.north), glm::dot(v, b.up)}; }

}  // namespace

CameraPose poseFromGlobe(const glm::dvec3& posEcef, const glm::dvec3& forward, const glm::dvec3& up) {
  const Geodetic g = geodeticFromEcef(posEcef);
  const EnuBasis b = enuBasis(g.latDeg, g.lonDeg);
  const glm::dvec3 f = inBasis(b, glm::normalize(forward));
  const glm::dvec3 right = glm::normalize(glm::cross(f, inBasis(b, up)));
  CameraPose p{g.latDeg, g.lonDeg, g.heightM, 0, 0, 0};
  if (!headingPitch(f, p.headingDeg, p.pitchDeg)) {
    // Vertical: with no roll the image's right is (cos h, -sin h, 0) (makeGlobeCamera).
    p.headingDeg = std::atan2(-right.y, right.x) / GeographicLib::Math::degree();
    p.pitchDeg = f.z < 0 ? -90 : 90;
    return p;
  }
  // makeGlobeCamera: right = cos(r) rt - sin(r) u0, with rt the level right and u0 = rt x f.
  double sh = 0, ch = 1;
  GeographicLib::Math::sincosd(p.headingDeg, sh, ch);
  const glm::dvec3 rt{ch, -sh, 0};
  const glm::dvec3 u0 = glm::cross(rt, f);
  p.rollDeg = std::atan2(-glm::dot(right, u0), glm::dot(right, rt)) / GeographicLib::Math::degree();
  return p;
}

CameraPose levelPoseFromGlobe(const glm::dvec3& posEcef, const glm::dvec3& forward, double headingIfVertical) {
  const Geodetic g = geodeticFromEcef(posEcef);
  const glm::dvec3 f = inBasis(enuBasis(g.latDeg, g.lonDeg), glm::normalize(forward));
  CameraPose p{g.latDeg, g.lonDeg, g.heightM, headingIfVertical, 0, 0};
  if (!headingPitch(f, p.headingDeg, p.pitchDeg)) p.pitchDeg = f.z < 0 ? -90 : 90;
  return p;
}

CameraPose lookAtGlobe(const Geodetic& target, double rangeM, double headingDeg, double pitchDeg) {
  const EnuBasis b = enuBasis(target.latDeg, target.lonDeg);
  double sh = 0, ch = 1, sp = 0, cp = 1;
  GeographicLib::Math::sincosd(headingDeg, sh, ch);
  GeographicLib::Math::sincosd(pitchDeg, sp, cp);
  const glm::dvec3 d = sh * cp * b.east + ch * cp * b.north + sp * b.up;  // the line of sight at the target
  const glm::dvec3 t = ecefFromGeodetic(target.latDeg, target.lonDeg, target.heightM);
  const glm::dvec3 cam = t - rangeM * d;
  const Geodetic gc = geodeticFromEcef(cam);
  // Where the view is vertical at the camera (straight down at a pole puts it on the axis, where
  // geodeticFromEcef's longitude is 0), the image's top is the target's heading direction, seen
  // in the camera's basis.
  const glm::dvec3 topDir = ch * b.north + sh * b.east;
  const glm::dvec3 topLocal = inBasis(enuBasis(gc.latDeg, gc.lonDeg), topDir);
  const double topHeading = std::atan2(topLocal.x, topLocal.y) / GeographicLib::Math::degree();
  return levelPoseFromGlobe(cam, d, topHeading);
}

}  // namespace tc::geo
