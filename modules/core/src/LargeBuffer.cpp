#include "viren/core/LargeBuffer.h"

#include <sys/mman.h>

#include <cstdlib>
#include <cstring>
#include <new>
#include <thread>

namespace viren {

void* allocateZeroedLarge(std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t(2) << 20;
  // Never a null result for an empty request: callers treat null as allocation failure.
  if (bytes == 0) bytes = 1;
  void* mem = nullptr;
  // Small buffers: calloc, which gets pre-zeroed pages from the kernel for large sizes anyway.
  if (bytes < 4 * kHuge) {
    mem = std::calloc(1, bytes);
    if (!mem) throw std::bad_alloc();
    return mem;
  }
  // 2 MiB alignment and a whole number of 2 MiB pages, so the kernel can back the block with
  // transparent huge pages (MADV_HUGEPAGE is a hint; without THP it changes nothing).
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  if (posix_memalign(&mem, kHuge, rounded) != 0 || !mem) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  madvise(mem, rounded, MADV_HUGEPAGE);
#endif
  // First touch of the pages (the kernel zeroes each huge page on its fault) costs about a
  // quarter of reading a gzip CT: large buffers are touched on two threads.
  if (bytes >= (std::size_t(64) << 20) && std::thread::hardware_concurrency() > 1) {
    // Split on a huge-page boundary so no page is faulted in by both threads.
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

// posix_memalign and calloc memory alike are released with free().
void freeLarge(void* p) noexcept { std::free(p); }

}  // namespace viren
