#pragma once
// Writing rendered frames: 8-bit sRGB PNG and float EXR with named channels. Files appear
// atomically (written under a temporary name, then renamed), so a failed write never leaves a
// partial image that looks valid.

#include <string>
#include <vector>

#include "app/render/RayCaster.h"
#include "geo/Georef.h"

namespace tc::render {

/// Throws tc::Error naming the file.
void writePng(const std::string& path, const Frame& frame);

/// Channels lat, lon, height, col, row, distance, level, steps (float32; NaN where the ray
/// misses, steps always). lat/lon are computed in double from (col, row) through georef.
void writeExr(const std::string& path, const Frame& frame, const geo::Georef& georef);
/// Several stores (StoreStack): lat/lon through the georef of the store each pixel hit
/// (frame.store); col and row are in that store's grid, and the channel "store" says which
/// (its index in `georefs`, NaN on a miss).
void writeExr(const std::string& path, const Frame& frame, const std::vector<geo::Georef>& georefs);

}  // namespace tc::render
