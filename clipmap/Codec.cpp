#include "clipmap/Codec.h"

#include <Lerc_c_api.h>
#include <zstd.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <algorithm>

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

const char* toString(Codec c) { return c == Codec::Zstd ? "zstd" : c == Codec::Lerc ? "lerc" : "raw"; }

std::optional<Codec> codecFromString(const std::string& s) {
  if (s == "raw") return Codec::Raw;
  if (s == "zstd") return Codec::Zstd;
  if (s == "lerc") return Codec::Lerc;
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

constexpr unsigned kLercFloat = 6;  // Lerc_types.h DataType::dt_float

std::vector<char> lercEncode(const float* texels, size_t n, int cols, int rows, double maxError) {
  if (cols <= 0 || rows <= 0 || size_t(cols) * size_t(rows) != n) throw Error("lerc: a tile's size is not cols x rows");
  std::vector<float> data(texels, texels + n);
  std::vector<unsigned char> valid(n);
  size_t nValid = 0;
  for (size_t i = 0; i < n; ++i) {
    valid[i] = std::isnan(data[i]) ? 0 : 1;
    if (!valid[i]) data[i] = 0;
    nValid += valid[i];
  }
  const unsigned char* mask = nValid == n ? nullptr : valid.data();
  unsigned int size = 0;
  if (lerc_computeCompressedSize(data.data(), kLercFloat, 1, cols, rows, 1, mask ? 1 : 0, mask, maxError, &size) != 0)
    throw Error("lerc cannot size a tile");
  std::vector<char> out(size);
  unsigned int written = 0;
  if (lerc_encode(data.data(), kLercFloat, 1, cols, rows, 1, mask ? 1 : 0, mask, maxError,
                  reinterpret_cast<unsigned char*>(out.data()), size, &written) != 0)
    throw Error("lerc cannot compress a tile");
  out.resize(written);
  return out;
}

bool lercDecode(const char* in, size_t n, float* out, size_t texels) {
  // The blob must say one band of float samples, exactly a tile's number of them.
  unsigned int info[11] = {};
  double range[3] = {};
  const auto* blob = reinterpret_cast<const unsigned char*>(in);
  if (n > 0xffffffffu || lerc_getBlobInfo(blob, unsigned(n), info, range, 11, 3) != 0) return false;
  const unsigned cols = info[3], rows = info[4], bands = info[5], depth = info[2], masks = info[8];
  if (info[1] != kLercFloat || depth != 1 || bands != 1 || masks > 1 || info[7] != n ||
      size_t(cols) * size_t(rows) != texels)
    return false;
  thread_local std::vector<unsigned char> valid;
  valid.assign(texels, 1);
  if (lerc_decode(blob, unsigned(n), 1, valid.data(), 1, int(cols), int(rows), 1, kLercFloat, out) != 0) return false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = 0; i < texels; ++i)
    if (!valid[i]) out[i] = nan;
  return true;
}

}  // namespace

std::vector<char> encodeTile(Codec c, const void* texels, size_t rawBytes, int cols, int rows, double maxError) {
  const auto* in = static_cast<const unsigned char*>(texels);
  if (c == Codec::Raw) return std::vector<char>(in, in + rawBytes);
  if (c == Codec::Lerc) return lercEncode(static_cast<const float*>(texels), rawBytes / 4, cols, rows, maxError);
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
  if (c == Codec::Lerc) return rawBytes % 4 == 0 && lercDecode(in, n, static_cast<float*>(out), rawBytes / 4);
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

// lerc's worst case: a header, the mask, and each sample raw.
size_t maxEncodedBytes(size_t rawBytes) { return std::max<size_t>(1 + ZSTD_compressBound(rawBytes), 2 * rawBytes + 4096); }

}  // namespace tc::clipmap
