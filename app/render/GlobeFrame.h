#pragma once
// The globe's host side (issue 12, docs/GLOBE.md): where a camera of a geographic store is in
// the earth-centred frame (WGS84, GeographicLib), and the level-0 cell edges that
// shaders/globe.glsl reads, in double.

#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "app/render/RenderOptions.h"
#include "geo/Camera.h"
#include "geo/Georef.h"

namespace tc::render {

/// The model a store is cast with. A geographic store: o.earth unless it is auto, which is the
/// globe, or the flat frame with --refine (refinement is not on the globe yet: the flat frame
/// keeps what was asked for). A projected store: as asked; there globe means the flat frame
/// curved as the ellipsoid always, auto curved where the curvature would move a pixel (frameModel).
EarthModel earthFor(const RenderOptions& o, const geo::Georef& georef);

/// Whether a store is cast on the globe (a geographic store, earthFor globe): then the camera
/// moves in ECEF (goto, the overview, the viewer's navigation).
bool castOnGlobe(const RenderOptions& o, const geo::Georef& georef);

/// What one frame is cast with: the store's flat frame, that frame curved as the ellipsoid
/// (shaders/traversal.glsl: along a ray the surface drops by s^2 / 2R at horizontal distance s,
/// R Euler's radius of the ray's azimuth at the store's centre), or the globe.
enum class FrameModel { Flat = 0, Curved = 1, Globe = 2 };
const char* toString(FrameModel m);

/// The error (pixels) of casting this camera's frame flat: the sagitta d^2 / 2R of the farthest
/// corner of the store's box (heights hMinM..hMaxM, scaled), seen from d away (d / 2R radians),
/// over the angle of a pixel; R the smaller of the radii at the store's centre; where every ray of
/// the view points down, d is at most the highest ray's distance to the box's bottom. An upper
/// bound.
double flatFrameErrorPx(const geo::Georef& georef, double hMinM, double hMaxM, const geo::Camera& cam);
/// The frame's model for `earth` as earthFor resolved it: the globe (geographic, globe), flat
/// (flat, or auto where flatFrameErrorPx < half of --max-error: 0.5 px at the default), else curved.
FrameModel frameModel(EarthModel earth, const geo::Georef& georef, double hMinM, double hMaxM, const geo::Camera& cam,
                      double maxErrorPx);

/// The curvature coefficients of shaders/traversal.glsl (u_curveE, u_curveN): 1 / 2N and 1 / 2M
/// at the store's centre, so that the drop along a unit local direction (dE, dN, dz) is
/// (curveE dE^2 + curveN dN^2) t^2.
glm::dvec2 curvatureCoefficients(const geo::Georef& georef);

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

/// The camera's shell height: the H whose shell (semi-axes a + H, b + H, as globe.glsl's boxes)
/// passes through ECEF point p (Newton from the geodetic guess; exact to micrometres).
double shellHeightOf(const glm::dvec3& p);

/// globe.glsl's header dvec4 for a frame: the camera (ECEF) and its shell height.
glm::dvec4 globeCamera(const glm::dvec3& camEcef);

/// globe.glsl's `GlobeRel` buffer for a frame (4 floats an edge): per column edge i, eastOf the
/// camera (its signed distance from the meridian plane), sin lon, cos lon, 0; per row edge j, the
/// cone function at the camera ((z - z0)^2 cos^2 - sin^2 rho^2), z - z0, sin lat, cos lat. Each
/// in double from `edges` (globeBuffer's) and the camera, then rounded: the walk's terms that
/// cancel, so that the rest of it runs in float. Written into `out` (its memory reused frame to
/// frame).
void globeRelTable(const std::vector<double>& edges, int64_t width, int64_t height, const glm::dvec3& camEcef,
                   std::vector<float>& out);

}  // namespace tc::render
