// The script fuzzer's stand-in for app/render/ImageFiles.cpp and layers/PointPlaces.cpp, so
// that fuzz_script links no OpenImageIO and no GDAL/OGR (whose shared-library closures cannot
// travel to the GPU device, where the long runs are made). A placemark file set by a fuzzed
// line is refused with one line, as an unreadable one is. Unreachable there: the fuzzed viewer model has no caster, so `screenshot` stops
// before writing ("nothing is rendered yet"), and the harness skips the command anyway.
#include "app/render/ImageFiles.h"
#include "geo/Error.h"
#include "layers/PointPlaces.h"

namespace tc::layers {

std::vector<PointPlace> readPointPlaces(const std::string& path) {
  throw Error(path + ": placemark files are not read in the script fuzzer");
}

}  // namespace tc::layers

namespace tc::render {

void writePng(const std::string& path, const Frame&) {
  throw Error(path + ": images are not written in the script fuzzer");
}

void writeDisplayImage(const std::string& path, const Frame&) {
  throw Error(path + ": images are not written in the script fuzzer");
}

void writeExr(const std::string& path, const Frame&, const geo::Georef&) {
  throw Error(path + ": images are not written in the script fuzzer");
}

}  // namespace tc::render
