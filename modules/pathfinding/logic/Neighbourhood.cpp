#include "viren/path/Neighbourhood.h"

#include <bit>
#include <cstdlib>

namespace viren::path {

namespace {

// Bit masks of the 3x3x3 neighbourhood (bit b = neighbour at bitOffset(b), centre excluded) and
// the adjacency of its bits, built once; with them the topology tests below are a few bit
// operations on a 27-bit word instead of loops over a 3x3x3 array.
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
        // 6-adjacency restricted to N18: the background part of the simple-point test (T6bar) is
        // defined on the 18-neighbourhood, where the 8 corner neighbours take no part.
        if (d0 + d1 + d2 == 1 && ((n18 >> a) & 1u) && ((n18 >> b) & 1u)) adj6[a] |= Mask27{1} << b;
      }
    }
  }
};

// Built on first use; a function-local static is thread-safe to initialise, which matters because
// the thinning matches templates on several threads.
const Tables& tables() {
  static const Tables t;
  return t;
}

/// The bits of `allowed` connected to `seed` through `adj` (fixed-size BFS on a bitmask).
// countr_zero picks the lowest pending bit; `frontier &= frontier - 1` drops it. At most 26
// iterations, no allocation.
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

// One letter per direction, for the reference thinning's traces: Up/Down along +z/-z, North and
// South along -y/+y, East and West along +x/-x (see borderNeighbourBit).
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

// Number of 26-connected components of the object in N26 (`rest & (~rest + 1)` is its lowest set
// bit, the seed of the next component).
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

// Number of 6-connected background components in N18 that touch a face neighbour (components
// not touching one do not count, as in the definition of T6bar).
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

// The characterisation of simple points in 3D (26-connected object, 6-connected background):
// T26 = 1 and T6bar = 1. Both are tested directly, without counting every component, so the
// test returns at the first sign of a second component.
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

// The bounds-checked variant, for callers without a padded grid; outside the grid is background.
// The thinning uses the offset variant on its padded box instead.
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

// Linear-index offsets of the 27 bits in a grid of these dimensions (x fastest).
std::array<std::int64_t, 27> neighbourOffsets(const Dims3& dims) {
  std::array<std::int64_t, 27> off{};
  for (int b = 0; b < 27; ++b) {
    const auto o = bitOffset(b);
    off[b] = o[0] + dims[0] * (o[1] + dims[1] * o[2]);
  }
  return off;
}

}  // namespace viren::path
