#include "clipmap/Codec.h"

#include <zstd.h>

#include <cstring>

#include "geo/Error.h"

namespace tc::clipmap {

namespace {
// Level 9: a store is written once and read many times; decoding speed is the same at any level.
constexpr int kZstdLevel = 9;
/// The planes taken as differences: the two high ones (sign, exponent, high mantissa), which
/// follow the terrain; the low mantissa bytes of real float heights are noise that differencing
/// only spreads.
constexpr size_t kDeltaBytes(size_t texels) { return 2 * texels; }
}  // namespace

const char* toString(Codec c) { return c == Codec::Zstd ? "zstd" : "raw"; }

std::optional<Codec> codecFromString(const std::string& s) {
  if (s == "raw") return Codec::Raw;
  if (s == "zstd") return Codec::Zstd;
  return std::nullopt;
}

size_t maxEncodedBytes(size_t rawBytes) { return ZSTD_compressBound(rawBytes); }

std::vector<char> encodeTile(Codec c, const void* texels, size_t rawBytes) {
  const auto* in = static_cast<const unsigned char*>(texels);
  if (c == Codec::Raw) return std::vector<char>(in, in + rawBytes);
  const size_t n = rawBytes / 4;
  std::vector<char> planes(rawBytes);
  // Byte planes, most significant first, the high two as differences along the rows (as TIFF's
  // floating point predictor, PREDICTOR=3, does for all): smooth terrain gives long runs of
  // small differences.
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < 4; ++b) planes[b * n + i] = char(in[4 * i + 3 - b]);
  for (size_t i = kDeltaBytes(n) - 1; i > 0; --i) planes[i] = char(planes[i] - planes[i - 1]);
  std::vector<char> out(ZSTD_compressBound(rawBytes));
  const size_t r = ZSTD_compress(out.data(), out.size(), planes.data(), planes.size(), kZstdLevel);
  if (ZSTD_isError(r)) throw Error(std::string("zstd cannot compress a tile: ") + ZSTD_getErrorName(r));
  out.resize(r);
  return out;
}

bool decodeTile(Codec c, const char* in, size_t n, void* out, size_t rawBytes, std::vector<char>& scratch) {
  if (c == Codec::Raw) {
    if (n != rawBytes) return false;
    std::memcpy(out, in, n);
    return true;
  }
  // The frame must say its size, and say exactly a tile's.
  const unsigned long long content = ZSTD_getFrameContentSize(in, n);
  if (content != rawBytes) return false;
  scratch.resize(rawBytes);
  const size_t r = ZSTD_decompress(scratch.data(), rawBytes, in, n);
  if (ZSTD_isError(r) || r != rawBytes) return false;
  const size_t k = rawBytes / 4;
  for (size_t i = 1; i < kDeltaBytes(k); ++i) scratch[i] = char(scratch[i] + scratch[i - 1]);
  auto* o = static_cast<unsigned char*>(out);
  for (size_t i = 0; i < k; ++i)
    for (size_t b = 0; b < 4; ++b) o[4 * i + 3 - b] = static_cast<unsigned char>(scratch[b * k + i]);
  return true;
}

}  // namespace tc::clipmap
