#include "MeasurementUi.h"

#include <QObject>

#include "MeasurementOverlays.h"
#include "MeasurementPane.h"
#include "MeasurementPresenter.h"
#include "MeasurementTools.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

MeasurementUi::MeasurementUi(UiContext& ui)
    : presenter_(std::make_unique<MeasurementPresenter>(ui.study)),
      overlays_(std::make_unique<MeasurementOverlays>(*presenter_, ui.viewer)) {
  // A placement belongs to the tool it was started with: another tool (or navigation) ends it
  // unplaced, as Esc does.
  MeasurementPresenter* p = presenter_.get();
  QObject::connect(&ui.viewer, &SliceViewerModel::activeToolChanged, p, [p] {
    p->cancelPlacement();
    p->cancelDrag();
  });
}

MeasurementUi::~MeasurementUi() = default;

std::unique_ptr<MeasurementUi> registerMeasurementUi(UiContext& ui, const std::string& name) {
  auto owner = std::make_unique<MeasurementUi>(ui);
  MeasurementPresenter* p = &owner->presenter();
  for (MeasurementKind k :
       {MeasurementKind::Point, MeasurementKind::Ruler, MeasurementKind::Angle,
        MeasurementKind::Curve, MeasurementKind::ClosedContour, MeasurementKind::Ellipse})
    ui.tools.add(name, std::make_unique<MeasurementTool>(*p, k));
  ui.panes.add(name, std::make_unique<PaneFactory>(PaneFactory{
                         "viren.measurement.measurements", QObject::tr("Measurements"),
                         Qt::RightDockWidgetArea, [p](UiContext& c, QWidget* parent) -> QWidget* {
                           return new MeasurementPane(c, *p, parent);
                         }}));
  return owner;
}

}  // namespace viren
