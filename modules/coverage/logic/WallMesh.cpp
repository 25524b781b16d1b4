/// \file WallMesh.cpp
/// The wall's triangles from a surface mesh (coincident vertices merged so that triangles share
/// edges), the seen map's area sums, and the mesh with its per-triangle "seen" array.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>

#include "viren/core/Error.h"
#include "viren/coverage/Coverage.h"

namespace viren::coverage {

namespace {

struct PositionHash {
  std::size_t operator()(const Vec3& p) const {
    std::size_t h = 1469598103934665603ULL;
    for (double c : p) {
      const double v = c == 0 ? 0.0 : c;  // -0 and +0 are one position
      std::uint64_t bits = 0;
      static_assert(sizeof bits == sizeof v);
      std::memcpy(&bits, &v, sizeof bits);
      h = (h ^ bits) * 1099511628211ULL;
    }
    return h;
  }
};

struct PositionEqual {
  bool operator()(const Vec3& a, const Vec3& b) const {
    return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
  }
};

// Calls f(a, b, c) with the mesh's point ids for every triangle of `mesh`'s polygons (fans) and
// strips, in cell order.
template <class F>
void forEachTriangle(vtkPolyData* mesh, F&& f) {
  if (vtkCellArray* polys = mesh->GetPolys()) {
    polys->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* pts = nullptr;
    while (polys->GetNextCell(n, pts))
      for (vtkIdType t = 1; t + 1 < n; ++t) f(pts[0], pts[t], pts[t + 1]);
  }
  if (vtkCellArray* strips = mesh->GetStrips()) {
    strips->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* pts = nullptr;
    while (strips->GetNextCell(n, pts))
      for (vtkIdType t = 0; t + 2 < n; ++t) {
        if (t % 2 == 0)
          f(pts[t], pts[t + 1], pts[t + 2]);
        else
          f(pts[t + 1], pts[t], pts[t + 2]);
      }
  }
}

}  // namespace

WallMesh wallMeshFrom(vtkPolyData* mesh) {
  if (mesh == nullptr || mesh->GetPoints() == nullptr) throw Error("the wall mesh is empty");
  WallMesh wall;
  const vtkIdType pointCount = mesh->GetNumberOfPoints();
  // One vertex per distinct position: a mesh written with split vertices (per-face normals,
  // STL) still has its triangles share edges, which the patches' adjacency needs.
  std::vector<std::int32_t> unique(static_cast<std::size_t>(pointCount));
  std::unordered_map<Vec3, std::int32_t, PositionHash, PositionEqual> index;
  index.reserve(static_cast<std::size_t>(pointCount));
  for (vtkIdType i = 0; i < pointCount; ++i) {
    double p[3];
    mesh->GetPoint(i, p);
    const Vec3 v{p[0], p[1], p[2]};
    const auto [it, inserted] = index.emplace(v, static_cast<std::int32_t>(wall.vertices.size()));
    if (inserted) wall.vertices.push_back(v);
    unique[static_cast<std::size_t>(i)] = it->second;
  }
  forEachTriangle(mesh, [&](vtkIdType a, vtkIdType b, vtkIdType c) {
    wall.triangles.push_back({unique[static_cast<std::size_t>(a)],
                              unique[static_cast<std::size_t>(b)],
                              unique[static_cast<std::size_t>(c)]});
  });
  if (wall.triangles.empty()) throw Error("the wall mesh has no triangles");
  const std::size_t n = wall.triangles.size();
  wall.areaMm2.resize(n);
  wall.normals.resize(n);
  wall.centroids.resize(n);
  for (std::size_t t = 0; t < n; ++t) {
    const Vec3& a = wall.vertices[static_cast<std::size_t>(wall.triangles[t][0])];
    const Vec3& b = wall.vertices[static_cast<std::size_t>(wall.triangles[t][1])];
    const Vec3& c = wall.vertices[static_cast<std::size_t>(wall.triangles[t][2])];
    const Vec3 cr = cross(sub(b, a), sub(c, a));
    const double len = norm(cr);
    wall.areaMm2[t] = len / 2;
    wall.normals[t] = len > 0 ? scale(cr, 1 / len) : Vec3{0, 0, 0};
    wall.centroids[t] = scale(add(add(a, b), c), 1.0 / 3);
    wall.totalAreaMm2 += wall.areaMm2[t];
  }
  return wall;
}

double markSeen(const WallMesh& wall, const std::vector<std::int32_t>& ids,
                std::vector<std::uint8_t>& seen) {
  if (seen.size() != wall.size()) seen.resize(wall.size(), 0);
  double added = 0;
  for (const std::int32_t id : ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= wall.size()) continue;
    std::uint8_t& s = seen[static_cast<std::size_t>(id)];
    if (s == 0) {
      s = 1;
      added += wall.areaMm2[static_cast<std::size_t>(id)];
    }
  }
  return added;
}

double seenAreaMm2(const WallMesh& wall, const std::vector<std::uint8_t>& seen) {
  double area = 0;
  const std::size_t n = std::min(wall.size(), seen.size());
  for (std::size_t t = 0; t < n; ++t)
    if (seen[t] != 0) area += wall.areaMm2[t];
  return area;
}

vtkSmartPointer<vtkPolyData> meshWithSeen(vtkPolyData* mesh,
                                          const std::vector<std::uint8_t>& seen) {
  if (mesh == nullptr) throw Error("no mesh to write the seen map on");
  // The polygon and strip cells' triangles in the order wallMeshFrom takes them; a cell is seen
  // when any of its triangles is (one triangle per cell for the surface module's meshes).
  const vtkIdType verts = mesh->GetNumberOfVerts(), lines = mesh->GetNumberOfLines();
  vtkNew<vtkUnsignedCharArray> array;
  array->SetName("seen");
  array->SetNumberOfComponents(1);
  array->SetNumberOfTuples(mesh->GetNumberOfCells());
  array->FillValue(0);
  std::size_t triangle = 0;
  vtkIdType cell = verts + lines;
  auto walk = [&](vtkCellArray* cells) {
    if (cells == nullptr) return;
    cells->InitTraversal();
    vtkIdType n = 0;
    const vtkIdType* pts = nullptr;
    while (cells->GetNextCell(n, pts)) {
      const vtkIdType count = std::max<vtkIdType>(0, n - 2);
      unsigned char any = 0;
      for (vtkIdType t = 0; t < count; ++t, ++triangle)
        if (triangle < seen.size() && seen[triangle] != 0) any = 1;
      array->SetValue(cell++, any);
    }
  };
  walk(mesh->GetPolys());
  walk(mesh->GetStrips());
  if (triangle != seen.size())
    throw Error("the seen map has " + std::to_string(seen.size()) + " triangles, the mesh " +
                std::to_string(triangle));
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(mesh);
  copy->GetCellData()->RemoveArray("seen");
  copy->GetCellData()->AddArray(array);
  return copy;
}

}  // namespace viren::coverage
