#pragma once
// Shared pieces of the SYNTHETIC sources: a 64-bit integer hash and row-parallel generation.

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace tc::layers::synth {

/// Deterministic hash of two lattice coordinates and a salt (SplitMix-style finaliser).
inline uint32_t hash3(int64_t a, int64_t b, uint32_t c) {
  uint64_t h = uint64_t(a) * 0x9E3779B97F4A7C15ull ^ uint64_t(b) * 0xC2B2AE3D27D4EB4Full ^ uint64_t(c) * 0x165667B19E3779F9ull;
  h ^= h >> 31;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 29;
  return uint32_t(h);
}

/// A hash as a uniform number in [0, 1].
inline double unit(uint32_t h) { return double(h) / 4294967295.0; }

/// Runs rowFn(r) for r in [0, count) on up to all hardware threads (rows are independent).
template <class RowFn>
void parallelRows(int64_t count, RowFn rowFn, int threads = 0) {
  const int hw = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  const int n = int(std::min<int64_t>(hw, count));
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i)
    pool.emplace_back([&, i] {
      for (int64_t r = count * i / n; r < count * (i + 1) / n; ++r) rowFn(r);
    });
  for (auto& t : pool) t.join();
}

}  // namespace tc::layers::synth
