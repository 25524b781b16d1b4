// The report's coverage row: the wall seen (and reviewed) of the path flown, from the CoverageItem
// of the path's surface; no row without one.
#include <gtest/gtest.h>

#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "ReportFixture.h"
#include "viren/core/DerivedItems.h"
#include "viren/report/Report.h"

using namespace viren;
using namespace viren::report;

namespace {

/// The value of the procedure row `label` ("" when there is none).
std::string procedureRow(const ReportContent& c, const std::string& label) {
  for (const auto& [l, v] : c.procedure)
    if (l == label) return v;
  return {};
}

/// Two triangles: a surface of two cells.
vtkSmartPointer<vtkPolyData> twoTriangles() {
  auto points = vtkSmartPointer<vtkPoints>::New();
  for (const Vec3& p : {Vec3{0, 0, 0}, Vec3{10, 0, 0}, Vec3{0, 10, 0}, Vec3{10, 10, 0}})
    points->InsertNextPoint(p.data());
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  const vtkIdType a[3] = {0, 1, 2}, b[3] = {1, 3, 2};
  polys->InsertNextCell(3, a);
  polys->InsertNextCell(3, b);
  auto mesh = vtkSmartPointer<vtkPolyData>::New();
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  return mesh;
}

}  // namespace

TEST(ReportCoverage, TheWallSeenOfThePathFlownIsAProcedureRow) {
  test::ReportStudy s({}, false);
  test::ensureGuiApp();
  EXPECT_EQ(procedureRow(buildContent(gatherInput(s.study), {}), "Wall seen"), "");
  // The path's surface and its coverage, as the coverage module keeps them.
  const ItemId surface = s.study.addItem(std::make_shared<SurfaceItem>(twoTriangles(), 100, 0));
  auto path = s.study.itemAs<PathItem>(s.path);
  PathData d = path->data();
  d.surfaceId = surface;
  path->setData(d);
  auto coverage = std::make_shared<CoverageItem>(surface, 2);
  s.study.addItem(coverage);
  // Not counted yet: no row.
  EXPECT_EQ(procedureRow(buildContent(gatherInput(s.study), {}), "Wall seen"), "");
  coverage->states() = {CoverageItem::kSeen, CoverageItem::kReviewed};
  coverage->setAreas(100, 85.04, 4.96);
  coverage->setFlown("live flight");
  EXPECT_EQ(procedureRow(buildContent(gatherInput(s.study), {}), "Wall seen"),
            "85.0 %, 5.0 % more reviewed (live flight)");
  EXPECT_NE(reportHtml(buildContent(gatherInput(s.study), {})).find("85.0 %"), std::string::npos);
  // A coverage of another triangle count (a surface prepared again) is not this surface's.
  auto other = std::make_shared<CoverageItem>(surface, 3);
  other->setAreas(100, 10, 0);
  s.study.addItem(other);
  EXPECT_EQ(procedureRow(buildContent(gatherInput(s.study), {}), "Wall seen"),
            "85.0 %, 5.0 % more reviewed (live flight)");
}
