#include "UnfoldPane.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollBar>
#include <QVBoxLayout>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "UnfoldPresenter.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/JobProgressBar.h"

namespace viren {

namespace {

/// The camera's marker: a yellow line across the image with its arc length.
void drawMarker(QPainter& g, double left, double right, double y, double sMm) {
  g.setPen(QPen(QColor(255, 220, 0), 1.5));
  g.drawLine(QPointF(left, y), QPointF(right, y));
  g.drawText(QPointF(left + 4, y - 4), QObject::tr("%1 mm").arg(sMm, 0, 'f', 1));
}

QComboBox* presetBox(UnfoldPresenter& p) {
  auto* box = new QComboBox;
  box->addItem(QObject::tr("Air lumen"), static_cast<int>(LumenPreset::Air));
  box->addItem(QObject::tr("Contrast lumen"), static_cast<int>(LumenPreset::Contrast));
  box->setCurrentIndex(p.preset() == LumenPreset::Air ? 0 : 1);
  box->setToolTip(
      QObject::tr("What fills the lumen: air (colon, airway) or contrast (vessels), as in "
                  "the endoscopic view"));
  QObject::connect(box, qOverload<int>(&QComboBox::currentIndexChanged), &p, [&p, box] {
    p.setPreset(static_cast<LumenPreset>(box->currentData().toInt()));
  });
  return box;
}

}  // namespace

// --- the Unfolded pane ------------------------------------------------------------------------

UnfoldedView::UnfoldedView(UnfoldPresenter& p, QWidget* parent) : QWidget(parent), p_(p) {
  setObjectName("UnfoldedView");
  setMinimumSize(160, 160);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setCursor(Qt::CrossCursor);
  setToolTip(
      tr("Click the wall to look at it from the path; wheel: scroll along the path, "
         "Ctrl+wheel: zoom"));
}

double UnfoldedView::pixelWidth() const {
  const QImage& img = p_.unfoldedImage();
  return img.isNull() ? 1.0 : width() / double(img.width());
}

double UnfoldedView::visibleRows() const { return height() / pixelHeight(); }

void UnfoldedView::setZoom(double zoom) {
  // Keeps the row in the middle of the view where it is.
  const double middle = top_ + visibleRows() / 2;
  zoom_ = std::clamp(zoom, 0.25, 16.0);
  setTopRow(middle - visibleRows() / 2);
}

void UnfoldedView::setTopRow(double row) {
  const int rows = p_.unfoldedImage().height();
  const double top = std::clamp(row, 0.0, std::max(0.0, rows - visibleRows()));
  if (top == top_) {
    update();
    return;
  }
  top_ = top;
  update();
  emit scrolled();
}

void UnfoldedView::reveal(int row) {
  if (row < 0) return;
  if (row < top_ || row + 1 > top_ + visibleRows()) setTopRow(row + 0.5 - visibleRows() / 2);
}

QPoint UnfoldedView::widgetPoint(int column, int row) const {
  return QPointF((column + 0.5) * pixelWidth(), (row + 0.5 - top_) * pixelHeight()).toPoint();
}

void UnfoldedView::paintEvent(QPaintEvent*) {
  QPainter g(this);
  g.fillRect(rect(), Qt::black);
  const QImage& img = p_.unfoldedImage();
  if (img.isNull()) return;
  const double pw = pixelWidth(), ph = pixelHeight();
  // The rows in view, drawn from the image's part that covers them.
  const int first = std::max(0, static_cast<int>(std::floor(top_)));
  const int last = std::min(img.height(), static_cast<int>(std::ceil(top_ + visibleRows())) + 1);
  if (last > first) {
    const QRectF source(0, first, img.width(), last - first);
    const QRectF target(0, (first - top_) * ph, img.width() * pw, (last - first) * ph);
    g.setRenderHint(QPainter::SmoothPixmapTransform);
    g.drawImage(target, img, source);
  }
  const int row = p_.cameraRow();
  if (row >= 0 && p_.unfolded())
    drawMarker(g, 0, width(), (row + 0.5 - top_) * ph,
               p_.unfolded()->rowS[static_cast<std::size_t>(row)]);
}

void UnfoldedView::mousePressEvent(QMouseEvent* e) {
  const QImage& img = p_.unfoldedImage();
  if (e->button() != Qt::LeftButton || img.isNull()) {
    QWidget::mousePressEvent(e);
    return;
  }
  const int column = static_cast<int>(std::floor(e->pos().x() / pixelWidth()));
  const int row = static_cast<int>(std::floor(e->pos().y() / pixelHeight() + top_));
  if (column >= 0 && row >= 0 && column < img.width() && row < img.height())
    p_.lookAtUnfolded(column, row);
}

void UnfoldedView::wheelEvent(QWheelEvent* e) {
  const double steps = e->angleDelta().y() / 120.0;
  if (e->modifiers() & Qt::ControlModifier)
    setZoom(zoom_ * std::pow(1.25, steps));
  else
    setTopRow(top_ - steps * std::max(1.0, visibleRows() / 8));
  e->accept();
}

void UnfoldedView::resizeEvent(QResizeEvent*) { setTopRow(top_); }

UnfoldedPane::UnfoldedPane(UnfoldPresenter& p, QWidget* parent) : QWidget(parent), p_(p) {
  setObjectName("UnfoldedPane");
  auto* layout = new QVBoxLayout(this);
  hint_ = new QLabel;
  hint_->setObjectName("UnfoldedHint");
  hint_->setWordWrap(true);
  layout->addWidget(hint_);
  auto* controls = new QHBoxLayout;
  preset_ = presetBox(p_);
  preset_->setObjectName("UnfoldedPreset");
  zoom_ = doubleSpinBox(25, 1600, 100, 25, " %", 0);
  zoom_->setObjectName("UnfoldedZoom");
  zoom_->setToolTip(tr("Height of a row against its width (Ctrl+wheel in the image)"));
  controls->addWidget(preset_);
  controls->addWidget(new QLabel(tr("Zoom")));
  controls->addWidget(zoom_);
  controls->addStretch(1);
  layout->addLayout(controls);
  auto* jobRow = new QHBoxLayout;
  progress_ = new QProgressBar;
  progress_->setObjectName("UnfoldedProgress");
  styleJobProgressBar(progress_);
  cancel_ = new QPushButton(tr("Cancel"));
  cancel_->setObjectName("UnfoldedCancel");
  compute_ = new QPushButton(tr("Compute"));
  compute_->setObjectName("UnfoldedCompute");
  jobRow->addWidget(progress_, 1);
  jobRow->addWidget(cancel_);
  jobRow->addWidget(compute_);
  layout->addLayout(jobRow);
  auto* imageRow = new QHBoxLayout;
  view_ = new UnfoldedView(p_);
  scroll_ = new QScrollBar(Qt::Vertical);
  scroll_->setObjectName("UnfoldedScroll");
  imageRow->addWidget(view_, 1);
  imageRow->addWidget(scroll_);
  layout->addLayout(imageRow, 1);

  connect(zoom_, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double z) {
    view_->setZoom(z / 100);
    updateScrollBar();
  });
  connect(view_, &UnfoldedView::scrolled, this, [this] {
    updateScrollBar();
    const double z = std::round(view_->zoom() * 100);
    if (z != zoom_->value()) {
      const QSignalBlocker block(zoom_);
      zoom_->setValue(z);
    }
  });
  // The bar counts tenths of a row, so scrolling a zoomed image stays smooth.
  connect(scroll_, &QScrollBar::valueChanged, this, [this](int v) { view_->setTopRow(v / 10.0); });
  connect(cancel_, &QPushButton::clicked, this, [this] { p_.cancel(); });
  connect(compute_, &QPushButton::clicked, this, [this] { p_.compute(); });
  connect(&p_, &UnfoldPresenter::unfoldedChanged, this, [this] {
    view_->setTopRow(view_->topRow());
    view_->reveal(p_.cameraRow());
    updateScrollBar();
    showState();
  });
  connect(&p_, &UnfoldPresenter::computingChanged, this, &UnfoldedPane::showState);
  connect(&p_, &UnfoldPresenter::pathChanged, this, &UnfoldedPane::showState);
  connect(&p_, &UnfoldPresenter::progress, this,
          [this](double f, const QString&) { showJobFraction(progress_, f, false); });
  // A failure is said in the hint line (no modal box over a flight).
  connect(&p_, &UnfoldPresenter::failed, this, [this](const QString& m) {
    hint_->setText(m);
    hint_->show();
  });
  connect(&p_, &UnfoldPresenter::cameraMoved, view_, [this] {
    view_->reveal(p_.cameraRow());
    view_->update();
  });
  showState();
}

