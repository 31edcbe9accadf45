#pragma once
// Independent CPU reference ray caster, double precision (DESIGN.md "Tests and evidence").
// Same box model and LOD rules as the compute shader, written separately from it: the height
// pyramid is traversed as a recursive bounding-volume hierarchy (§3.2-3.4), not as the shader's
// iterative cell walk. Used by the GPU-vs-CPU tests and by the benchmark's exact counts.

#include <cstdint>
#include <utility>
#include <vector>

#include "app/reference/Pinhole.h"
#include "app/reference/Refine.h"
#include "clipmap/Store.h"
#include "geo/Camera.h"

namespace tc::reference {

enum class LodRule { Paper, Pixel, Exact };

struct CastOptions {
  LodRule lod = LodRule::Paper;
  double lodBias = 0;      ///< added to l_opt before flooring
  double heightScale = 1;  ///< z of a box = height * heightScale
  int stepCap = 0;         ///< 0 = the paper's 2 * max(n, m)
  /// Optional residency: lLow[ty0 * tilesX0 + tx0] = lowest level with it and every coarser level
  /// resident over level-0 tile (tx0, ty0). Empty = everything resident (l_low = 0).
  std::vector<uint8_t> lLow;
  Refine refine = Refine::None;  ///< surface refinement at the hit level (Refine.h)
  int refineSteps = 16;          ///< bicubic: fixed steps through the cell's box; 0 = from the cell's size on screen
  double maxErrorPx = 1;         ///< Refine::Auto and refineSteps 0 (cellPixels)
};

struct CastHit {
  bool hit = false;
  double t = 0;             ///< metres along the unit ray from the camera
  double col = 0, row = 0;  ///< level-0 grid coordinates of the hit (pixel-is-area)
  double heightM = 0;       ///< z of the hit / heightScale (metres)
  int level = -1;           ///< level of the box that was hit
  int steps = 0;            ///< boxes visited (the shader's loop iterations)
};

/// All levels of a store in memory (tiles decoded once). Throws tc::Error for a damaged tile.
class HeightPyramid {
 public:
  explicit HeightPyramid(const clipmap::Store& store);
  const clipmap::Manifest& manifest() const { return m_; }
  /// Max height (metres) of cell (cx, cy) at level l; NaN for nodata or outside the grid.
  float at(int level, int64_t cx, int64_t cy) const;

 private:
  clipmap::Manifest m_;                     // a copy: the pyramid outlives moves of the Store
  std::vector<std::vector<float>> levels_;  ///< [level][row * width + col]
};

/// Casts the ray through pixel (px + 0.5, py + 0.5) of cam (py = 0 is the top row). The camera is
/// the reference's own (Pinhole.h); a geo::Camera lends only its position and axes.
CastHit castPixel(const HeightPyramid& pyramid, const Pinhole& cam, int px, int py, const CastOptions& options);
CastHit castPixel(const HeightPyramid& pyramid, const geo::Camera& cam, int px, int py, const CastOptions& options);

/// l_opt at a grid point p (col, row, z in scaled metres) for cam, as the shader computes it:
/// the largest projected face of the level-0 box corner at floor(col), floor(row), z (one cell
/// along x, along y, one unit of z up), in normalised screen units [0,1]^2.
/// Paper: -log2(A * n * m); Pixel: 0.5 * log2(1 / (A * width * height)); then + bias, floored,
/// clamped to [0, L-1]. A corner at or behind the camera plane gives 0.
int lodOptimal(const Pinhole& cam, glm::dvec3 pGrid, const clipmap::Manifest& m, const CastOptions& options);

/// The level of lodOptimal's rule from the projected corner a of a level-0 box and its
/// neighbours one cell along x (b), along y (c) and one unit up (f), in normalised screen units,
/// for an image of width x height: the largest face's area A, Paper -log2(A n m), Pixel
/// 0.5 log2(1 / (A W H)), + bias, floored, clamped to [0, L-1] (a face of no size: L-1). Shared
/// by the flat and the globe reference.
int lodFromProjectedCorners(glm::dvec2 a, glm::dvec2 b, glm::dvec2 c, glm::dvec2 f, int width, int height,
                            const clipmap::Manifest& m, const CastOptions& options);
int lodOptimal(const geo::Camera& cam, glm::dvec3 pGrid, const clipmap::Manifest& m, const CastOptions& options);

/// The size on screen, in pixels, of the level-l cell at grid point p: 2^l times the square root
/// of the largest projected face (pixels^2) of the level-0 box corner lodOptimal measures there;
/// +inf when a corner is at or behind the camera plane.
double cellPixels(const Pinhole& cam, glm::dvec3 pGrid, int level);
/// What a hit on a level-l cell of cellPx pixels is refined with: options.refine, auto resolved
/// (linear above maxErrorPx, else none), and the bicubic steps (refineSteps, or for 0
/// ceil(cellPx / max(maxErrorPx, 0.25)) within 2..64).
std::pair<Refine, int> refineFor(const CastOptions& options, double cellPx);

}  // namespace tc::reference
