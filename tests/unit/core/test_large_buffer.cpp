// LargeBuffer: zeroed, usable for small and huge-page-sized blocks.

#include <gtest/gtest.h>

#include <cstdint>

#include "viren/core/LargeBuffer.h"

TEST(LargeBuffer, SmallAndLargeBlocksAreZeroedAndWritable) {
  for (std::size_t n : {std::size_t{1}, std::size_t{4096}, std::size_t{20} << 20}) {
    viren::LargeBuffer<std::uint16_t> b(n);
    ASSERT_EQ(b.size(), n);
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < n; i += 997) sum += b[i];
    EXPECT_EQ(sum, 0u);
    b[n - 1] = 7;
    EXPECT_EQ(b.data()[n - 1], 7);
  }
  const viren::LargeBuffer<int> empty;
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_EQ(empty.data(), nullptr);
}
