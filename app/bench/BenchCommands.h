#pragma once
// `terracast bench views|shading|refine`: per-view benchmarks of stores with every tile resident,
// each from the store's camera set (app/bench/BenchViewSet.h). Declared with their options here,
// run from the command line (app/cli/CommandLine.h).

#include "app/cli/CommandLine.h"

namespace tc::bench {

/// Each LOD rule against exact mode (level 0 everywhere): ms per frame, steps and texel fetches per ray.
cli::CommandDecl benchViewsCommand();
/// What a hit pixel shows (issue 4): plain, colour-mapped, textured, split.
cli::CommandDecl benchShadingCommand();
/// Surface refinement (issue 5): none, linear, bicubic; cost and quality against a dense reference.
cli::CommandDecl benchRefineCommand();

}  // namespace tc::bench
