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

/// Index of the last nonzero byte of p[0, n), or -1 when all are zero.
inline std::int64_t lastNonZeroByte(const std::uint8_t* p, std::int64_t n) {
  std::int64_t i = n;
  for (; i - 8 >= 0; i -= 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i - 8, 8);
    if (w) break;
  }
  for (; i > 0; --i)
    if (p[i - 1]) return i - 1;
  return -1;
}

/// Number of nonzero bytes of p[0, n), eight at a time (zero words cost one compare).
inline std::int64_t countNonZeroBytes(const std::uint8_t* p, std::int64_t n) {
  constexpr std::uint64_t kLow7 = 0x7f7f7f7f7f7f7f7fULL;
  std::int64_t c = 0, i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    if (!w) continue;
    // High bit of each byte set when the byte is nonzero.
    const std::uint64_t t = (((w & kLow7) + kLow7) | w) & ~kLow7;
    c += __builtin_popcountll(t);
  }
  for (; i < n; ++i) c += p[i] != 0;
  return c;
}

}  // namespace viren
