#include "clipmap/Codec.h"

#include <Lerc_c_api.h>
#include <zstd.h>

#include <cmath>
#include <memory>
#include <cstring>
#include <limits>
#include <algorithm>

#include "geo/Error.h"

namespace tc::clipmap {

namespace {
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

/// The thread's compression context, kept: a fresh one a tile (ZSTD_compress) allocates and
/// clears its tables every time.
ZSTD_CCtx* cctx() {
  thread_local std::unique_ptr<ZSTD_CCtx, size_t (*)(ZSTD_CCtx*)> c(ZSTD_createCCtx(), ZSTD_freeCCtx);
  if (!c) throw Error("zstd: cannot make a compression context (out of memory)");
  return c.get();
}

std::vector<char> zstdFrame(Layout layout, const char* data, size_t n, int level) {
  std::vector<char> out(1 + ZSTD_compressBound(n));
  out[0] = char(layout);
  const size_t r = ZSTD_compressCCtx(cctx(), out.data() + 1, out.size() - 1, data, n, level);
  if (ZSTD_isError(r)) throw Error(std::string("zstd cannot compress a tile: ") + ZSTD_getErrorName(r));
  out.resize(1 + r);
  return out;
}

constexpr unsigned kLercFloat = 6;  // Lerc_types.h DataType::dt_float

std::vector<char> lercEncode(const float* texels, size_t n, int cols, int rows, double maxError) {
  if (cols <= 0 || rows <= 0 || size_t(cols) * size_t(rows) != n) throw Error("lerc: a tile's size is not cols x rows");
  thread_local std::vector<float> data;
  thread_local std::vector<unsigned char> valid;
  data.assign(texels, texels + n);
  valid.resize(n);
  size_t nValid = 0;
  for (size_t i = 0; i < n; ++i) {
    valid[i] = std::isnan(data[i]) ? 0 : 1;
    if (!valid[i]) data[i] = 0;
    nValid += valid[i];
  }
  const unsigned char* mask = nValid == n ? nullptr : valid.data();
  // Encoded once into room for the raw texels, the mask and LERC's headers (sizing first would
  // encode twice); sized only in the rare case that this is too little.
  unsigned int size = unsigned(std::min<size_t>(0xffffffffu, 4 * n + n / 8 + 4096)), written = 0;
  thread_local std::vector<char> buf;
  if (buf.size() < size) buf.resize(size);
  auto encode = [&] {
    return lerc_encode(data.data(), kLercFloat, 1, cols, rows, 1, mask ? 1 : 0, mask, maxError,
                       reinterpret_cast<unsigned char*>(buf.data()), size, &written) == 0;
  };
  if (!encode()) {
    if (lerc_computeCompressedSize(data.data(), kLercFloat, 1, cols, rows, 1, mask ? 1 : 0, mask, maxError, &size) != 0)
      throw Error("lerc cannot size a tile");
    if (buf.size() < size) buf.resize(size);
    if (!encode()) throw Error("lerc cannot compress a tile");
  }
  return std::vector<char>(buf.begin(), buf.begin() + written);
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

/// n texels as byte planes, most significant first, the high two as differences along the rows
/// (as TIFF's floating point predictor, PREDICTOR=3, does for all): smooth terrain gives long
/// runs of small differences.
void toPlanes(const unsigned char* in, size_t n, std::vector<char>& planes) {
  planes.resize(4 * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t b = 0; b < 4; ++b) planes[b * n + i] = char(in[4 * i + 3 - b]);
  for (size_t i = kDeltaBytes(n) - 1; i > 0; --i) planes[i] = char(planes[i] - planes[i - 1]);
}

}  // namespace

std::vector<char> encodeTile(Codec c, const void* texels, size_t rawBytes, int cols, int rows, double maxError,
                             int zstdLevel) {
  const auto* in = static_cast<const unsigned char*>(texels);
  if (c == Codec::Raw) return std::vector<char>(in, in + rawBytes);
  if (c == Codec::Lerc) return lercEncode(static_cast<const float*>(texels), rawBytes / 4, cols, rows, maxError);
  const size_t n = rawBytes / 4;
  // Which layout: each wins on some real data (ETOPO5: planes; the resampled Marble SRTM3
  // mosaic, whose floats repeat: the texels). Both tried on the tile's first rows (an eighth) at
  // zstd's fastest level, then the whole tile encoded once, in the smaller one's layout.
  const size_t ns = std::min(n, std::max<size_t>(n / 8, 1024));
  thread_local std::vector<char> planes, frame;
  toPlanes(in, ns, planes);
  frame.resize(ZSTD_compressBound(4 * ns));
  const size_t sp = ZSTD_compressCCtx(cctx(), frame.data(), frame.size(), planes.data(), 4 * ns, 1);
  const size_t st = ZSTD_compressCCtx(cctx(), frame.data(), frame.size(), in, 4 * ns, 1);
  if (ZSTD_isError(sp) || ZSTD_isError(st)) throw Error("zstd cannot compress a tile");
  if (st <= sp) return zstdFrame(Layout::Texels, reinterpret_cast<const char*>(in), rawBytes, zstdLevel);
  toPlanes(in, n, planes);
  return zstdFrame(Layout::Planes, planes.data(), rawBytes, zstdLevel);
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
