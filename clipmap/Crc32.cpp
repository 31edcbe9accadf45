#include "clipmap/Crc32.h"

#include <zlib.h>

namespace tc::clipmap {

// zlib's (braided, several bytes a cycle): 4x the slicing-by-4 table walk this replaced, and the
// same values (tests/test_pyramid.cpp checks the standard check value).
uint32_t crc32(const void* data, size_t bytes, uint32_t crc) {
  return uint32_t(::crc32_z(crc, static_cast<const unsigned char*>(data), bytes));
}

}  // namespace tc::clipmap
