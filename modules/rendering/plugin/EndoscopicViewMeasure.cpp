// The endoscopic view's wall picking and wall-to-wall ruler (EndoscopicView.h, WallMeasure.h),
// apart from its rendering and navigation.
#include <vtkCamera.h>
#include <vtkCellPicker.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderer.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>

#include <QObject>
#include <algorithm>

#include "EndoscopicView.h"
#include "NavigationPresenter.h"
#include "WallMeasure.h"
#include "viren/core/Measurement.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"

namespace viren {

namespace {
/// How far a wall pick looks along the ray (mm): farther than any lumen is wide.
constexpr double kMaxPickMm = 400;
}  // namespace

std::optional<Vec3> EndoscopicView::pickWall(const QPoint& pos) {
  // VTK's display coordinates: device pixels, y up.
  const double ratio = devicePixelRatioF();
  const double x = pos.x() * ratio, y = (height() - 1 - pos.y()) * ratio;
  const bool surfaceHalf =
      display_ == Display::Surface || (display_ == Display::SideBySide && pos.x() >= width() / 2);
  if (surfaceHalf) {
    if (!surfaceActor_) return std::nullopt;
    auto picker = vtkSmartPointer<vtkCellPicker>::New();
    picker->SetTolerance(0.0005);
    picker->PickFromListOn();
    picker->AddPickList(surfaceActor_);
    if (!picker->Pick(x, y, 0, surfaceRenderer_)) return std::nullopt;
    double p[3];
    picker->GetPickPosition(p);
    return Vec3{p[0], p[1], p[2]};
  }
  if (!volume_ || !volumeSource_) return std::nullopt;
  // The view ray through the pixel: from the camera to the pixel's point on the far plane.
  vtkRenderer* r = volumeRenderer_;
  double farPoint[4];
  r->SetDisplayPoint(x, y, 1.0);
  r->DisplayToWorld();
  r->GetWorldPoint(farPoint);
  if (farPoint[3] == 0) return std::nullopt;
  double eye[3];
  r->GetActiveCamera()->GetPosition(eye);
  const Vec3 origin{eye[0], eye[1], eye[2]};
  const Vec3 dir =
      sub(Vec3{farPoint[0] / farPoint[3], farPoint[1] / farPoint[3], farPoint[2] / farPoint[3]},
          origin);
  // The opacity the ray caster uses (the preset's transfer function), so the pick lands where
  // the rendered wall is.
  vtkPiecewiseFunction* opacity = volume_->prop()->GetProperty()->GetScalarOpacity();
  const Vec3 sp = volumeSource_->geometry().spacing;
  const double step = 0.25 * std::min({sp[0], sp[1], sp[2]});
  return firstOpaquePoint(
      *volumeSource_, [opacity](double v) { return opacity->GetValue(v); }, origin, dir, step,
      kMaxPickMm);
}

void EndoscopicView::measureClick(const QPoint& pos) {
  const std::optional<Vec3> p = pickWall(pos);
  if (!p) return;  // no wall under the mouse (the sky of an open end): nothing to measure
  if (!measureActors_->pending()) {
    measureActors_->setPending(p);
    return;
  }
  MeasurementData d;
  d.kind = MeasurementKind::Ruler;
  d.pointsMm = {*measureActors_->pending(), *p};
  measureActors_->setPending(std::nullopt);
  Study& study = nav_.study();
  int n = 1;
  for (const auto& m : study.itemsOf<MeasurementItem>())
    if (m->name().rfind("Wall ruler", 0) == 0) ++n;
  auto item = std::make_shared<MeasurementItem>(std::move(d));
  item->setName(QObject::tr("Wall ruler %1").arg(n).toStdString());
  if (const ItemId v = study.activeVolume()) item->setProvenance({{v}, "measure on the wall", {}});
  study.addItemUndoable(item, "Place " + item->name());
}

}  // namespace viren
