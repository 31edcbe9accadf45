#pragma once
// The globe's host side (issue 12, docs/GLOBE.md): where a camera of a geographic store is in
// the earth-centred frame (WGS84, GeographicLib), and the level-0 cell edges that
// shaders/globe.glsl reads, in double.

#include <vector>

#include <glm/vec3.hpp>

#include "app/render/RenderOptions.h"
#include "geo/Camera.h"
#include "geo/Georef.h"

namespace tc::render {

/// The model a store is cast with: o.earth unless it is auto, which is the globe for a
/// geographic store and the flat frame for a projected one, or for a geographic store rendered
/// with --refine (refinement is not on the globe yet: the flat frame keeps what was asked for).
EarthModel earthFor(const RenderOptions& o, const geo::Georef& georef);

/// A camera's position and axes in ECEF (metres, unit vectors): the local frame's axes (x east,
/// y north, z up at the camera's latitude and longitude; grid north is true north on a
/// geographic grid) turned into the earth-centred frame. The altitude is the height above the
/// ellipsoid (store heights are taken as such: docs/GLOBE.md, "Heights").
struct GlobeFrame {
  glm::dvec3 posEcef{0}, rightEcef{1, 0, 0}, upEcef{0, 0, 1}, forwardEcef{0, 1, 0};
};
GlobeFrame globeFrame(const geo::Georef& georef, const geo::Camera& cam);

/// globe.glsl's `Globe` buffer: two header dvec4s (the camera, filled per frame; a, b, e^2),
/// then W + 1 column edges (sin lon, cos lon, 0, 0) and H + 1 row edges (sin lat, cos lat,
/// N(lat), grid row), row 0 the grid's north edge, latitudes clamped to +-90 degrees (exact
/// sin/cos there), the grid row of the clamped edge where it moved. Throws tc::Error
/// for a georef that is not geographic.
std::vector<double> globeBuffer(const geo::Georef& georef);

}  // namespace tc::render
