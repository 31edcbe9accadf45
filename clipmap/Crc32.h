#pragma once
#include <cstddef>
#include <cstdint>

namespace tc::clipmap {
/// CRC-32 (IEEE 802.3, as zlib's crc32). Pass the previous value to continue a running CRC.
uint32_t crc32(const void* data, size_t bytes, uint32_t crc = 0);
}  // namespace tc::clipmap