void UnfoldedPane::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  p_.setUnfoldedShown(true);
}

void UnfoldedPane::hideEvent(QHideEvent* e) {
  QWidget::hideEvent(e);
  p_.setUnfoldedShown(false);
}

void UnfoldedPane::updateScrollBar() {
  const QSignalBlocker block(scroll_);
  const int rows = p_.unfoldedImage().height();
  const double page = view_->visibleRows();
  scroll_->setRange(0, static_cast<int>(std::max(0.0, rows - page) * 10));
  scroll_->setPageStep(static_cast<int>(page * 10));
  scroll_->setSingleStep(10);
  scroll_->setValue(static_cast<int>(std::lround(view_->topRow() * 10)));
}

void UnfoldedPane::showState() {
  const bool busy = p_.computing();
  progress_->setVisible(busy);
  cancel_->setVisible(busy);
  if (busy) showJobFraction(progress_, 0, false);
  QString hint = p_.hint();
  const bool missing = hint.isEmpty() && !busy && !p_.unfolded();
  if (hint.isEmpty() && busy) hint = tr("Unfolding the wall along the path...");
  if (missing) hint = tr("The unfolded view is not computed (canceled or failed).");
  compute_->setVisible(missing);
  hint_->setText(hint);
  hint_->setVisible(!hint.isEmpty());
}

