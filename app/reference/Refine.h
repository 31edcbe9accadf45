#pragma once
// Surface refinement (§3.6, DESIGN.md "Refinement"), the CPU side, double precision. The shader
// (shaders/refine.glsl) implements the same rules separately.
//
// linear (Oh et al.): the bilinear interpolant of the cell-centre samples of the hit level, sampled
// half a cell before and after the box hit along the ray; the ray is intersected with the line
// between the two. Above at both: no crossing, traversal continues. Already below half a cell
// before: the box hit stands (never a hole).
//
// bicubic: a Hermite bicubic patch per cell. Corner heights are the min of the four cells sharing
// the corner. Tangents are the paper's one-sided cell differences (C - W, E - C, ...), made corner
// quantities: at each corner the mean of the two differences across the two cell edges that meet
// there, so that neighbouring patches share value and slope along their common edge (C1). The
// paper's literal per-cell tangents are not even C0 (tests/test_refine.cpp measures the gaps).
// Cross derivatives zero. The patch is clamped into the cell's box [box bottom, C].

#include <cstdint>
#include <functional>
#include <string>

namespace tc::reference {

/// Auto: per hit, linear where the hit cell covers more than CastOptions::maxErrorPx pixels on
/// screen, none elsewhere (issue 14).
enum class Refine { None = 0, Linear = 1, Bicubic = 2, Auto = 3 };
Refine parseRefine(const std::string& s);  ///< "none" | "linear" | "bicubic" | "auto"; throws tc::Error
const char* toString(Refine r);

/// Height (scaled) of cell (cx, cy) of the refined level, or NaN where there is none (outside the
/// grid, nodata, not resident).
using CellHeights = std::function<double(int64_t cx, int64_t cy)>;

/// Bilinear interpolant of the cell-centre samples at (x, y) in level cells (cell c spans
/// [c, c+1], its sample at c + 0.5); a missing sample takes `fallback`.
double bilinearAt(const CellHeights& h, double x, double y, double fallback);

/// Hermite bicubic patch over one cell, s (east) and t (south, with the row) in [0, 1].
struct Patch {
  double p[2][2] = {};                   ///< corner heights [s][t]
  double ts[2][2] = {};                  ///< dh/ds at the corners
  double tt[2][2] = {};                  ///< dh/dt at the corners
  double lo = 0, hi = 0;                 ///< the cell's box: clamp range
  double raw(double s, double t) const;  ///< unclamped
  double at(double s, double t) const;   ///< clamped into [lo, hi]
  double dds(double s, double t) const;  ///< dh/ds of the unclamped patch

 private:
  double combine(const double bs[4], const double bt[4]) const;  ///< the Hermite form with given bases
};

/// The patch of cell (cx, cy) with height c and box bottom `lo`, tangents shared per corner.
Patch makePatch(const CellHeights& h, int64_t cx, int64_t cy, double c, double lo);
/// The paper's literal construction (per-cell one-sided tangents), for the tests' comparison.
Patch makePaperPatch(const CellHeights& h, int64_t cx, int64_t cy, double c, double lo);

}  // namespace tc::reference
