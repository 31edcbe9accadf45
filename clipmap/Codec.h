#pragma once
// Per-tile codecs of a store (issue 13, docs/STORE.md "Codecs"). `zstd`: one byte saying the
// layout, then one zstd frame of the tile: either its texels as they are, or their four byte
// planes with the high two as row differences (the exponents and high mantissa bytes of
// neighbouring heights are alike) — whichever is smaller for that tile. Lossless: a decoded tile
// is bit-identical to the raw one, and its CRC is the raw one's. `lerc`: Esri's Limited Error
// Raster Compression of the tile's floats with a valid-sample mask (nodata), each sample within
// the store's max error of what was built (0: lossless); the CRC is the decoded tile's.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tc::clipmap {

enum class Codec { Raw = 0, Zstd = 1, Lerc = 2 };
const char* toString(Codec c);
/// "raw" / "zstd" / "lerc"; nullopt for anything else.
std::optional<Codec> codecFromString(const std::string& s);

/// The most bytes one encoded tile of `rawBytes` may take (what a manifest may claim).
size_t maxEncodedBytes(size_t rawBytes);
/// zstd's compression level when none is given (`--codec zstd[:LEVEL]`): the knee of size
/// against build time on the real DEMs (docs/BENCHMARKS.md "Pyramid build against GDAL");
/// decoding is as fast at any level.
inline constexpr int kDefaultZstdLevel = 5;
/// Encodes `rawBytes` (a multiple of 4) of texels. Throws tc::Error if the codec fails.
/// lerc: `texels` are cols x rows floats (NaN = nodata), each decoded within maxError.
/// zstd: at zstdLevel (1..19).
std::vector<char> encodeTile(Codec c, const void* texels, size_t rawBytes, int cols = 0, int rows = 0,
                             double maxError = 0, int zstdLevel = kDefaultZstdLevel);
/// Decodes `n` bytes into exactly `rawBytes` at `out`; false for anything that does not decode
/// to exactly that (a corrupt or truncated tile). Any thread; scratch is the caller's.
bool decodeTile(Codec c, const char* in, size_t n, void* out, size_t rawBytes, std::vector<char>& scratch);

}  // namespace tc::clipmap
