#include "ProfilePane.h"

#include <QChart>
#include <QChartView>
#include <QContextMenuEvent>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineSeries>
#include <QMenu>
#include <QMouseEvent>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

#include "AnalysisPresenter.h"
#include "viren/core/NavigationPosition.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/JobProgressBar.h"

using namespace QtCharts;

namespace viren {

/// The chart view: a left click inside the plot area inspects (and flies to) that arc length.
class ProfileChartView : public QChartView {
 public:
  ProfileChartView(QChart* chart, AnalysisPresenter& p, QLineSeries* reference)
      : QChartView(chart), p_(p), reference_(reference) {
    setRenderHint(QPainter::Antialiasing);
    setObjectName("ProfileChart");
    setCursor(Qt::CrossCursor);
    setToolTip(tr("Click to move the camera to that point of the path"));
  }

 protected:
  void mousePressEvent(QMouseEvent* e) override {
    if (e->button() == Qt::LeftButton && p_.frames() &&
        chart()->plotArea().contains(chart()->mapFromScene(mapToScene(e->pos())))) {
      const QPointF v =
          chart()->mapToValue(chart()->mapFromScene(mapToScene(e->pos())), reference_);
      p_.setPosition(v.x());
      e->accept();
      return;
    }
    QChartView::mousePressEvent(e);
  }
  // Right click in the plot: a finding at the path point of that arc length (the report
  // plugin marks it; NavigationPosition::requestFinding).
  void contextMenuEvent(QContextMenuEvent* e) override {
    const QPointF at = chart()->mapFromScene(mapToScene(e->pos()));
    if (!p_.frames() || !chart()->plotArea().contains(at)) return QChartView::contextMenuEvent(e);
    const double s = std::clamp(chart()->mapToValue(at, reference_).x(), 0.0, p_.pathLengthMm());
    QMenu menu(this);
    menu.setObjectName("ProfileContextMenu");
    menu.addAction(tr("Mark finding here"), this, [this, s] {
      const auto q = p_.frames()->at(s).position;
      p_.navigation().requestFinding({q.x, q.y, q.z}, false);
    });
    menu.exec(e->globalPos());
  }

