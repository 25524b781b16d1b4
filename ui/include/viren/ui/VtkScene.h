#pragma once
/// \file VtkScene.h
/// Small builders the modules' VTK 3D views share (Centerline 3D view, overview): their window
/// and renderer, an actor for
/// poly data or a source, its colour from a QColor, a polyline through world points, and the
/// median lumen radius that sizes path tubes and markers. Header-only: the views link VTK,
/// viren_ui does not.

#include <QColor>
#include <algorithm>
#include <vector>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include "viren/core/ImageGeometry.h"

namespace viren::vtkscene {

/// The scene of a 3D overview view (Centerline 3D view, overview): a render window for `view`
/// (its surface format set too, for hosts that do not set the default), one renderer with the
/// dark gradient background, trackball camera interaction. Returns the renderer; `window` gets
/// the window.
inline vtkSmartPointer<vtkRenderer> setUpTrackballScene(
    QVTKOpenGLNativeWidget* view, vtkSmartPointer<vtkGenericOpenGLRenderWindow>& window) {
  view->setFormat(QVTKOpenGLNativeWidget::defaultFormat());
  window = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  view->setRenderWindow(window);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(0.05, 0.05, 0.07);
  renderer->SetBackground2(0.18, 0.19, 0.24);
  renderer->GradientBackgroundOn();
  window->AddRenderer(renderer);
  if (vtkRenderWindowInteractor* i = window->GetInteractor())
    i->SetInteractorStyle(vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New());
  return renderer;
}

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
