// The id buffer against a brute-force ray cast (every pixel centre against every triangle), on
// an isotropic grid and an oblique, anisotropic, mirrored one; the visibility criteria.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <vtkCellArray.h>
#include <vtkPoints.h>

#include "CoveragePhantoms.h"
#include "viren/core/Error.h"

using namespace viren;
using namespace viren::coverage;
using namespace viren::coverage::test;

namespace {

struct Hit {
  std::int32_t id = -1;
  double t = std::numeric_limits<double>::infinity();
  double edge = 1;  // smallest barycentric coordinate of the hit
};

// Nearest triangle along the ray eye + t dir (Moeller-Trumbore, both sides).
Hit castRay(const WallMesh& m, const Vec3& eye, const Vec3& dir) {
  Hit best;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Vec3& a = m.vertices[static_cast<std::size_t>(m.triangles[i][0])];
    const Vec3& b = m.vertices[static_cast<std::size_t>(m.triangles[i][1])];
    const Vec3& c = m.vertices[static_cast<std::size_t>(m.triangles[i][2])];
    const Vec3 e1 = sub(b, a), e2 = sub(c, a);
    const Vec3 p = cross(dir, e2);
    const double det = dot(e1, p);
    if (std::abs(det) < 1e-14) continue;
    const Vec3 s = sub(eye, a);
    const double u = dot(s, p) / det;
    if (u < 0 || u > 1) continue;
    const Vec3 q = cross(s, e1);
    const double v = dot(dir, q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = dot(e2, q) / det;
    if (t > 1e-9 && t < best.t)
      best = {static_cast<std::int32_t>(i), t, std::min({u, v, 1 - u - v})};
  }
  return best;
}

void compareWithRayCast(const Wall& w, const CameraPose& cam, int width, int height) {
  const WallMesh& m = *w.wall;
  const IdBuffer buf = w.renderer->render(cam, width, height, 1000);
  ASSERT_EQ(buf.ids.size(), static_cast<std::size_t>(width * height));
  const Vec3 f = scale(cam.forward, 1 / norm(cam.forward));
  Vec3 u = sub(cam.up, scale(f, dot(cam.up, f)));
  u = scale(u, 1 / norm(u));
  const Vec3 r = cross(f, u);
  const double tv = std::tan(cam.fieldOfViewDeg * M_PI / 360), th = tv * width / height;
  int agree = 0, edgeCases = 0, hits = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double sx = (2 * (x + 0.5) / width - 1) * th, sy = (1 - 2 * (y + 0.5) / height) * tv;
      Vec3 dir = add(f, add(scale(r, sx), scale(u, sy)));
      const double len = norm(dir);
      dir = scale(dir, 1 / len);
      const Hit hit = castRay(m, cam.positionMm, dir);
      const std::size_t i = static_cast<std::size_t>(y * width + x);
      if (hit.id >= 0) ++hits;
      if (buf.ids[i] == hit.id) {
        ++agree;
        if (hit.id >= 0) {
          EXPECT_NEAR(buf.depthMm[i], hit.t / len, 1e-3 * hit.t + 1e-4);
        }
      } else if (hit.edge < 1e-4) {
        ++edgeCases;  // the ray grazes an edge: either neighbour is right
      } else {
        ADD_FAILURE() << "pixel " << x << "," << y << ": id " << buf.ids[i] << ", ray cast "
                      << hit.id << " (edge " << hit.edge << ")";
      }
    }
  EXPECT_GT(hits, width * height / 2);
  EXPECT_LE(edgeCases, width * height / 100);
  EXPECT_GT(agree, width * height * 99 / 100);
}

CameraPose pose(const Vec3& eye, const Vec3& forward, const Vec3& up, double fov) {
  CameraPose c;
  c.positionMm = eye;
  c.forward = forward;
  c.up = up;
  c.fieldOfViewDeg = fov;
  return c;
}

}  // namespace

TEST(CoverageRenderer, MatchesABruteForceRayCast) {
  TubeSpec spec;
  spec.fold = true;
  spec.halfLength = 15;
  for (const Grid grid : {Grid::Isotropic, Grid::ObliqueMirrored}) {
    SCOPED_TRACE(measure::test::gridName(grid));
    const Wall w = tubeWall(spec, grid, 1.0);
    // Along the axis through the fold, obliquely at the wall, and a wide non-square view from
    // close to the wall (triangles cut by the near plane).
    compareWithRayCast(w, pose({0, 0, -10}, {0, 0, 1}, {0, 1, 0}, 90), 40, 40);
    compareWithRayCast(w, pose({1, -2, 5}, {0.6, 0.3, -0.5}, {0, 0, 1}, 60), 32, 40);
    compareWithRayCast(w, pose({0, 9.5, 8}, {0, 0.2, -1}, {1, 0, 0}, 120), 48, 24);
  }
}