 private:
  AnalysisPresenter& p_;
  QLineSeries* reference_;
};

namespace {

QLineSeries* lineSeries(const QString& name, const QColor& color, Qt::PenStyle style) {
  auto* s = new QLineSeries;
  s->setName(name);
  QPen pen(color, 2);
  pen.setStyle(style);
  s->setPen(pen);
  return s;
}

/// Ticks at round values (1, 2 or 5 times a power of ten) from 0, about `ticks` of them up to
/// `maxValue`; `extend`: the axis ends at the tick above the maximum (else at the maximum).
void roundTicks(QValueAxis* axis, double maxValue, int ticks, bool extend) {
  const double raw = maxValue / ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  axis->setTickType(QValueAxis::TicksDynamic);
  axis->setTickAnchor(0);
  axis->setTickInterval(step);
  axis->setRange(0, extend ? std::ceil(maxValue / step) * step : maxValue);
  axis->setLabelFormat(step < 1 ? "%.1f" : "%.0f");
}

QTableWidgetItem* cell(double value, int decimals) {
  auto* i = new QTableWidgetItem(QString::number(value, 'f', decimals));
  i->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  i->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return i;
}

}  // namespace

ProfilePane::ProfilePane(AnalysisPresenter& p, QWidget* parent) : QWidget(parent), p_(p) {
  setObjectName("ProfilePane");
  auto* layout = new QVBoxLayout(this);
  hint_ = new QLabel;
  hint_->setObjectName("ProfileHint");
  hint_->setWordWrap(true);
  layout->addWidget(hint_);

  auto* controls = new QHBoxLayout;
  step_ = doubleSpinBox(0.1, 20, p_.stepMm(), 0.5, " mm", 1);
  step_->setObjectName("ProfileStep");
  step_->setToolTip(tr("Distance between the cross-sections along the path"));
  minStenosis_ = doubleSpinBox(1, 99, p_.minStenosisPercent(), 5, " %", 0);
  minStenosis_->setObjectName("ProfileMinStenosis");
  minStenosis_->setToolTip(tr("Smallest diameter stenosis reported"));
  compute_ = new QPushButton(tr("Compute"));
  compute_->setObjectName("ProfileCompute");
  controls->addWidget(new QLabel(tr("Step")));
  controls->addWidget(step_);
  controls->addWidget(new QLabel(tr("Min. stenosis")));
  controls->addWidget(minStenosis_);
  controls->addWidget(compute_);
  controls->addStretch(1);
  layout->addLayout(controls);
  progress_ = new QProgressBar;
  progress_->setObjectName("ProfileProgress");
  styleJobProgressBar(progress_);
  progress_->hide();
  layout->addWidget(progress_);

  chart_ = new QChart;
  chart_->legend()->setAlignment(Qt::AlignBottom);
  chart_->setMargins(QMargins(4, 4, 4, 4));
  area_ = lineSeries(tr("Area (mm²)"), QColor(120, 120, 120), Qt::DashLine);
  equivalent_ = lineSeries(tr("Equivalent Ø"), QColor(30, 110, 220), Qt::SolidLine);
  minFeret_ = lineSeries(tr("Min Feret Ø"), QColor(0, 160, 90), Qt::SolidLine);
  maxFeret_ = lineSeries(tr("Max Feret Ø"), QColor(230, 130, 0), Qt::SolidLine);
  marker_ = lineSeries(tr("Camera"), QColor(220, 200, 0), Qt::SolidLine);
  stenoses_ = new QScatterSeries;
  stenoses_->setName(tr("Stenosis"));
  stenoses_->setMarkerShape(QScatterSeries::MarkerShapeCircle);
  stenoses_->setMarkerSize(11);
  stenoses_->setColor(QColor(220, 30, 30));
  axisS_ = new QValueAxis;
  axisS_->setTitleText(tr("Arc length (mm)"));
  axisS_->setLabelFormat("%.0f");
  axisD_ = new QValueAxis;
  axisD_->setTitleText(tr("Diameter (mm)"));
  axisD_->setLabelFormat("%.1f");
  axisA_ = new QValueAxis;
  axisA_->setTitleText(tr("Area (mm²)"));
  axisA_->setLabelFormat("%.0f");
  chart_->addAxis(axisS_, Qt::AlignBottom);
  chart_->addAxis(axisD_, Qt::AlignLeft);
  chart_->addAxis(axisA_, Qt::AlignRight);
  for (QLineSeries* s : {area_, equivalent_, minFeret_, maxFeret_, marker_}) chart_->addSeries(s);
  chart_->addSeries(stenoses_);
  area_->attachAxis(axisS_);
  area_->attachAxis(axisA_);
  for (QXYSeries* s :
       std::initializer_list<QXYSeries*>{equivalent_, minFeret_, maxFeret_, marker_, stenoses_}) {
    s->attachAxis(axisS_);
    s->attachAxis(axisD_);
  }
  view_ = new ProfileChartView(chart_, p_, equivalent_);
  view_->setMinimumHeight(140);

  table_ = new QTableWidget(0, 5);
  table_->setObjectName("ProfileStenoses");
  table_->setHorizontalHeaderLabels({tr("s (mm)"), tr("Min Ø (mm)"), tr("Ref. Ø (mm)"),
                                     tr("Ø stenosis %"), tr("Area stenosis %")});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  table_->verticalHeader()->hide();
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setMinimumHeight(50);
  flyThere_ = new QPushButton(tr("Fly there"));
  flyThere_->setObjectName("ProfileFlyThere");
  flyThere_->setToolTip(tr("Move the camera to the selected stenosis"));
  // The stenosis list beside its button, under the plot (a splitter between them), so the pane
  // stays low enough for a half-height dock.
  refA_ = new QPushButton(tr("Reference A here"));
  refA_->setObjectName("ProfileReferenceA");
  refA_->setToolTip(
      tr("A healthy reference at the camera; then B: the narrowest point between "
         "them is graded against their mean diameter"));
  refB_ = new QPushButton(tr("Reference B here"));
  refB_->setObjectName("ProfileReferenceB");
  refB_->setToolTip(refA_->toolTip());
  refAuto_ = new QPushButton(tr("Automatic references"));
  refAuto_->setObjectName("ProfileReferenceAuto");
  refAuto_->setToolTip(tr("References from the healthy segments beside each narrowing"));
  toMeasurements_ = new QPushButton(tr("Add to measurements"));
  toMeasurements_->setObjectName("ProfileStenosesToMeasurements");
  toMeasurements_->setToolTip(
      tr("The stenoses as points in the study's measurements (one undo "
         "step): listed in the Measurements pane, saved with the study"));
  auto* below = new QWidget;
  auto* belowLayout = new QHBoxLayout(below);
  belowLayout->setContentsMargins(0, 0, 0, 0);
  belowLayout->addWidget(table_, 1);
  auto* buttons = new QVBoxLayout;
  for (QPushButton* b : {flyThere_, toMeasurements_, refA_, refB_, refAuto_}) buttons->addWidget(b);
  buttons->addStretch(1);
  belowLayout->addLayout(buttons);
  auto* split = new QSplitter(Qt::Vertical);
  split->addWidget(view_);
  split->addWidget(below);
  split->setStretchFactor(0, 4);
  split->setStretchFactor(1, 1);
  // Proportions (QSplitter scales them to its height): most of it for the plot.
  split->setSizes({800, 200});
  layout->addWidget(split, 1);

  connect(step_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { p_.setStepMm(v); });
  connect(minStenosis_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double v) { p_.setMinStenosisPercent(v); });
  connect(compute_, &QPushButton::clicked, this, [this] {
    if (p_.computing())
      p_.cancelProfile();
    else
      p_.computeProfile();
  });
  connect(flyThere_, &QPushButton::clicked, this, &ProfilePane::flyToSelectedStenosis);
  connect(toMeasurements_, &QPushButton::clicked, this, [this] { p_.addStenosesToStudy(); });
  connect(refA_, &QPushButton::clicked, this, [this] {
    pendingA_ = p_.positionMm();
    updateState();
  });
  connect(refB_, &QPushButton::clicked, this, [this] {
    if (!pendingA_ || std::abs(*pendingA_ - p_.positionMm()) < 1e-6) return;
    p_.setReferencePoints(std::make_pair(*pendingA_, p_.positionMm()));
    pendingA_.reset();
    updateState();
  });
  connect(refAuto_, &QPushButton::clicked, this, [this] {
    pendingA_.reset();
    p_.setReferencePoints(std::nullopt);
    updateState();
  });
  connect(table_, &QTableWidget::cellDoubleClicked, this, &ProfilePane::flyToSelectedStenosis);
  connect(table_, &QTableWidget::itemSelectionChanged, this, &ProfilePane::updateState);
  connect(&p_, &AnalysisPresenter::pathChanged, this, &ProfilePane::updateState);
  connect(&p_, &AnalysisPresenter::computingChanged, this, &ProfilePane::updateState);
  connect(&p_, &AnalysisPresenter::profileChanged, this, [this] {
    rebuildCurves();
    rebuildStenoses();
    updateState();
  });
  connect(&p_, &AnalysisPresenter::stenosesChanged, this, [this] {
    rebuildStenoses();
    updateState();
  });
  connect(&p_, &AnalysisPresenter::positionChanged, this, &ProfilePane::updateMarker);
  connect(&p_, &AnalysisPresenter::profileProgress, this,
          [this](double f, const QString&) { showJobFraction(progress_, f, false); });
  // A failure is said in the hint line (no modal box over a flight).
  connect(&p_, &AnalysisPresenter::failed, this, [this](const QString& m) {
    hint_->setText(m);
    hint_->show();
  });
  rebuildCurves();
  rebuildStenoses();
  updateState();
}