QImage UnfoldedPane::image() const { return p_.unfoldedImage(); }
bool UnfoldedPane::computing() const { return p_.computing(); }
int UnfoldedPane::imageRows() const { return p_.unfoldedImage().height(); }
int UnfoldedPane::imageColumns() const { return p_.unfoldedImage().width(); }
int UnfoldedPane::cameraRow() const { return p_.cameraRow(); }
QPoint UnfoldedPane::viewPoint(int column, int row) const {
  return view_->widgetPoint(column, row);
}

// --- the Unfolded cube pane -------------------------------------------------------------------

CubeView::CubeView(UnfoldPresenter& p, QWidget* parent) : QWidget(parent), p_(p) {
  setObjectName("CubeView");
  setMinimumSize(160, 120);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setCursor(Qt::CrossCursor);
  setToolTip(tr("Click a face to turn the camera there"));
}

QRectF CubeView::target() const {
  const QImage& img = p_.cubeImage();
  if (img.isNull()) return {};
  const double k = std::min(width() / double(img.width()), height() / double(img.height()));
  const QSizeF size(img.width() * k, img.height() * k);
  return {QPointF((width() - size.width()) / 2, (height() - size.height()) / 2), size};
}

QPoint CubeView::widgetPoint(int x, int y) const {
  const QRectF t = target();
  const QImage& img = p_.cubeImage();
  if (img.isNull()) return {};
  const double k = t.width() / img.width();
  return QPointF(t.left() + (x + 0.5) * k, t.top() + (y + 0.5) * k).toPoint();
}

