#pragma once
// Independent CPU reference for earth curvature on projected (UTM, UPS) stores, double precision,
// exact sphere geometry: the check for the renderer's "curved flat frame", which approximates the
// same earth by a parabola in the ray parameter. Nothing here uses that parabola.
//
// Per ray, in the store's metric local frame (x east = col * Rx, y north = (H - row) * Ry, z up):
// the earth is a sphere of radius R(alpha), Euler's radius of curvature of the ray's azimuth alpha
// (from the local frame's north, the grid's) at the store's reference latitude (that of the grid's
// centre), 1/R = cos^2(alpha)/M + sin^2(alpha)/N, tangent to the plane at the camera's nadir. The
// camera is the 3D point (0, 0, R + z_cam) above the sphere's centre, the ray a straight 3D line.
// A 3D point P maps back to the terrain frame as its height above the sphere |P| - R and its
// position on the sphere as arc lengths (east, north) from the nadir along the great circle
// (azimuthal equidistant), then col/row through the camera's grid position and Rx, Ry.
//
// The ray's plane holds the sphere's axis through the nadir, so its path on the grid is the
// straight line from the nadir along alpha, parametrised by arc length: the caster walks the
// level-0 cells that line crosses, exactly (no marching step to skip a corner), and in each cell
// solves |C + t d| = R + h in closed form. A cell is a box: a shell between H_min * scale and its
// max height * scale (a flat top, walls on its edges), as castPixel's level-0 boxes; NaN (nodata)
// and everything outside the grid is no terrain. Level-0 cells only, no LOD rules and no
// refinement: this is the curved earth's answer for LodRule::Exact, Refine::None.

#include <glm/vec3.hpp>

#include "app/reference/CpuRayCaster.h"
#include "app/reference/Pinhole.h"

namespace tc::reference {

/// Casts the ray through pixel (px + 0.5, py + 0.5) of cam (py = 0 the top row) over the curved
/// earth of a projected store. CastHit as castPixel's with LodRule::Exact: t in metres along the
/// unit ray, col/row the level-0 grid coordinates of the hit (arc lengths from the nadir),
/// heightM the hit's height above the sphere / heightScale, level 0, steps = cells visited.
/// Honours options.heightScale only. ~1-3 us a ray on Olinda (Georef set-up included). Throws
/// std::invalid_argument for a geographic store or a heightScale <= 0. Any thread.
CastHit castCurvedPixel(const HeightPyramid& pyramid, const Pinhole& cam, int px, int py, const CastOptions& options);

/// The same for any local-frame direction (x east, y north, z up; normalised here) from eyeGrid
/// (column, row, z in scaled metres), so that tests can aim rays exactly.
CastHit castCurvedRay(const HeightPyramid& pyramid, glm::dvec3 eyeGrid, glm::dvec3 dirLocal,
                      const CastOptions& options);

}  // namespace tc::reference
