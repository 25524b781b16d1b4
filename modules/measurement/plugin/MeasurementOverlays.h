#pragma once
/// \file MeasurementOverlays.h
/// Draws the study's measurements in every slice view, whatever tool is active: each visible
/// measurement becomes world overlays of the SliceViewerModel (its lines, its handles with the
/// value label), which every view paints projected on its plane: full where the measurement
/// lies in the view's slab, nothing elsewhere. A ruler placed in the axial view thus shows its
/// end points (and the part of the segment within the slab) in a coronal view whose slice holds
/// them. Kept up to date from MeasurementPresenter::changed (edits, undo, selection) and
/// previewChanged (a placement or drag in progress).

#include <QObject>
#include <QStringList>

namespace viren {

class MeasurementPresenter;
class SliceViewerModel;

class MeasurementOverlays : public QObject {
  Q_OBJECT
 public:
  MeasurementOverlays(MeasurementPresenter& presenter, SliceViewerModel& viewer,
                      QObject* parent = nullptr);
  /// Replaces the overlays with the presenter's current drawing.
  void refresh();
  /// Overlay ids of the measurements begin with this ("measurement.").
  static QString idPrefix();

 private:
  MeasurementPresenter& presenter_;
  SliceViewerModel& viewer_;
  QStringList ids_;  ///< overlays set by the last refresh
};

}  // namespace viren
