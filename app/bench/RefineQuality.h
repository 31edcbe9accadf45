#pragma once
// The quality half of `terracast bench refine` (issue 5): the ray caster's hits at exact LOD
// against a dense CPU reference — each ray's exact crossing of the bilinear interpolant of the
// level-0 samples, found by fine marching and bisection — and the hillshaded colour there.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "app/reference/CpuRayCaster.h"
#include "app/render/RayCaster.h"
#include "geo/Camera.h"

namespace tc::bench {

/// Per pixel of one camera: the distance to the reference surface along the ray (-1: no hit)
/// and the 8-bit sRGB colour the default colour map and hillshade give there.
struct DenseReference {
  std::vector<double> t;
  std::vector<std::array<int, 3>> rgb;
};

/// The dense reference's ray search (issue 14: fast enough for city-size stores). Its march of
/// 1/16-cell steps (finer where the ray is steep) and 50 bisections, over the bilinear
/// interpolant of the level-0 samples (nodata at H_min, heights times the scale), skips what a
/// max pyramid of its own proves empty: a level-l cell bounds its 2^l x 2^l samples and the ring
/// of samples around them, which the interpolant inside the cell reads. `crossing` and
/// `crossingMarched` (every sample checked) give the same t, bit for bit.
class DenseBounds {
 public:
  DenseBounds(const reference::HeightPyramid& pyramid, double heightScale);
  /// The same bounds (shared, not rebuilt: they hold raw metres) at another height scale.
  DenseBounds withScale(double heightScale) const;
  const reference::HeightPyramid& pyramid() const { return pyramid_; }
  double heightScale() const { return S_; }
  /// The first crossing of the ray o + t d (grid columns, rows, scaled metres), or -1.
  double crossing(glm::dvec3 o, glm::dvec3 d) const;
  double crossingMarched(glm::dvec3 o, glm::dvec3 d) const;
  int levels() const { return int(levels_->size()); }

 private:
  struct Level {
    int64_t width = 0, height = 0;
    std::vector<float> max;  ///< raw metres, nodata as H_min
  };
  const reference::HeightPyramid& pyramid_;
  double S_;
  std::shared_ptr<const std::vector<Level>> levels_;  ///< [0] is level 1 (2 x 2 samples), the last is 1 x 1
};

/// The reference of `cam` over level 0 of `pyramid`, heights times `heightScale`. CPU only (DenseBounds).
DenseReference denseReference(const reference::HeightPyramid& pyramid, const geo::Camera& cam, double heightScale);

/// The reference over a multi-threaded sweep of the rows (`threads` 0: every core).
DenseReference denseReference(const reference::HeightPyramid& pyramid, const geo::Camera& cam, double heightScale,
                              int threads);
/// The same with bounds built once (their pyramid, at their height scale; DenseBounds::withScale).
DenseReference denseReference(const DenseBounds& bounds, const geo::Camera& cam, int threads);

/// How far two hit masks' silhouettes lie apart (issue 14). A silhouette pixel is a hit pixel
/// with a missed 4-neighbour inside the image; each silhouette pixel of either mask is as far
/// off as the Euclidean distance (px) to the nearest silhouette pixel of the other (0 where they
/// coincide). mean: over the silhouette pixels of both; p95 and max likewise. Both masks empty
/// or both without silhouette: 0. One has a silhouette, the other none: the image's diagonal.
struct SilhouetteError {
  double meanPx = 0, p95Px = 0, maxPx = 0;
  int pixels = 0;  ///< silhouette pixels of both masks together
};
SilhouetteError silhouetteError(const std::vector<uint8_t>& refMask, const std::vector<uint8_t>& testMask, int width,
                                int height);

/// How a frame (cast with `cam`) differs from the reference.
struct RefineError {
  double hitMaskPct = 0;  ///< pixels hit in one and missed in the other, % of all
  double depthP50 = 0;    ///< |distance error| in level-0 cells (horizontal), median over both-hit pixels
  double depthP95 = 0;
  double imageMeanAbs = 0;  ///< mean absolute 8-bit colour difference over both-hit pixels
  SilhouetteError silhouette;  ///< of the hit masks
  double psnrDb = 0;  ///< of the colour over both-hit pixels (8-bit peak; 99 when identical)
};
RefineError compareWithReference(const render::Frame& f, const DenseReference& ref, const geo::Camera& cam);

}  // namespace tc::bench
