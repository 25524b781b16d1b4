#pragma once
/// \file VtkScene.h
/// Small builders the modules' VTK 3D views share (Centerline 3D view, overview): an actor for
/// poly data or a source, its colour from a QColor, a polyline through world points, and the
/// median lumen radius that sizes path tubes and markers. Header-only: the views link VTK,
/// viren_ui does not.

#include <QColor>
#include <algorithm>
#include <vector>

#include <vtkActor.h>
#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkSmartPointer.h>

#include "viren/core/ImageGeometry.h"

namespace viren::vtkscene {

inline void setColor(vtkActor* a, const QColor& c) {
  a->GetProperty()->SetColor(c.redF(), c.greenF(), c.blueF());
}

/// An actor drawing `data` in one colour (scalars off).
inline vtkSmartPointer<vtkActor> actorFor(vtkPolyData* data) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

/// The same for a source's output port (it updates when the source changes).
inline vtkSmartPointer<vtkActor> actorForSource(vtkAlgorithm* source) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(source->GetOutputPort());
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

/// A polyline through `pts`, consecutive duplicates dropped (the tube filter needs that).
inline vtkSmartPointer<vtkPolyData> polyline(const std::vector<Vec3>& pts) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  for (const Vec3& p : pts) {
    const vtkIdType n = points->GetNumberOfPoints();
    if (n > 0) {
      double q[3];
      points->GetPoint(n - 1, q);
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) continue;
    }
    points->InsertNextPoint(p.data());
  }
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  lines->InsertNextCell(points->GetNumberOfPoints());
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) lines->InsertCellPoint(i);
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetLines(lines);
  return pd;
}

/// Median of the radii (mm), at least 0.5; 2 mm when there are none.
inline double medianRadius(std::vector<double> r) {
  if (r.empty()) return 2.0;
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return std::max(0.5, r[r.size() / 2]);
}

}  // namespace viren::vtkscene
