#pragma once
// SYNTHETIC global grid at Blue Marble size (default 86,400 x 43,200, 15"): ETOPO5 (read from its
// tile store, so no GDAL is needed) interpolated bilinearly, plus zero-mean fractal detail finer
// than an ETOPO5 cell, stronger in high relief. The large-scale shape stays ETOPO5's. Generated
// row by row on all cores; for scale tests only, labelled synthetic wherever reported.

#include <memory>
#include <string>

#include "layers/RasterSource.h"

namespace tc::clipmap {

/// "synthetic:global:ETOPO5_STORE[:WxH[:SEED]]". Throws tc::Error for a bad spec or store.
std::unique_ptr<layers::RasterSource> openSyntheticGlobal(const std::string& spec);

}  // namespace tc::clipmap
