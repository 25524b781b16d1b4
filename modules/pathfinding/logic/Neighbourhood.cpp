#include "viren/path/Neighbourhood.h"

#include <bit>
#include <cstdlib>

namespace viren::path {

namespace {

struct Tables {
  Mask27 n6 = 0, n18 = 0, n26 = 0;
  /// adj26[b]: the bits 26-adjacent to bit b (centre excluded).
  std::array<Mask27, 27> adj26{};
  /// adj6[b]: the bits 6-adjacent to bit b inside the 18-neighbourhood (centre excluded).
  std::array<Mask27, 27> adj6{};

  Tables() {
    for (int b = 0; b < 27; ++b) {
      if (b == kCentreBit) continue;
      const auto o = bitOffset(b);
      const int l1 = std::abs(o[0]) + std::abs(o[1]) + std::abs(o[2]);
      if (l1 == 1) n6 |= Mask27{1} << b;
      if (l1 <= 2) n18 |= Mask27{1} << b;
      n26 |= Mask27{1} << b;
    }
    for (int a = 0; a < 27; ++a) {
      if (a == kCentreBit) continue;
      const auto oa = bitOffset(a);
      for (int b = 0; b < 27; ++b) {
        if (b == kCentreBit || b == a) continue;
        const auto ob = bitOffset(b);
        const int d0 = std::abs(oa[0] - ob[0]), d1 = std::abs(oa[1] - ob[1]),
                  d2 = std::abs(oa[2] - ob[2]);
        if (d0 <= 1 && d1 <= 1 && d2 <= 1) adj26[a] |= Mask27{1} << b;
        if (d0 + d1 + d2 == 1 && ((n18 >> a) & 1u) && ((n18 >> b) & 1u)) adj6[a] |= Mask27{1} << b;
      }
    }
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

/// The bits of `allowed` connected to `seed` through `adj` (fixed-size BFS on a bitmask).
inline Mask27 flood(Mask27 seed, Mask27 allowed, const std::array<Mask27, 27>& adj) {
  Mask27 visited = seed, frontier = seed;
  while (frontier) {
    const int b = std::countr_zero(frontier);
    frontier &= frontier - 1;
    const Mask27 next = adj[b] & allowed & ~visited;
    visited |= next;
    frontier |= next;
  }
  return visited;
}

}  // namespace

const char* borderDirectionName(BorderDirection d) {
  static const char* names[] = {"U", "D", "N", "S", "E", "W"};
  return names[static_cast<int>(d)];
}

int borderNeighbourBit(BorderDirection d) {
  switch (d) {
    case BorderDirection::Up:
      return neighbourBit(0, 0, 1);
    case BorderDirection::Down:
      return neighbourBit(0, 0, -1);
    case BorderDirection::North:
      return neighbourBit(0, -1, 0);
    case BorderDirection::South:
      return neighbourBit(0, 1, 0);
    case BorderDirection::East:
      return neighbourBit(1, 0, 0);
    case BorderDirection::West:
      break;
  }
  return neighbourBit(-1, 0, 0);
}

int objectNeighbourCount(Mask27 m) { return std::popcount(m & tables().n26); }

int topologicalNumber26(Mask27 m) {
  const Tables& t = tables();
  Mask27 rest = m & t.n26;
  int count = 0;
  while (rest) {
    rest &= ~flood(rest & (~rest + 1), rest, t.adj26);
    ++count;
  }
  return count;
}

int topologicalNumber6Bar(Mask27 m) {
  const Tables& t = tables();
  const Mask27 background = ~m & t.n18;
  Mask27 seeds = background & t.n6;
  int count = 0;
  while (seeds) {
    seeds &= ~flood(seeds & (~seeds + 1), background, t.adj6);
    ++count;
  }
  return count;
}

bool isSimplePoint(Mask27 m) {
  const Tables& t = tables();
  // T26 = 1: the object neighbours form one 26-component (and there is at least one).
  const Mask27 object = m & t.n26;
  if (!object) return false;
  if (flood(object & (~object + 1), object, t.adj26) != object) return false;
  // T6bar = 1: exactly one background 6-component in N18 touches a face neighbour.
  const Mask27 background = ~m & t.n18;
  const Mask27 faces = background & t.n6;
  if (!faces) return false;
  const Mask27 first = flood(faces & (~faces + 1), background, t.adj6);
  return (faces & ~first) == 0;
}

Mask27 packNeighbourhood(const std::uint8_t* grid, const Dims3& dims, std::int64_t i,
                         std::int64_t j, std::int64_t k) {
  Mask27 m = 0;
  for (int b = 0; b < 27; ++b) {
    const auto o = bitOffset(b);
    const std::int64_t x = i + o[0], y = j + o[1], z = k + o[2];
    if (x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2]) continue;
    if (grid[x + dims[0] * (y + dims[1] * z)]) m |= Mask27{1} << b;
  }
  return m;
}

std::array<std::int64_t, 27> neighbourOffsets(const Dims3& dims) {
  std::array<std::int64_t, 27> off{};
  for (int b = 0; b < 27; ++b) {
    const auto o = bitOffset(b);
    off[b] = o[0] + dims[0] * (o[1] + dims[1] * o[2]);
  }
  return off;
}

}  // namespace viren::path