void CubeView::paintEvent(QPaintEvent*) {
  QPainter g(this);
  g.fillRect(rect(), Qt::black);
  const QImage& img = p_.cubeImage();
  if (img.isNull()) return;
  const QRectF t = target();
  g.setRenderHint(QPainter::SmoothPixmapTransform);
  g.drawImage(t, img);
  const double face = t.width() / 4;
  g.setPen(QColor(120, 180, 255));
  const std::pair<coverage::CubeFace, QString> names[] = {
      {coverage::CubeFace::Front, tr("front")}, {coverage::CubeFace::Back, tr("back")},
      {coverage::CubeFace::Left, tr("left")},   {coverage::CubeFace::Right, tr("right")},
      {coverage::CubeFace::Up, tr("up")},       {coverage::CubeFace::Down, tr("down")}};
  for (const auto& [f, name] : names) {
    const auto cell = coverage::cubeFaceCell(f);
    const QRectF r(t.left() + cell[0] * face, t.top() + cell[1] * face, face, face);
    g.drawRect(r);
    g.drawText(r.adjusted(4, 2, -4, -2), Qt::AlignLeft | Qt::AlignTop, name);
  }
}

void CubeView::mousePressEvent(QMouseEvent* e) {
  const QImage& img = p_.cubeImage();
  const QRectF t = target();
  if (e->button() != Qt::LeftButton || img.isNull() || !t.contains(e->pos())) {
    QWidget::mousePressEvent(e);
    return;
  }
  const double k = t.width() / img.width();
  p_.lookAtCube(static_cast<int>((e->pos().x() - t.left()) / k),
                static_cast<int>((e->pos().y() - t.top()) / k));
}

UnfoldCubePane::UnfoldCubePane(UnfoldPresenter& p, QWidget* parent) : QWidget(parent), p_(p) {
  setObjectName("UnfoldCubePane");
  auto* layout = new QVBoxLayout(this);
  hint_ = new QLabel;
  hint_->setObjectName("UnfoldCubeHint");
  hint_->setWordWrap(true);
  layout->addWidget(hint_);
  where_ = new QLabel;
  where_->setObjectName("UnfoldCubeWhere");
  where_->setToolTip(
      tr("Six 90 degree views at the camera's point of the path: front along the path, up "
         "along the camera's up"));
  layout->addWidget(where_);
  view_ = new CubeView(p_);
  layout->addWidget(view_, 1);
  connect(&p_, &UnfoldPresenter::cubeChanged, this, [this] {
    view_->update();
    showState();
  });
  connect(&p_, &UnfoldPresenter::cubeComputingChanged, this, &UnfoldCubePane::showState);
  connect(&p_, &UnfoldPresenter::pathChanged, this, &UnfoldCubePane::showState);
  connect(&p_, &UnfoldPresenter::failed, this, [this](const QString& m) {
    hint_->setText(m);
    hint_->show();
  });
  showState();
}

void UnfoldCubePane::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  p_.setCubeShown(true);
}

void UnfoldCubePane::hideEvent(QHideEvent* e) {
  QWidget::hideEvent(e);
  p_.setCubeShown(false);
}

void UnfoldCubePane::showState() {
  const QString hint = p_.hint();
  hint_->setText(hint);
  hint_->setVisible(!hint.isEmpty());
  where_->setVisible(p_.cube() != nullptr);
  if (p_.cube())
    where_->setText(tr("At %1 mm of %2 mm%3")
                        .arg(p_.cubePositionMm(), 0, 'f', 1)
                        .arg(p_.pathLengthMm(), 0, 'f', 1)
                        .arg(p_.cubeComputing() ? tr(" (following the camera...)") : QString()));
}

QImage UnfoldCubePane::image() const { return p_.cubeImage(); }
bool UnfoldCubePane::computing() const { return p_.cubeComputing(); }
double UnfoldCubePane::position() const { return p_.cubePositionMm(); }
QPoint UnfoldCubePane::viewPoint(int x, int y) const { return view_->widgetPoint(x, y); }

}  // namespace viren
