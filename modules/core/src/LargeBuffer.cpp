#include "viren/core/LargeBuffer.h"

#include <sys/mman.h>

#include <cstdlib>
#include <cstring>
#include <new>
#include <thread>

namespace viren {

void* allocateZeroedLarge(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  if (bytes == 0) bytes = 1;
  void* mem = nullptr;
  if (bytes < 4 * kHuge) {
    mem = std::calloc(1, bytes);
    if (!mem) throw std::bad_alloc();
    return mem;
  }
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  if (posix_memalign(&mem, kHuge, rounded) != 0 || !mem) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(mem, rounded, MADV_HUGEPAGE);
#endif
  // First touch of the pages (the kernel zeroes each huge page on its fault) costs about a
  // quarter of reading a gzip CT: large buffers are touched on two threads.
  if (bytes >= (std::size_t(64) << 20) && std::thread::hardware_concurrency() > 1) {
    const std::size_t half = bytes / 2 / kHuge * kHuge;
    std::thread second(
        [mem, half, bytes] { std::memset(static_cast<char*>(mem) + half, 0, bytes - half); });
    std::memset(mem, 0, half);
    second.join();
  } else {
    std::memset(mem, 0, bytes);
  }
  return mem;
}

void freeLarge(void* p) noexcept { std::free(p); }

}  // namespace viren
