// The tile decoders (issue 13, clipmap/Codec.h): zstd and LERC blobs as a store's level file
// would hold them, any bytes. A decode either fails (false: the reader's checksum failure) or
// fills exactly one tile; and the input read as floats must come back from the LERC encoder
// within its max error (NaN where it was NaN).
//
// Input: byte 0 picks the codec (bit 0: zstd or lerc), the tile shape (bits 1-3) and the max
// error (bits 4-7: 0, 0.001, ... m); the rest is the blob, and also the texels to round-trip.
#include <cmath>
#include <cstring>
#include <vector>

#include "clipmap/Codec.h"
#include "tests/fuzz/FuzzTarget.h"

namespace {
struct Shape {
  int cols, rows;
};
constexpr Shape kShapes[] = {{4, 4}, {8, 2}, {2, 8}, {16, 16}, {1, 1}, {64, 64}, {3, 5}, {32, 4}};
constexpr double kErrors[] = {0, 0.001, 0.01, 0.1, 0.5, 1, 10, 1000};
}  // namespace

TC_FUZZ_TARGET(codec) {
  if (size < 1) return 0;
  const tc::clipmap::Codec codec = data[0] & 1 ? tc::clipmap::Codec::Lerc : tc::clipmap::Codec::Zstd;
  const Shape s = kShapes[(data[0] >> 1) % std::size(kShapes)];
  const double e = kErrors[(data[0] >> 4) % std::size(kErrors)];
  const size_t texels = size_t(s.cols) * size_t(s.rows), bytes = texels * 4;
  const char* blob = reinterpret_cast<const char*>(data + 1);
  return tc::fuzz::guarded([&] {
    std::vector<float> out(texels);
    std::vector<char> scratch;
    (void)tc::clipmap::decodeTile(codec, blob, size - 1, out.data(), bytes, scratch);
    if (codec != tc::clipmap::Codec::Lerc || size - 1 < bytes) return;
    // The encoder: the input's floats (infinities and huge values as nodata, as the builder
    // never gives them) within e after a round trip.
    std::vector<float> in(texels);
    std::memcpy(in.data(), blob, bytes);
    for (float& v : in)
      if (!std::isfinite(v) || std::abs(v) > 1e7f) v = NAN;
    const std::vector<char> enc = tc::clipmap::encodeTile(codec, in.data(), bytes, s.cols, s.rows, e);
    tc::fuzz::check(enc.size() <= tc::clipmap::maxEncodedBytes(bytes), "a lerc tile beyond maxEncodedBytes");
    tc::fuzz::check(tc::clipmap::decodeTile(codec, enc.data(), enc.size(), out.data(), bytes, scratch),
                    "a lerc tile it encoded does not decode");
    for (size_t i = 0; i < texels; ++i) {
      tc::fuzz::check(std::isnan(in[i]) == std::isnan(out[i]), "lerc lost the nodata mask");
      if (!std::isnan(in[i]))
        tc::fuzz::check(std::abs(double(out[i]) - double(in[i])) <= e + 1e-6 * std::max(1.0, std::abs(double(in[i]))),
                        "lerc beyond its max error");
    }
  });
}
