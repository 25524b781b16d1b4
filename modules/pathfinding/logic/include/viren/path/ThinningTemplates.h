#pragma once
/// \file ThinningTemplates.h
/// Deletion templates of Ma and Sonka's fully parallel 3D thinning (CVIU 1996), as masks over
/// the 27 points of the 3x3x3 neighbourhood (bit order of Neighbourhood.h).
///
/// A template has an object mask (points that must be object, the centre included) and a
/// background mask (points that must be background); every other point is "don't care". A
/// neighbourhood m matches when (m & (object | background)) == object: one AND and one compare.
///
/// Our reading of the four classes (the paper's figures, checked against the Wang-Basu note; the
/// public codes we read disagree with each other on details, see docs/ARCHITECTURE.md):
///   A (6)  face type:   the 3x3 plane on one side d is background, the opposite face neighbour
///                       (-d) is object.
///   B (12) edge type:   the planes on two orthogonal sides d1, d2 are background (15 points),
///                       the face neighbours -d1 and -d2 are object.
///   C (8)  corner type: the planes on three orthogonal sides are background (19 points), the
///                       three opposite face neighbours are object.
///   D (12) oblique surfaces and diagonal ribbons: the face neighbours d1, d2 and the edge
///                       neighbour d1 + d2 are background, at least one of -d1, -d2 and the edge
///                       neighbour -(d1 + d2) is object, the planes need not be background; a
///                       match is deletable only when the point is simple (exact test).
/// A, B and C matches are simple points by construction (tested exhaustively in
/// test_parallel_thinning.cpp); D needs the simple-point test.
///
/// Extended-neighbourhood check: each template has "open" directions (the d of A, d1 d2 of B and
/// D, three of C). Where the object is exactly two voxels thick along an open direction d (the
/// point at -d is object, the point at -2d is background), the two layers would both be deleted
/// in the same parallel pass, so only the layer on the side that the current orientation prefers
/// may go. For a D match whose only object support is the edge neighbour -(d1 + d2) (a ribbon
/// one voxel thick in faces, two along the diagonal) the same check runs along the diagonal and
/// the side is chosen by the sign on d1's axis. Ma-Sonka use one fixed orientation; the VirEn
/// variant permutes it at each iteration.

#include <array>
#include <cstdint>
#include <vector>

#include "viren/path/Neighbourhood.h"

namespace viren::path {

enum class TemplateClass : int { A = 0, B = 1, C = 2, D = 3 };

struct ThinningTemplate {
  TemplateClass cls = TemplateClass::A;
  Mask27 object = 0;      ///< must be object (centre included)
  Mask27 background = 0;  ///< must be background
  Mask27 anyOf = 0;       ///< at least one of these must be object (0: no such condition)
  /// Open directions as (axis, sign): axis 0 = i, 1 = j, 2 = k; sign +1 or -1. Unused: axis -1.
  std::array<std::array<int, 2>, 3> open{{{-1, 0}, {-1, 0}, {-1, 0}}};
  bool needsSimpleTest() const { return cls == TemplateClass::D; }
  bool matches(Mask27 m) const {
    return (m & (object | background)) == object && (anyOf == 0 || (m & anyOf) != 0);
  }
};

/// All 38 templates, class by class (A: 6, B: 12, C: 8, D: 12).
const std::vector<ThinningTemplate>& thinningTemplates();

/// Bit of the face neighbour in direction (axis, sign).
constexpr int faceBit(int axis, int sign) {
  return axis == 0   ? neighbourBit(sign, 0, 0)
         : axis == 1 ? neighbourBit(0, sign, 0)
                     : neighbourBit(0, 0, sign);
}

}  // namespace viren::path
