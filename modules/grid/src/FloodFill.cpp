#include "viren/grid/FloodFill.h"

#include <cstring>
#include <string>

#include "viren/core/Error.h"

namespace viren::grid {

namespace {
// Progress and cancel are checked about every million filled voxels (see FloodFill.h).
constexpr std::int64_t kProgressEvery = 1 << 20;
}  // namespace

void checkConnectivity(int c) {
  if (c != 6 && c != 26) throw Error("connectivity must be 6 or 26, not " + std::to_string(c));
}

std::int64_t floodFill(std::uint8_t* g, const Dims3& d, const std::vector<std::int64_t>& seeds,
                       std::uint8_t from, std::uint8_t to, int connectivity,
                       const Progress::Range& progress, std::int64_t expectedTotal) {
  if (from == to) throw Error("floodFill: the fill value equals the value it replaces");
  checkConnectivity(connectivity);
  const std::int64_t nx = d[0], ny = d[1], nz = d[2];
  if (nx <= 0 || ny <= 0 || nz <= 0) return 0;
  // Spans store their coordinates as 32-bit integers to keep the stack small.
  if (nx > INT32_MAX || ny > INT32_MAX || nz > INT32_MAX)
    throw Error("floodFill: grid axis longer than 2^31 voxels");
  const std::int64_t n = nx * ny * nz;
  struct RowStep {
    int dj, dk;
  };
  // Neighbour rows of a run: 6-connectivity reaches the four rows sharing a face; 26 reaches
  // all eight around it, and widens the scanned x range by one (ext) for the diagonal voxels.
  static constexpr RowStep kSteps6[] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}};
  static constexpr RowStep kSteps26[] = {{-1, -1}, {0, -1}, {1, -1}, {-1, 0},
                                         {1, 0},   {-1, 1}, {0, 1},  {1, 1}};
  const RowStep* steps = connectivity == 26 ? kSteps26 : kSteps6;
  const int stepCount = connectivity == 26 ? 8 : 4;
  const std::int64_t ext = connectivity == 26 ? 1 : 0;

  // A filled run [l, r] of row (j, k) whose neighbour rows are still to be scanned. Runs are
  // filled when they are found, so each is pushed exactly once.
  struct Span {
    std::int32_t j, k, l, r;
  };
  // An explicit stack instead of recursion: a long tube would overflow the call stack.
  std::vector<Span> stack;
  stack.reserve(4096);
  std::int64_t filled = 0, nextReport = kProgressEvery;
  // `from` repeated in all eight bytes, to compare eight voxels at once.
  const std::uint64_t pattern = 0x0101010101010101ULL * from;

  // First index in [x, b] holding `from`, or b + 1; skips 8 bytes at a time.
  auto findFrom = [&](const std::uint8_t* q, std::int64_t x, std::int64_t b) {
    while (x + 8 <= b + 1) {
      std::uint64_t w;
      std::memcpy(&w, q + x, 8);
      const std::uint64_t v = w ^ pattern;  // zero bytes where q == from
      if ((v - 0x0101010101010101ULL) & ~v & 0x8080808080808080ULL) break;
      x += 8;
    }
    while (x <= b && q[x] != from) ++x;
    return x;
  };
  // Last index of the run of `from` that starts at x (q[x] == from).
  auto runEnd = [&](const std::uint8_t* q, std::int64_t x) {
    ++x;
    while (x + 8 <= nx) {
      std::uint64_t w;
      std::memcpy(&w, q + x, 8);
      if (w != pattern) break;
      x += 8;
    }
    while (x < nx && q[x] == from) ++x;
    return x - 1;
  };
  // Fills the run through x of row (j, k) and pushes it.
  auto takeRun = [&](std::uint8_t* q, std::int64_t x, std::int64_t j, std::int64_t k) {
    std::int64_t l = x;
    while (l > 0 && q[l - 1] == from) --l;
    const std::int64_t r = runEnd(q, x);
    std::memset(q + l, to, static_cast<std::size_t>(r - l + 1));
    filled += r - l + 1;
    stack.push_back({static_cast<std::int32_t>(j), static_cast<std::int32_t>(k),
                     static_cast<std::int32_t>(l), static_cast<std::int32_t>(r)});
    return r;
  };

  // Seeds outside the grid or not of value `from` (already filled, other tissue) are skipped.
  for (std::int64_t s : seeds) {
    if (s < 0 || s >= n || g[s] != from) continue;
    const std::int64_t row = s / nx;
    takeRun(g + row * nx, s - row * nx, row % ny, row / ny);
  }
  while (!stack.empty()) {
    const Span sp = stack.back();
    stack.pop_back();
    const std::int64_t a = std::max<std::int64_t>(sp.l - ext, 0);
    const std::int64_t b = std::min<std::int64_t>(sp.r + ext, nx - 1);
    for (int s = 0; s < stepCount; ++s) {
      const std::int64_t jj = sp.j + steps[s].dj, kk = sp.k + steps[s].dk;
      if (jj < 0 || jj >= ny || kk < 0 || kk >= nz) continue;
      std::uint8_t* q = g + (jj + ny * kk) * nx;
      std::int64_t x = findFrom(q, a, b);
      while (x <= b) {
        x = takeRun(q, x, jj, kk) + 1;
        x = findFrom(q, x, b);
      }
    }
    if (filled >= nextReport) {
      nextReport = filled + kProgressEvery;
      if (expectedTotal > 0)
        progress.setFraction(static_cast<double>(filled) / static_cast<double>(expectedTotal));
      progress.throwIfCanceled();
    }
  }
  return filled;
}

}  // namespace viren::grid
