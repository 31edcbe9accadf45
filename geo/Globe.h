#pragma once
// The globe frame (DESIGN.md "Frames and precision", the globe): WGS84 earth-centred,
// earth-fixed (ECEF) coordinates in metres, the local east-north-up basis, and the one camera
// model of globe rendering. Double precision, GeographicLib's WGS84 throughout; any thread may
// call anything here.
//
// Heights are heights above the ellipsoid. Store heights (EGM96/EGM2008 orthometric, mostly)
// are taken as ellipsoidal for now: the geoid (+-100 m) is a later step.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "geo/Camera.h"

namespace tc::geo {

/// WGS84 constants (GeographicLib::Constants): equatorial radius a (m), flattening f, e^2.
double wgs84EquatorialRadiusM();
double wgs84PolarRadiusM();
double wgs84EccentricitySq();

struct Geodetic {
  double latDeg = 0, lonDeg = 0, heightM = 0;  ///< geodetic latitude, longitude in [-180, 180], above the ellipsoid
};

/// ECEF (m) of a geodetic point; exact trigonometry at multiples of 90 degrees.
glm::dvec3 ecefFromGeodetic(double latDeg, double lonDeg, double heightM);
/// The geodetic point of an ECEF position (GeographicLib::Geocentric::Reverse: exact to nm).
/// On the axis the longitude is 0.
Geodetic geodeticFromEcef(glm::dvec3 posEcef);

/// Unit east, north and up vectors (ECEF) at a geodetic latitude/longitude. At the poles the
/// basis is the limit along the given longitude: up = +-z, east as at any latitude of that
/// meridian, north = up x east (at +90 it points along meridian lonDeg + 180, where the meridian
/// lonDeg continues across the pole; at -90 along lonDeg).
struct EnuBasis {
  glm::dvec3 east{0}, north{0}, up{0};
};
EnuBasis enuBasis(double latDeg, double lonDeg);

/// Radii of curvature (m) at a geodetic latitude: meridional M, prime vertical N.
double meridionalRadiusM(double latDeg);
double primeVerticalRadiusM(double latDeg);

/// The pinhole camera of the globe: position and axes in ECEF, a vertical field of view and an
/// image size. Built by makeGlobeCamera; plain data, copyable.
struct GlobeCamera {
  glm::dvec3 posEcef{0};
  glm::dvec3 right{1, 0, 0}, up{0, 0, 1}, forward{0, 1, 0};  ///< ECEF unit vectors
  double fovYDeg = 45;
  int width = 1, height = 1;

  double tanHalfFovY() const;
  double aspect() const { return double(width) / double(height); }
  /// Unit ECEF direction through image point (px, py) in pixels: py = 0 the top edge,
  /// (px + 0.5, py + 0.5) a pixel centre.
  glm::dvec3 ray(double px, double py) const;
  /// ECEF point to normalised screen coordinates [0,1]^2 (x right, y up); false at or behind
  /// the camera plane.
  bool project(glm::dvec3 pointEcef, glm::dvec2& screen01) const;
};

/// Places a pose on the globe: pose.altM is the height above the ellipsoid; heading clockwise
/// from true north, pitch from the local horizontal (negative looks down), roll banks right, as
/// geo::makeCamera, composed in the ENU basis at the pose's latitude/longitude (enuBasis: the
/// poles are the limit along pose.lonDeg). Throws std::invalid_argument for an empty image, a
/// field of view outside (0, 179) or a latitude beyond +-90.
GlobeCamera makeGlobeCamera(const CameraPose& pose, double fovYDeg, int width, int height);

/// The inverse of makeGlobeCamera: the pose (geodetic position, heading, pitch and roll in the
/// ENU basis there) of a camera at `posEcef` looking along unit `forward` with unit `up` (any up
/// not parallel to forward; it is made orthogonal). Looking straight down or up, heading and roll
/// are one angle: the roll is 0 and the heading is where the image's top points.
/// makeGlobeCamera(poseFromGlobe(c...)) reproduces c's axes to ~1e-15.
CameraPose poseFromGlobe(const glm::dvec3& posEcef, const glm::dvec3& forward, const glm::dvec3& up);

/// The globe's goto (and orbit): the pose whose optical axis passes through the geodetic point
/// `target` from `rangeM` metres away, the line of sight arriving there with true heading
/// `headingDeg` and pitch `pitchDeg` (< 0: down) in the target's ENU basis, with no roll at the
/// camera. Exact in ECEF, so across the antimeridian and at the poles too: the target lands on
/// the screen centre. Where the line of sight is vertical at the camera, the image's top points
/// along headingDeg.
CameraPose lookAtGlobe(const Geodetic& target, double rangeM, double headingDeg, double pitchDeg);

/// From `posEcef` towards unit `forward`: the pose with no roll (the image's top as near the
/// local up as the view allows); `headingIfVertical` names the top when forward is vertical.
CameraPose levelPoseFromGlobe(const glm::dvec3& posEcef, const glm::dvec3& forward, double headingIfVertical);

}  // namespace tc::geo
