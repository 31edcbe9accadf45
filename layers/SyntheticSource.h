#pragma once
// Deterministic synthetic height rasters generated row by row (no intermediate file), for
// out-of-core and scale tests. Everything made here is SYNTHETIC and is labelled so wherever a
// number from it is reported.

#include <memory>
#include <string>

#include "layers/RasterSource.h"

namespace tc::layers {

/// True if spec names a synthetic source ("synthetic:...").
bool isSyntheticSpec(const std::string& spec);

/// "synthetic:fractal:WxH[:SEED]" — fractal value-noise terrain, 0..~3000 m, on a 1 m UTM 32N
/// grid; "synthetic:city[:WxH[:CELL_M[:SEED]]]" — a procedural city (layers/SyntheticCity.h),
/// by default the paper's City 2 size, 83,600 x 105,200 at 0.25 m. Throws tc::Error for a
/// malformed spec.
std::unique_ptr<RasterSource> openSyntheticSource(const std::string& spec);

}  // namespace tc::layers