// Two triangles, one behind the other: the nearer one wins where they overlap, whatever order
// or winding they come in; pixel centres decide coverage.
TEST(CoverageRenderer, NearestTriangleWinsAndCriteriaApply) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  auto tri = [&](Vec3 a, Vec3 b, Vec3 c) {
    const vtkIdType first = points->GetNumberOfPoints();
    points->InsertNextPoint(a.data());
    points->InsertNextPoint(b.data());
    points->InsertNextPoint(c.data());
    const vtkIdType ids[3] = {first, first + 1, first + 2};
    polys->InsertNextCell(3, ids);
  };
  tri({-50, -50, 40}, {50, -50, 40}, {0, 60, 40});  // far, large
  tri({-5, -5, 20}, {0, 5, 20}, {5, -5, 20});       // near, small, other winding
  tri({30, 0, 10}, {30, 0, 30}, {30, 10, 20});      // edge-on to the camera on the axis
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  auto wall = std::make_shared<WallMesh>(wallMeshFrom(mesh));
  ASSERT_EQ(wall->size(), 3U);
  EXPECT_NEAR(wall->areaMm2[1], 50, 1e-9);
  const VisibilityRenderer r(wall);
  const CameraPose cam = pose({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 90);
  const IdBuffer b = r.render(cam, 64, 64);
  EXPECT_EQ(b.ids[32 * 64 + 32], 1);
  EXPECT_NEAR(b.depthMm[32 * 64 + 32], 20, 1e-4);
  EXPECT_EQ(b.ids[5 * 64 + 32], 0);  // above the small one: the far one
  EXPECT_NEAR(b.depthMm[5 * 64 + 32], 40, 1e-4);
  ViewCriteria c;
  EXPECT_EQ(r.visibleTriangles(cam, 64, 64, c), (std::vector<std::int32_t>{0, 1}));
  c.maxDistanceMm = 30;  // the far one is beyond
  EXPECT_EQ(r.visibleTriangles(cam, 64, 64, c), (std::vector<std::int32_t>{1}));
  c.maxDistanceMm = 100;
  // From the side the small triangle faces the camera at more than 80 degrees.
  const CameraPose side = pose({-60, 0, 20}, {1, 0, 0}, {0, 1, 0}, 30);
  EXPECT_EQ(r.render(side, 32, 32).ids.size(), 1024U);
  c.maxAngleDeg = 80;
  const auto fromSide = r.visibleTriangles(side, 32, 32, c);
  EXPECT_TRUE(std::find(fromSide.begin(), fromSide.end(), 1) == fromSide.end());
  // Behind the camera: nothing.
  const IdBuffer back = r.render(pose({0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 90), 16, 16);
  for (const std::int32_t id : back.ids) EXPECT_EQ(id, -1);
  // Far plane: nothing beyond it.
  const IdBuffer nearOnly = r.render(cam, 64, 64, 30);
  EXPECT_EQ(nearOnly.ids[5 * 64 + 32], -1);
  EXPECT_THROW(r.render(cam, 0, 10), Error);
  CameraPose bad = cam;
  bad.fieldOfViewDeg = 0;
  EXPECT_THROW(r.render(bad, 10, 10), Error);
}

// Duplicated vertices (a mesh with split vertices, as STL has) are merged: the triangles share
// edges and the two triangles form one patch.
TEST(CoverageRenderer, WallMeshMergesCoincidentVertices) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  for (const Vec3& p :
       {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}})
    points->InsertNextPoint(p.data());
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType a[3] = {0, 1, 2}, b[3] = {3, 4, 5};
  polys->InsertNextCell(3, a);
  polys->InsertNextCell(3, b);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  const WallMesh w = wallMeshFrom(mesh);
  EXPECT_EQ(w.vertices.size(), 4U);
  EXPECT_NEAR(w.totalAreaMm2, 1, 1e-12);
  const auto patches = unseenPatches(w, std::vector<std::uint8_t>(2, 0));
  ASSERT_EQ(patches.size(), 1U);
  EXPECT_EQ(patches[0].triangles, (std::vector<std::int32_t>{0, 1}));
  auto empty = vtkSmartPointer<vtkPolyData>::New();
  EXPECT_THROW(wallMeshFrom(empty), Error);
}
