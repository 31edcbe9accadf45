// The script fuzzer's stand-in for app/render/ImageFiles.cpp, so that fuzz_script links no
// OpenImageIO (whose shared-library closure cannot travel to the GPU device, where the long runs
// are made). Unreachable there: the fuzzed viewer model has no caster, so `screenshot` stops
// before writing ("nothing is rendered yet"), and the harness skips the command anyway.
#include "app/render/ImageFiles.h"
#include "geo/Error.h"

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