void ProfilePane::updateState() {
  const QString hint = p_.hint();
  if (!hint.isEmpty()) {
    hint_->setText(hint);
  } else if (p_.computing()) {
    hint_->setText(tr("Computing the cross-sections along the path..."));
  } else if (const measure::LumenProfile* pr = p_.profile()) {
    hint_->setText(tr("%1 cross-sections over %2 mm, %3 stenoses of at least %4 %")
                       .arg(pr->samples.size())
                       .arg(pr->lengthMm, 0, 'f', 1)
                       .arg(pr->stenoses.size())
                       .arg(p_.minStenosisPercent(), 0, 'f', 0));
  } else {
    hint_->setText(tr("Press Compute for the lumen profile."));
  }
  if (const auto refs = p_.referencePoints(); refs && hint.isEmpty() && !p_.computing())
    hint_->setText(hint_->text() + tr("; references at %1 and %2 mm")
                                       .arg(refs->first, 0, 'f', 1)
                                       .arg(refs->second, 0, 'f', 1));
  else if (pendingA_ && hint.isEmpty())
    hint_->setText(hint_->text() +
                   tr("; reference A at %1 mm: fly to B").arg(*pendingA_, 0, 'f', 1));
  if (p_.computing() && progress_->isHidden()) showJobFraction(progress_, 0, false);
  progress_->setVisible(p_.computing());
  compute_->setText(p_.computing() ? tr("Cancel") : tr("Compute"));
  compute_->setEnabled(p_.computing() || (p_.path() && p_.lumen()));
  flyThere_->setEnabled(!table_->selectedItems().isEmpty());
  const bool profiled = p_.profile() != nullptr;
  toMeasurements_->setEnabled(profiled && !p_.profile()->stenoses.empty());
  refA_->setEnabled(profiled);
  refB_->setEnabled(profiled && pendingA_.has_value());
  refAuto_->setEnabled(profiled && (p_.referencePoints() || pendingA_));
}

