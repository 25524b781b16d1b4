#include "CrossSectionPane.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPainter>
#include <QPainterPath>
#include <QVBoxLayout>
#include <algorithm>
#include <tuple>

#include "AnalysisPresenter.h"
#include "WindowedImage.h"
#include "viren/ui/SliceViewerModel.h"

namespace viren {

namespace {

/// Pixels per side of the resampled plane: finer than the widget needs at its usual sizes.
constexpr int kPlanePixels = 256;

}  // namespace

SectionImageView::SectionImageView(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent)
    : QWidget(parent), p_(p), viewer_(viewer) {
  setObjectName("CrossSectionView");
  setMinimumSize(160, 160);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void SectionImageView::refresh() {
  image_ = {};
  const measure::CrossSection* c = p_.section();
  if (p_.frames() && p_.volume()) {
    // Room around the lumen: the section's largest diameter and a margin, at least 10 mm.
    halfWidthMm_ = std::max(10.0, c ? 1.25 * c->maxDiameterMm : 0.0);
    const PlaneImage plane = p_.sectionImage(halfWidthMm_, kPlanePixels);
    // Row 0 of the plane is v = -halfWidth: mirrored so that +v points up on the screen.
    image_ = windowedImage(plane.values, plane.size, plane.size, viewer_.windowLevel())
                 .mirrored(false, true);
  }
  QWidget::update();
}

void SectionImageView::paintEvent(QPaintEvent*) {
  QPainter g(this);
  g.fillRect(rect(), Qt::black);
  if (image_.isNull()) return;
  const int side = std::min(width(), height());
  const QRect target((width() - side) / 2, (height() - side) / 2, side, side);
  g.setRenderHint(QPainter::SmoothPixmapTransform);
  g.drawImage(target, image_);
  const measure::CrossSection* c = p_.section();
  if (!c || !c->inObject) return;
  // Plane mm (u right, v up) to widget pixels; the image is centred on the section's point.
  const double k = side / (2 * halfWidthMm_);
  const QPointF centre = QRectF(target).center();
  auto map = [&](const measure::Point2& q) {
    return QPointF(centre.x() + q.x * k, centre.y() - q.y * k);
  };
  g.setRenderHint(QPainter::Antialiasing);
  QPainterPath outline;
  for (const auto& loop : c->contours) {
    if (loop.empty()) continue;
    outline.moveTo(map(loop.front()));
    for (const measure::Point2& q : loop) outline.lineTo(map(q));
    outline.closeSubpath();
  }
  g.setPen(QPen(QColor(255, 220, 0), 1.5));
  g.drawPath(outline);
  auto caliper = [&](const std::array<measure::Point2, 2>& ends, const QColor& col) {
    g.setPen(QPen(col, 2));
    g.drawLine(map(ends[0]), map(ends[1]));
    g.setBrush(col);
    for (const auto& e : ends) g.drawEllipse(map(e), 3, 3);
    g.setBrush(Qt::NoBrush);
  };
  caliper(c->feret.maxCaliper, QColor(240, 140, 0));
  caliper(c->feret.minCaliper, QColor(0, 200, 100));
  g.setPen(QPen(QColor(80, 160, 255), 1, Qt::DashLine));
  const double r = c->inscribedDiameterMm / 2 * k;
  g.drawEllipse(map(c->inscribedCentre), r, r);
  // A scale bar of 10 mm in the bottom-left corner, white on a dark halo (readable on air and
  // on bone alike).
  const QPointF a(target.left() + 10, target.bottom() - 12);
  for (const auto& [colour, width, shift] :
       {std::tuple{QColor(0, 0, 0, 200), 4.0, 1.0}, std::tuple{QColor(Qt::white), 2.0, 0.0}}) {
    g.setPen(QPen(colour, width));
    g.drawLine(a, a + QPointF(10 * k, 0));
    g.drawText(a + QPointF(shift, -5 + shift), tr("10 mm"));
  }
}

CrossSectionPane::CrossSectionPane(AnalysisPresenter& p, SliceViewerModel& viewer, QWidget* parent)
    : QWidget(parent), p_(p) {
  setObjectName("CrossSectionPane");
  auto* layout = new QVBoxLayout(this);
  hint_ = new QLabel;
  hint_->setObjectName("CrossSectionHint");
  hint_->setWordWrap(true);
  layout->addWidget(hint_);
  auto* row = new QHBoxLayout;
  view_ = new SectionImageView(p_, viewer);
  numbers_ = new QLabel;
  numbers_->setObjectName("CrossSectionNumbers");
  numbers_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  numbers_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  numbers_->setMinimumWidth(170);
  row->addWidget(view_, 1);
  row->addWidget(numbers_);
  layout->addLayout(row, 1);
  connect(&p_, &AnalysisPresenter::sectionChanged, this, &CrossSectionPane::showSection);
  connect(&p_, &AnalysisPresenter::pathChanged, this, &CrossSectionPane::showSection);
  connect(&viewer, &SliceViewerModel::windowLevelChanged, this, &CrossSectionPane::showSection);
  showSection();
}

void CrossSectionPane::showSection() {
  const QString hint = p_.hint();
  hint_->setText(hint);
  hint_->setVisible(!hint.isEmpty());
  view_->refresh();
  const measure::CrossSection* c = p_.section();
  if (!c) {
    numbers_->setText(p_.frames() ? tr("s = %1 mm").arg(p_.positionMm(), 0, 'f', 1) : QString());
    return;
  }
  if (!c->inObject) {
    numbers_->setText(tr("s = %1 mm\n\nThe path point lies outside the lumen here.")
                          .arg(p_.positionMm(), 0, 'f', 1));
    return;
  }
  auto mm = [](double v) { return QString::number(v, 'f', 2); };
  QString text = tr("<b>s = %1 mm</b><br><br>"
                    "Area: %2 mm²<br>Perimeter: %3 mm<br><br>"
                    "Equivalent Ø: %4 mm<br>"
                    "<span style='color:#00a060'>Min Feret Ø: %5 mm</span><br>"
                    "<span style='color:#e08000'>Max Feret Ø: %6 mm</span><br>"
                    "<span style='color:#3070e0'>Inscribed Ø: %7 mm</span>")
                     .arg(p_.positionMm(), 0, 'f', 1)
                     .arg(c->areaMm2, 0, 'f', 1)
                     .arg(mm(c->perimeterMm), mm(c->equivalentDiameterMm), mm(c->minDiameterMm),
                          mm(c->maxDiameterMm), mm(c->inscribedDiameterMm));
  if (c->truncated) text += tr("<br><br>The plane runs along the organ: the region is cut off.");
  numbers_->setText(text);
}

double CrossSectionPane::areaMm2() const {
  const measure::CrossSection* c = p_.section();
  return c ? c->areaMm2 : 0.0;
}

double CrossSectionPane::equivalentDiameterMm() const {
  const measure::CrossSection* c = p_.section();
  return c ? c->equivalentDiameterMm : 0.0;
}

double CrossSectionPane::position() const { return p_.positionMm(); }

}  // namespace viren
