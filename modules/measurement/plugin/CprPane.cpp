#include "CprPane.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "AnalysisPresenter.h"
#include "WindowedImage.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/JobProgressBar.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

CprImageView::CprImageView(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent)
    : QWidget(parent), p_(p), viewer_(viewer) {
  setObjectName("CprView");
  setMinimumSize(120, 200);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setCursor(Qt::CrossCursor);
  setToolTip(tr("Click to move the camera to that point of the path"));
}

void CprImageView::refresh() {
  const auto img = p_.cpr();
  image_ =
      img ? windowedImage(img->values, img->columns, img->rows, viewer_.windowLevel()) : QImage();
  update();
}

QRectF CprImageView::target() const {
  if (image_.isNull()) return {};
  const double k = std::min(width() / double(image_.width()), height() / double(image_.height()));
  const QSizeF size(image_.width() * k, image_.height() * k);
  return {QPointF((width() - size.width()) / 2, (height() - size.height()) / 2), size};
}

int CprImageView::cameraRow() const {
  const auto img = p_.cpr();
  if (!img || img->rowS.empty()) return -1;
  // rowS ascends along the path: the first row at or beyond the position, or the one before.
  const auto it = std::lower_bound(img->rowS.begin(), img->rowS.end(), p_.positionMm());
  std::size_t r = static_cast<std::size_t>(it - img->rowS.begin());
  if (r == img->rowS.size() ||
      (r > 0 && p_.positionMm() - img->rowS[r - 1] < img->rowS[r] - p_.positionMm()))
    --r;
  return static_cast<int>(r);
}

QPoint CprImageView::widgetPoint(double column, int row) const {
  const QRectF t = target();
  if (image_.isNull()) return {};
  const double k = t.width() / image_.width();
  return QPointF(t.left() + (column + 0.5) * k, t.top() + (row + 0.5) * k).toPoint();
}

void CprImageView::paintEvent(QPaintEvent*) {
  QPainter g(this);
  g.fillRect(rect(), Qt::black);
  const auto img = p_.cpr();
  if (image_.isNull() || !img) return;
  const QRectF t = target();
  g.setRenderHint(QPainter::SmoothPixmapTransform);
  g.drawImage(t, image_);
  const double k = t.width() / image_.width();
  // Pixel centres: column c, row r at (c + 0.5, r + 0.5) image pixels.
  auto at = [&](double c, int r) {
    return QPointF(t.left() + (c + 0.5) * k, t.top() + (r + 0.5) * k);
  };
  g.setRenderHint(QPainter::Antialiasing);
  QPainterPath column;
  for (int r = 0; r < img->rows; ++r) {
    const QPointF q = at(img->pathColumn[static_cast<std::size_t>(r)], r);
    if (r == 0)
      column.moveTo(q);
    else
      column.lineTo(q);
  }
  g.setPen(QPen(QColor(80, 160, 255, 170), 1, Qt::DashLine));
  g.drawPath(column);
  const int row = cameraRow();
  if (row >= 0) {
    const double y = at(0, row).y();
    g.setPen(QPen(QColor(255, 220, 0), 1.5));
    g.drawLine(QPointF(t.left(), y), QPointF(t.right(), y));
    g.drawText(QPointF(t.left() + 4, y - 4),
               tr("%1 mm").arg(img->rowS[static_cast<std::size_t>(row)], 0, 'f', 1));
  }
}

void CprImageView::mousePressEvent(QMouseEvent* e) {
  const auto img = p_.cpr();
  const QRectF t = target();
  if (e->button() != Qt::LeftButton || !img || !t.contains(e->pos())) {
    QWidget::mousePressEvent(e);
    return;
  }
  const int row = std::clamp(static_cast<int>((e->pos().y() - t.top()) / t.height() * img->rows), 0,
                             img->rows - 1);
  p_.setPosition(img->rowS[static_cast<std::size_t>(row)]);
}

