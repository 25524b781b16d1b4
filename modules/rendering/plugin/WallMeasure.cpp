#include "WallMeasure.h"

#include <QKeyEvent>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <array>
#include <cmath>

#include "viren/core/Measurement.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

std::optional<Vec3> firstOpaquePoint(const Volume& volume,
                                     const std::function<double(double)>& opacity,
                                     const Vec3& origin, const Vec3& dir, double stepMm,
                                     double maxMm) {
  const double len = norm(dir);
  if (!(len > 0) || !(stepMm > 0)) return std::nullopt;
  const Vec3 u = scale(dir, 1 / len);
  const ImageGeometry& g = volume.geometry();
  const double nan = std::nan("");
  auto valueAt = [&](double t) {
    return volume.sampleLinear(g.worldToIndex(add(origin, scale(u, t))), nan);
  };
  auto opaque = [&](double v) { return std::isfinite(v) && opacity(v) >= 0.5; };
  if (opaque(valueAt(0))) return std::nullopt;  // the camera is in the wall
  double before = 0;
  for (double t = stepMm; t <= maxMm; t += stepMm) {
    const double v = valueAt(t);
    if (!std::isfinite(v)) return std::nullopt;  // left the grid
    if (opaque(v)) {
      double lo = before, hi = t;  // transparent at lo, opaque at hi
      while (hi - lo > 1e-3) {
        const double mid = 0.5 * (lo + hi);
        (opaque(valueAt(mid)) ? hi : lo) = mid;
      }
      return add(origin, scale(u, hi));
    }
    before = t;
  }
  return std::nullopt;
}

MeasurementActors::MeasurementActors(Study& study, std::vector<vtkRenderer*> renderers,
                                     QObject* parent)
    : QObject(parent), study_(study), data_(vtkSmartPointer<vtkPolyData>::New()) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data_);
  mapper->SetScalarModeToUseCellData();
  for (vtkRenderer* r : renderers) {
    auto a = vtkSmartPointer<vtkActor>::New();
    a->SetMapper(mapper);
    // Unlit, thick, points as spheres: a measurement reads against the shaded wall.
    a->GetProperty()->SetLighting(false);
    a->GetProperty()->SetLineWidth(3);
    a->GetProperty()->SetPointSize(9);
    a->GetProperty()->SetRenderPointsAsSpheres(true);
    a->GetProperty()->SetRenderLinesAsTubes(true);
    a->PickableOff();  // wall picks go through the ruler to the wall
    r->AddActor(a);
    actors_.push_back(a);
  }
  auto onItem = [this](ItemId) { rebuild(); };
  connect(&study_, &Study::itemAdded, this, onItem);
  connect(&study_, &Study::itemRemoved, this, onItem);
  connect(&study_, &Study::itemChanged, this, onItem);
  connect(&study_, &Study::cleared, this, [this] {
    pending_.reset();
    rebuild();
  });
  rebuild();
}

MeasurementActors::~MeasurementActors() = default;

vtkPolyData* MeasurementActors::data() const { return data_; }

void MeasurementActors::setPending(const std::optional<Vec3>& p) {
  pending_ = p;
  rebuild();
}

bool MeasurementActors::eventFilter(QObject* watched, QEvent* event) {
  const bool override = event->type() == QEvent::ShortcutOverride;
  if ((override || event->type() == QEvent::KeyPress) && pending_ &&
      static_cast<QKeyEvent*>(event)->key() == Qt::Key_Escape) {
    if (override) {
      event->accept();  // the key press comes here, not to the shortcut
    } else {
      setPending(std::nullopt);
    }
    return true;
  }
  return QObject::eventFilter(watched, event);
}

void MeasurementActors::rebuild() {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  auto vertColors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  auto lineColors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  vertColors->SetNumberOfComponents(3);
  lineColors->SetNumberOfComponents(3);
  auto addPoints = [&](const std::vector<Vec3>& pts, bool closed,
                       const std::array<std::uint8_t, 3>& c) {
    const vtkIdType first = points->GetNumberOfPoints();
    for (const Vec3& p : pts) {
      const vtkIdType id = points->InsertNextPoint(p[0], p[1], p[2]);
      verts->InsertNextCell(1, &id);
      vertColors->InsertNextTypedTuple(c.data());
    }
    if (pts.size() < 2) return;
    lines->InsertNextCell(static_cast<vtkIdType>(pts.size() + (closed ? 1 : 0)));
    for (std::size_t i = 0; i < pts.size(); ++i) lines->InsertCellPoint(first + vtkIdType(i));
    if (closed) lines->InsertCellPoint(first);
    lineColors->InsertNextTypedTuple(c.data());
  };
  for (const auto& m : study_.itemsOf<MeasurementItem>()) {
    const MeasurementData& d = m->data();
    if (!d.visible || d.pointsMm.empty()) continue;
    if (d.kind == MeasurementKind::Ellipse) {
      const EllipseGeometry e = ellipseGeometry(d.pointsMm);
      if (e.valid) addPoints(ellipsePolygon(e, 64), true, d.color);
      continue;
    }
    addPoints(d.pointsMm, d.kind == MeasurementKind::ClosedContour, d.color);
  }
  if (pending_) addPoints({*pending_}, false, {255, 255, 255});
  data_->Initialize();
  data_->SetPoints(points);
  data_->SetVerts(verts);
  data_->SetLines(lines);
  // Cell data in cell order: VTK numbers vertices before lines.
  auto colors = vtkSmartPointer<vtkUnsignedCharArray>::New();
  colors->SetNumberOfComponents(3);
  colors->SetName("colors");
  for (vtkIdType i = 0; i < vertColors->GetNumberOfTuples(); ++i)
    colors->InsertNextTypedTuple(vertColors->GetPointer(3 * i));
  for (vtkIdType i = 0; i < lineColors->GetNumberOfTuples(); ++i)
    colors->InsertNextTypedTuple(lineColors->GetPointer(3 * i));
  data_->GetCellData()->SetScalars(colors);
  data_->Modified();
  for (auto& a : actors_) a->SetVisibility(points->GetNumberOfPoints() > 0);
  emit changed();
}

}  // namespace viren
