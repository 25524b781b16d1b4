#pragma once
/// \file Neighbourhood.h
/// The 3x3x3 neighbourhood of a voxel packed into 27 bits, and the exact topological tests on it
/// for (26, 6) connectivity (object 26-connected, background 6-connected).
///
/// Bit order: the voxel at offset (dx, dy, dz), each in {-1, 0, 1}, is bit
///     neighbourBit(dx, dy, dz) = (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1),
/// i.e. x fastest, then y, then z, exactly the order of the voxels in memory (index
/// i + nx * (j + ny * k)). The centre is bit 13. Bit set = object voxel. Bits 27..31 are zero.
///
/// Border directions (Ma and Sonka's U, D, N, S, E, W) are grid-index directions, not world:
///     U = +k (dz = +1), D = -k, N = -j (dy = -1), S = +j, E = +i (dx = +1), W = -i.
/// A point is a border point of direction d when its 6-neighbour in direction d is background.

#include <array>
#include <cstdint>

#include "viren/grid/Grid.h"

namespace viren::path {

using Dims3 = grid::Dims3;
/// 27-bit neighbourhood mask (see the file comment for the bit order).
using Mask27 = std::uint32_t;

constexpr int neighbourBit(int dx, int dy, int dz) {
  return (dx + 1) + 3 * (dy + 1) + 9 * (dz + 1);
}
constexpr int kCentreBit = 13;
constexpr Mask27 kCentreMask = Mask27{1} << kCentreBit;
constexpr Mask27 kAll27 = (Mask27{1} << 27) - 1;
/// Offset of a bit: dx = bit % 3 - 1, dy = bit / 3 % 3 - 1, dz = bit / 9 - 1.
constexpr std::array<int, 3> bitOffset(int bit) {
  return {bit % 3 - 1, bit / 3 % 3 - 1, bit / 9 - 1};
}

/// Bits whose offset has L1 norm |dx| + |dy| + |dz| in [minL1, maxL1].
constexpr Mask27 maskByL1(int minL1, int maxL1) {
  Mask27 m = 0;
  for (int b = 0; b < 27; ++b) {
    const auto o = bitOffset(b);
    const int l1 =
        (o[0] < 0 ? -o[0] : o[0]) + (o[1] < 0 ? -o[1] : o[1]) + (o[2] < 0 ? -o[2] : o[2]);
    if (l1 >= minL1 && l1 <= maxL1) m |= Mask27{1} << b;
  }
  return m;
}
/// The 6 face neighbours, the 18 face+edge neighbours and the 26 neighbours (centre excluded).
constexpr Mask27 kN6Mask = maskByL1(1, 1);
constexpr Mask27 kN18Mask = maskByL1(1, 2);
constexpr Mask27 kN26Mask = maskByL1(1, 3);

enum class BorderDirection : int { Up = 0, Down, North, South, East, West };
constexpr std::array<BorderDirection, 6> kBorderDirections{
    BorderDirection::Up,    BorderDirection::Down, BorderDirection::North,
    BorderDirection::South, BorderDirection::East, BorderDirection::West};
/// "U", "D", "N", "S", "E", "W".
const char* borderDirectionName(BorderDirection d);
/// Bit of the 6-neighbour in direction d.
int borderNeighbourBit(BorderDirection d);

/// True when the 6-neighbour in direction d is background.
inline bool isBorderPoint(Mask27 m, BorderDirection d) {
  return ((m >> borderNeighbourBit(d)) & 1u) == 0;
}
/// True when any 6-neighbour is background.
inline bool isBorderPoint(Mask27 m) { return (m & kN6Mask) != kN6Mask; }

/// Number of object voxels among the 26 neighbours (the centre does not count).
int objectNeighbourCount(Mask27 m);
/// End point (curve end, kept for geometry preservation): exactly one object 26-neighbour.
inline bool isEndPoint(Mask27 m) { return objectNeighbourCount(m) == 1; }

/// T26: number of 26-connected components of the object in the 26-neighbourhood, centre
/// excluded (Malandain and Bertrand's topological number for the object).
int topologicalNumber26(Mask27 m);
/// T6bar: number of 6-connected components of the background in the 18-neighbourhood, centre
/// excluded, that are 6-adjacent to the centre (topological number for the background).
int topologicalNumber6Bar(Mask27 m);
/// Exact simple-point test for (26, 6) connectivity: T26 = 1 and T6bar = 1. The centre bit is
/// ignored (the test is about removing the centre from the object).
bool isSimplePoint(Mask27 m);

/// Neighbourhood of voxel (i, j, k) on a byte grid (nonzero = object; outside the grid =
/// background). Bounds-checked; for inner loops use a padded grid and neighbourOffsets.
Mask27 packNeighbourhood(const std::uint8_t* grid, const Dims3& dims, std::int64_t i,
                         std::int64_t j, std::int64_t k);
/// Linear index offsets of the 27 bits on a grid of `dims` (x fastest).
std::array<std::int64_t, 27> neighbourOffsets(const Dims3& dims);
/// Neighbourhood of the voxel at `p`, whose 26 neighbours must all be addressable (a grid with
/// a background border one voxel wide). Nonzero = object.
inline Mask27 packNeighbourhood(const std::uint8_t* p,
                                const std::array<std::int64_t, 27>& offsets) {
  Mask27 m = 0;
  for (int b = 0; b < 27; ++b) m |= Mask27{p[offsets[b]] != 0} << b;
  return m;
}

}  // namespace viren::path
