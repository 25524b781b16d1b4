#pragma once
/// \file CrossSectionPane.h
/// The Cross-section pane: the active volume resampled in the plane normal to the path at the
/// position inspected (the camera's, or a point clicked on the lumen profile), through the slice
/// views' window/level, with the lumen's outline (the 0.5 level of the interpolated lumen, as
/// measured), the two Feret calipers (minimum green, maximum orange) and the inscribed circle
/// drawn over it, and the measures beside it. The image's up is the path frame's v axis, its
/// right the u axis (the frame the endoscope flies on: it does not twist along the path).

#include <QImage>
#include <QWidget>

class QLabel;

namespace viren {

class AnalysisPresenter;
class SliceViewerModel;

/// The image and its overlays (a plain widget: QPainter, no VTK).
class SectionImageView : public QWidget {
 public:
  SectionImageView(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent = nullptr);
  QSize sizeHint() const override { return {320, 320}; }
  /// Resamples the plane (the position, the volume or the window/level changed).
  void refresh();
  const QImage& image() const { return image_; }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  AnalysisPresenter& p_;
  SliceViewerModel& viewer_;
  QImage image_;
  double halfWidthMm_ = 0;
};

class CrossSectionPane : public QWidget {
  Q_OBJECT
  // The measures shown, for tests.
  Q_PROPERTY(double areaMm2 READ areaMm2)
  Q_PROPERTY(double equivalentDiameterMm READ equivalentDiameterMm)
  Q_PROPERTY(double position READ position)
  Q_PROPERTY(QImage image READ image)
 public:
  CrossSectionPane(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent = nullptr);
  double areaMm2() const;
  double equivalentDiameterMm() const;
  double position() const;
  QImage image() const { return view_->image(); }

 private:
  void showSection();
  AnalysisPresenter& p_;
  QLabel* hint_ = nullptr;
  SectionImageView* view_ = nullptr;
  QLabel* numbers_ = nullptr;
};

}  // namespace viren
