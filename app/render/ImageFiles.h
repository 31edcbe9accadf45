#pragma once
// Writing rendered frames: 8-bit sRGB PNG and float EXR with named channels. Files appear
// atomically (written under a temporary name, then renamed), so a failed write never leaves a
// partial image that looks valid.

#include <cctype>
#include <string>
#include <vector>

#include "app/render/RayCaster.h"
#include "geo/Georef.h"

namespace tc::render {

/// Throws tc::Error naming the file.
void writePng(const std::string& path, const Frame& frame);

/// The displayed image in the format its name asks for (OIIO's writers): .png (8-bit sRGB RGBA),
/// .jpg/.jpeg (8-bit sRGB RGB, quality 92), .tif/.tiff (8-bit sRGB RGBA, deflate), .exr (half
/// float RGBA in linear light: the display's sRGB encoding undone). Throws tc::Error naming the file.
void writeDisplayImage(const std::string& path, const Frame& frame);
/// `path`'s extension, lower case, with its dot ("" without one).
inline std::string lowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.'), slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}
/// Whether writeDisplayImage takes `path`'s extension (case-insensitive). Inline: the script
/// fuzzer, which links no image writers (tests/fuzz/NoImageFiles.cpp), checks names with it too.
inline bool isDisplayImageName(const std::string& path) {
  const std::string e = lowerExtension(path);
  return e == ".png" || e == ".jpg" || e == ".jpeg" || e == ".tif" || e == ".tiff" || e == ".exr";
}
/// What a display image's name may end in, for errors: ".png, .jpg, .tif or .exr".
inline constexpr const char* kDisplayImageNames = ".png, .jpg, .tif or .exr";

/// Channels lat, lon, height, col, row, distance, level, steps (float32; NaN where the ray
/// misses, steps always). lat/lon are computed in double from (col, row) through georef.
void writeExr(const std::string& path, const Frame& frame, const geo::Georef& georef);
/// Several stores (StoreStack): lat/lon through the georef of the store each pixel hit
/// (frame.store); col and row are in that store's grid, and the channel "store" says which
/// (its index in `georefs`, NaN on a miss).
void writeExr(const std::string& path, const Frame& frame, const std::vector<geo::Georef>& georefs);

}  // namespace tc::render
