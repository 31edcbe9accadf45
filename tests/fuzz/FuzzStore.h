#pragma once
// Small stores written by the fuzz targets themselves (one temporary directory per process,
// removed at exit): a manifest over the given level bytes, in the format Store::open reads.

#include <cstdint>
#include <string>
#include <vector>

#include "clipmap/Manifest.h"

namespace tc::fuzz {

/// A height store of width x height cells in tiles of tileW x tileH, geographic, 0.01° cells with
/// its corner at (lat0, lon0). levelBytes[l] is written as level l's file as it is (any size);
/// tile CRCs are those of the bytes when `rightCrcs` and the bytes are long enough, else 0.
/// Returns the store's directory (the same one each call: it is rewritten).
std::string writeStore(int64_t width, int64_t height, int tileW, int tileH, const std::vector<std::string>& levelBytes,
                       bool rightCrcs, double lat0 = 50, double lon0 = 10);

/// The manifest writeStore would write (levels, tiles and CRCs of `levelBytes`).
clipmap::Manifest storeManifest(int64_t width, int64_t height, int tileW, int tileH,
                                const std::vector<std::string>& levelBytes, bool rightCrcs, double lat0, double lon0);

}  // namespace tc::fuzz
