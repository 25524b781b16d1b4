#include "viren/path/ThinningTemplates.h"

namespace viren::path {

namespace {

/// The 9 points of the plane on side (axis, sign).
Mask27 planeMask(int axis, int sign) {
  Mask27 m = 0;
  for (int b = 0; b < 27; ++b)
    if (bitOffset(b)[axis] == sign) m |= Mask27{1} << b;
  return m;
}

Mask27 bit(int b) { return Mask27{1} << b; }

std::vector<ThinningTemplate> makeTemplates() {
  std::vector<ThinningTemplate> out;
  const int signs[2] = {1, -1};
  // A: one open face.
  for (int axis = 0; axis < 3; ++axis)
    for (int s : signs) {
      ThinningTemplate t;
      t.cls = TemplateClass::A;
      t.background = planeMask(axis, s);
      t.object = kCentreMask | bit(faceBit(axis, -s));
      t.open[0] = {axis, s};
      out.push_back(t);
    }
  // B: two orthogonal open faces (3 axis pairs x 4 sign pairs).
  for (int a1 = 0; a1 < 3; ++a1)
    for (int a2 = a1 + 1; a2 < 3; ++a2)
      for (int s1 : signs)
        for (int s2 : signs) {
          ThinningTemplate t;
          t.cls = TemplateClass::B;
          t.background = planeMask(a1, s1) | planeMask(a2, s2);
          t.object = kCentreMask | bit(faceBit(a1, -s1)) | bit(faceBit(a2, -s2));
          t.open[0] = {a1, s1};
          t.open[1] = {a2, s2};
          out.push_back(t);
        }
  // C: three open faces, one per octant.
  for (int sx : signs)
    for (int sy : signs)
      for (int sz : signs) {
        ThinningTemplate t;
        t.cls = TemplateClass::C;
        t.background = planeMask(0, sx) | planeMask(1, sy) | planeMask(2, sz);
        t.object = kCentreMask | bit(faceBit(0, -sx)) | bit(faceBit(1, -sy)) | bit(faceBit(2, -sz));
        t.open = {{{0, sx}, {1, sy}, {2, sz}}};
        out.push_back(t);
      }
  // D: two open faces and their edge, planes free (needs the simple-point test).
  for (int a1 = 0; a1 < 3; ++a1)
    for (int a2 = a1 + 1; a2 < 3; ++a2)
      for (int s1 : signs)
        for (int s2 : signs) {
          std::array<int, 3> edge{0, 0, 0};
          edge[a1] = s1;
          edge[a2] = s2;
          ThinningTemplate t;
          t.cls = TemplateClass::D;
          t.background = bit(faceBit(a1, s1)) | bit(faceBit(a2, s2)) |
                         bit(neighbourBit(edge[0], edge[1], edge[2]));
          t.object = kCentreMask;
          t.anyOf = bit(faceBit(a1, -s1)) | bit(faceBit(a2, -s2)) |
                    bit(neighbourBit(-edge[0], -edge[1], -edge[2]));
          t.open[0] = {a1, s1};
          t.open[1] = {a2, s2};
          out.push_back(t);
        }
  return out;
}

}  // namespace

const std::vector<ThinningTemplate>& thinningTemplates() {
  static const std::vector<ThinningTemplate> templates = makeTemplates();
  return templates;
}

}  // namespace viren::path