CprPane::CprPane(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent)
    : QWidget(parent), p_(p) {
  setObjectName("CprPane");
  auto* layout = new QVBoxLayout(this);
  hint_ = new QLabel;
  hint_->setObjectName("CprHint");
  hint_->setWordWrap(true);
  layout->addWidget(hint_);
  auto* controls = new QGridLayout;
  mode_ = new QComboBox;
  mode_->setObjectName("CprMode");
  mode_->addItem(tr("Straightened"), static_cast<int>(measure::CprMode::Straightened));
  mode_->addItem(tr("Stretched"), static_cast<int>(measure::CprMode::Stretched));
  mode_->setToolTip(
      tr("Straightened: the path is the centre column, rows at true arc length; "
         "stretched: the curve keeps its shape"));
  angle_ = new QSpinBox;
  angle_->setObjectName("CprAngle");
  angle_->setRange(-180, 180);
  angle_->setSingleStep(15);
  angle_->setSuffix(QStringLiteral("°"));
  angle_->setWrapping(true);
  angle_->setValue(static_cast<int>(p_.cprOptions().angleDeg));
  angle_->setToolTip(tr("Rotation of the cut about the path"));
  width_ = doubleSpinBox(10, 300, p_.cprOptions().widthMm, 10, " mm", 0);
  width_->setObjectName("CprWidth");
  width_->setToolTip(tr("Extent across the path"));
  // Two rows, so that the pane stays narrow beside the slices.
  controls->addWidget(mode_, 0, 0, 1, 4);
  controls->addWidget(new QLabel(tr("Angle")), 1, 0);
  controls->addWidget(angle_, 1, 1);
  controls->addWidget(new QLabel(tr("Width")), 1, 2);
  controls->addWidget(width_, 1, 3);
  controls->setColumnStretch(4, 1);
  layout->addLayout(controls);
  auto* jobRow = new QHBoxLayout;
  progress_ = new QProgressBar;
  progress_->setObjectName("CprProgress");
  styleJobProgressBar(progress_);
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setObjectName("CprCancel");
  jobRow->addWidget(progress_, 1);
  jobRow->addWidget(cancel_);
  layout->addLayout(jobRow);
  view_ = new CprImageView(p_, viewer);
  layout->addWidget(view_, 1);

  connect(mode_, qOverload<int>(&QComboBox::currentIndexChanged), this, &CprPane::applyOptions);
  connect(angle_, qOverload<int>(&QSpinBox::valueChanged), this, &CprPane::applyOptions);
  connect(width_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, &CprPane::applyOptions);
  connect(cancel_, &QPushButton::clicked, this, [this] { p_.cancelCpr(); });
  connect(&p_, &AnalysisPresenter::cprChanged, this, [this] {
    view_->refresh();
    showState();
  });
  connect(&p_, &AnalysisPresenter::cprComputingChanged, this, &CprPane::showState);
  connect(&p_, &AnalysisPresenter::cprProgress, this,
          [this](double f, const QString&) { showJobFraction(progress_, f, false); });
  connect(&p_, &AnalysisPresenter::pathChanged, this, &CprPane::showState);
  connect(&p_, &AnalysisPresenter::positionChanged, view_, [this] { view_->update(); });
  connect(&viewer, &SliceViewerModel::windowLevelChanged, view_, [this] { view_->refresh(); });
  view_->refresh();
  showState();
}

void CprPane::applyOptions() {
  measure::CprOptions o = p_.cprOptions();
  o.mode = static_cast<measure::CprMode>(mode_->currentData().toInt());
  o.angleDeg = angle_->value();
  o.widthMm = width_->value();
  p_.setCprOptions(o);
}

void CprPane::showState() {
  const bool busy = p_.cprComputing();
  progress_->setVisible(busy);
  cancel_->setVisible(busy);
  if (busy) showJobFraction(progress_, 0, false);
  QString hint;
  if (!p_.volume())
    hint = tr("No volume: open a CT (File > Open).");
  else if (!p_.frames())
    hint =
        tr("No path yet: compute one in the Centerline pane, or open a PATH.json "
           "(Navigate > Open path).");
  else if (busy)
    hint = tr("Reformatting along the path...");
  hint_->setText(hint);
  hint_->setVisible(!hint.isEmpty());
}

int CprPane::imageRows() const {
  const auto img = p_.cpr();
  return img ? img->rows : 0;
}

int CprPane::imageColumns() const {
  const auto img = p_.cpr();
  return img ? img->columns : 0;
}

double CprPane::pathColumn(int row) const {
  const auto img = p_.cpr();
  if (!img || row < 0 || row >= img->rows) return -1;
  return img->pathColumn[static_cast<std::size_t>(row)];
}

}  // namespace viren

namespace viren {

QPoint CprPane::viewPointAtRow(int row) const {
  const double column = pathColumn(row);
  return column < 0 ? QPoint() : view_->widgetPoint(column, row);
}

}  // namespace viren
