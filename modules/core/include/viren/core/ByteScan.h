#pragma once
/// \file ByteScan.h
/// Finding nonzero bytes in the mostly empty rows of CT-sized masks, eight bytes at a time.

#include <cstdint>
#include <cstring>

namespace viren {

/// Index of the first nonzero byte of p[0, n), or -1 when all are zero.
inline std::int64_t firstNonZeroByte(const std::uint8_t* p, std::int64_t n) {
  std::int64_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    if (w) break;
  }
  for (; i < n; ++i)
    if (p[i]) return i;
  return -1;
}

}  // namespace viren
