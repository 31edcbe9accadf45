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

namespace {

/// How a zstd tile was prepared, its first byte: the texels as they are (repeated whole values,
/// as resampled DEMs have, are long matches), or their byte planes with the high two as
/// differences (smooth real-valued terrain).
enum class Layout : char { Texels = 0, Planes = 1 };

std::vector<char> zstdFrame(Layout layout, const char* data, size_t n) {
  std::vector<char> out(1 + ZSTD_compressBound(n));
  out[0] = char(layout);
  const size_t r = ZSTD_compress(out.data() + 1, out.size() - 1, data, n, kZstdLevel);
  if (ZSTD_isError(r)) throw Error(std::string("zstd cannot compress a tile: ") + ZSTD_getErrorName(r));
  out.resize(1 + r);
  return out;
}

}  // namespace

std::vector<char> encodeTile(Codec c, const void* texels, size_t rawBytes) {
  const auto* in = static_cast<const unsigned char*>(texels);
  if (c == Codec::Raw) return std::vector<char>(in, in + rawBytes);
  const size_t n = rawBytes / 4;
  // Byte planes, most significant first, the high two as differences along the rows (as TIFF's
  // floating point predictor, PREDICTOR=3, does for all): smooth terrain gives long runs of
  // small differences.
  std::vector<char> planes(rawBytes);
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < 4; ++b) planes[b * n + i] = char(in[4 * i + 3 - b]);
  for (size_t i = kDeltaBytes(n) - 1; i > 0; --i) planes[i] = char(planes[i] - planes[i - 1]);
  // Both layouts, the smaller kept: each wins on some real data (ETOPO5: planes; the resampled
  // Marble SRTM3 mosaic, whose floats repeat: the texels).
  std::vector<char> a = zstdFrame(Layout::Planes, planes.data(), rawBytes);
  std::vector<char> b = zstdFrame(Layout::Texels, reinterpret_cast<const char*>(in), rawBytes);
  return b.size() < a.size() ? b : a;
}

bool decodeTile(Codec c, const char* in, size_t n, void* out, size_t rawBytes, std::vector<char>& scratch) {
  if (c == Codec::Raw) {
    if (n != rawBytes) return false;
    std::memcpy(out, in, n);
    return true;
  }
  if (n < 2 || (in[0] != char(Layout::Texels) && in[0] != char(Layout::Planes))) return false;
  const Layout layout = Layout(in[0]);
  ++in;
  --n;
  // The frame must say its size, and say exactly a tile's.
  const unsigned long long content = ZSTD_getFrameContentSize(in, n);
  if (content != rawBytes) return false;
  if (layout == Layout::Texels) {
    const size_t r = ZSTD_decompress(out, rawBytes, in, n);
    return !ZSTD_isError(r) && r == rawBytes;
  }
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

size_t maxEncodedBytes(size_t rawBytes) { return 1 + ZSTD_compressBound(rawBytes); }

}  // namespace tc::clipmap
