#pragma once
// Independent CPU reference for casting geographic stores on the WGS84 ellipsoid (DESIGN.md
// "Frames and precision", the globe), double precision, written for exactness rather than
// speed: the GPU globe shader is to be compared with it pixel by pixel.
//
// Rays are straight lines in ECEF. A cell of level l is a wedge: between the meridian
// half-planes of its west and east edges, the cones of constant geodetic latitude of its south
// and north edges (a latitude of +-90 is the axis), and the shells of geodetic height
// H_min * scale .. H_max(cell) * scale (store heights taken as heights above the ellipsoid: no
// geoid yet). The max pyramid is traversed as castPixel's BVH (first hit wins, children in entry
// order) with the same LOD rules; l_opt comes from the projected level-0 wedge at the point.
// Refinement: linear (and auto, which picks linear or none by the hit cell's size on screen):
// the ray's geodetic height against the bilinear interpolant of the hit level, as Refine.h's
// rule, half a cell before and after along the ray. Bicubic is refused (std::invalid_argument):
// the globe refines linear only.

#include <glm/vec3.hpp>

#include "app/reference/CpuRayCaster.h"
#include "geo/Globe.h"

namespace tc::reference {

/// Casts the ray through pixel (px + 0.5, py + 0.5) of cam (py = 0 the top row) through a
/// geographic store. CastHit as castPixel's: t in metres along the unit ECEF ray, col/row the
/// level-0 grid coordinates of the hit (on a global grid within [0, wrap columns)), heightM the
/// geodetic height of the hit / heightScale. Steps count the real boxes visited (the levels
/// above the top level that join its cells into one root are not counted, as castPixel's walk
/// over the top level is not; a cell the ray enters twice, leaving its latitude band and coming
/// back, counts twice). Exact, not fast: ~100 us a ray on ETOPO5 (the flat caster: ~4). Throws std::invalid_argument
/// for a store that is not geographic.
CastHit castGlobePixel(const HeightPyramid& pyramid, const geo::GlobeCamera& cam, int px, int py,
                       const CastOptions& options);

/// The same for any unit ECEF direction from cam.posEcef (tests aim rays at points exactly).
CastHit castGlobeRay(const HeightPyramid& pyramid, const geo::GlobeCamera& cam, glm::dvec3 dirEcef,
                     const CastOptions& options);

/// l_opt at a geodetic point (height in scaled metres) for cam: the level-0 cell holding the
/// point, its corner at the point's height, one cell east, one cell north and one metre up
/// projected with GlobeCamera::project; the largest projected face turned into a level by
/// lodOptimal's rules (Paper, Pixel, Exact; lodBias; clamped to [0, L-1]; 0 behind the camera).
/// The size on screen (pixels, the square root of the largest projected face's area) of the
/// level-l cell at geodetic point p: the level-0 wedge lodOptimalGlobe projects, times 2^l;
/// infinite behind the camera (refineFor's measure on the globe).
double cellPixelsGlobe(const geo::GlobeCamera& cam, const geo::Geodetic& p, const clipmap::Manifest& m, int level);

int lodOptimalGlobe(const geo::GlobeCamera& cam, const geo::Geodetic& p, const clipmap::Manifest& m,
                    const CastOptions& options);

}  // namespace tc::reference