void ProfilePane::rebuildCurves() {
  QVector<QPointF> a, e, mn, mx;
  const measure::LumenProfile* pr = p_.profile();
  double dMax = 1, aMax = 1;
  if (pr)
    for (const measure::ProfileSample& s : pr->samples) {
      const measure::CrossSection& c = s.section;
      a.append(QPointF(s.sMm, c.areaMm2));
      e.append(QPointF(s.sMm, c.equivalentDiameterMm));
      mn.append(QPointF(s.sMm, c.minDiameterMm));
      mx.append(QPointF(s.sMm, c.maxDiameterMm));
      dMax = std::max(dMax, c.maxDiameterMm);
      aMax = std::max(aMax, c.areaMm2);
    }
  area_->replace(a);
  equivalent_->replace(e);
  minFeret_->replace(mn);
  maxFeret_->replace(mx);
  axisS_->setRange(0, std::max(1.0, p_.pathLengthMm()));
  roundTicks(axisS_, std::max(1.0, p_.pathLengthMm()), 8, false);
  roundTicks(axisD_, dMax * 1.1, 5, true);
  roundTicks(axisA_, aMax * 1.1, 5, true);
  updateMarker();
}

void ProfilePane::rebuildStenoses() {
  QVector<QPointF> pts;
  table_->setRowCount(0);
  if (const measure::LumenProfile* pr = p_.profile()) {
    table_->setRowCount(static_cast<int>(pr->stenoses.size()));
    int row = 0;
    for (const measure::Stenosis& s : pr->stenoses) {
      pts.append(QPointF(s.sMm, s.minDiameterMm));
      table_->setItem(row, 0, cell(s.sMm, 1));
      table_->setItem(row, 1, cell(s.minDiameterMm, 2));
      table_->setItem(row, 2, cell(s.referenceDiameterMm, 2));
      table_->setItem(row, 3, cell(s.diameterStenosisPercent, 0));
      table_->setItem(row, 4, cell(s.areaStenosisPercent, 0));
      table_->item(row, 0)->setData(Qt::UserRole, s.sMm);
      ++row;
    }
  }
  stenoses_->replace(pts);
}

void ProfilePane::updateMarker() {
  if (!p_.frames()) {
    marker_->clear();
    return;
  }
  const double s = p_.positionMm();
  marker_->replace(QVector<QPointF>{{s, axisD_->min()}, {s, axisD_->max()}});
}

void ProfilePane::flyToSelectedStenosis() {
  const QList<QTableWidgetItem*> sel = table_->selectedItems();
  if (sel.isEmpty()) return;
  if (QTableWidgetItem* first = table_->item(sel.front()->row(), 0))
    p_.setPosition(first->data(Qt::UserRole).toDouble());
}

double ProfilePane::markerS() const { return marker_->count() > 0 ? marker_->at(0).x() : -1.0; }

QVariantList ProfilePane::arcLengths() const {
  QVariantList out;
  for (const QPointF& q : equivalent_->pointsVector()) out << q.x();
  return out;
}

QVariantList ProfilePane::equivalentDiameters() const {
  QVariantList out;
  for (const QPointF& q : equivalent_->pointsVector()) out << q.y();
  return out;
}

QVariantList ProfilePane::areas() const {
  QVariantList out;
  for (const QPointF& q : area_->pointsVector()) out << q.y();
  return out;
}

int ProfilePane::stenosisRows() const { return table_->rowCount(); }

QObject* ProfilePane::analysis() const { return &p_; }

QPoint ProfilePane::plotPointAt(double sMm) const {
  const double d = (axisD_->min() + axisD_->max()) / 2;
  const QPointF scene = chart_->mapToScene(chart_->mapToPosition({sMm, d}, equivalent_));
  return view_->mapFromScene(scene);
}

}  // namespace viren
