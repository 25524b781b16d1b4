/// \file CoveragePane.cpp
/// The Coverage pane's widgets over the CoveragePresenter, and the fly-through's dialog.
#include "CoveragePane.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include "CoveragePresenter.h"
#include "viren/ui/FormWidgets.h"

namespace viren {

namespace {

QPushButton* button(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  return b;
}

QTableWidgetItem* cell(const QString& text, double sortValue) {
  auto* it = new QTableWidgetItem(text);
  it->setData(Qt::UserRole, sortValue);
  it->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  it->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
  return it;
}

}  // namespace

FlightOptionsDialog::FlightOptionsDialog(const coverage::FlightOptions& o, QWidget* parent)
    : QDialog(parent) {
  setObjectName("CoverageFlightDialog");
  setWindowTitle(tr("Automatic fly-through coverage"));
  auto* form = new QFormLayout(this);
  auto* note = new QLabel(
      tr("Flies the path without showing it and counts what the endoscope would see; the "
         "result replaces the coverage (Edit > Undo takes it back)."),
      this);
  note->setWordWrap(true);
  form->addRow(note);
  directions_ = new QComboBox(this);
  directions_->setObjectName("FlightDirections");
  directions_->addItem(tr("Forward"), "forward");
  directions_->addItem(tr("Backward"), "backward");
  directions_->addItem(tr("Both"), "both");
  directions_->setCurrentIndex(
      directions_->findData(QString::fromStdString(coverage::directionsName(o.directions))));
  form->addRow(tr("Directions"), directions_);
  fov_ = doubleSpinBox(20, 170, o.fieldOfViewDeg, 5, tr(" deg"));
  fov_->setObjectName("FlightFieldOfView");
  form->addRow(tr("Field of view"), fov_);
  step_ = doubleSpinBox(0.25, 20, o.stepMm, 0.25, tr(" mm"), 2);
  step_->setObjectName("FlightStep");
  step_->setToolTip(tr("One frame every this far along the path (the speed)"));
  form->addRow(tr("Step"), step_);
  size_ = intSpinBox(32, 1024, o.size, tr(" px"));
  size_->setObjectName("FlightSize");
  form->addRow(tr("Frame size"), size_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
}

coverage::FlightOptions FlightOptionsDialog::options() const {
  coverage::FlightOptions o;
  o.directions = coverage::parseDirections(directions_->currentData().toString().toStdString());
  o.fieldOfViewDeg = fov_->value();
  o.stepMm = step_->value();
  o.size = size_->value();
  return o;
}

void askAndRunFlight(CoveragePresenter& presenter, QWidget* parent) {
  coverage::FlightOptions initial;
  initial.criteria = {presenter.criteria().maxAngleDeg, presenter.criteria().maxDistanceMm};
  FlightOptionsDialog dialog(initial, parent);
  if (dialog.exec() != QDialog::Accepted) return;
  coverage::FlightOptions o = dialog.options();
  o.criteria = initial.criteria;
  presenter.runFlight(o);
}

CoveragePane::CoveragePane(CoveragePresenter& presenter, QWidget* parent)
    : QWidget(parent), p_(presenter) {
  setObjectName("CoveragePane");
  // Compact: the pane sits under the overview in the Coverage layout, which must fit a
  // 1366 x 768 screen (tests/gui/test_layout_fit.cpp).
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  layout->setSpacing(4);
  hint_ = new QLabel(this);
  hint_->setObjectName("CoverageHint");
  hint_->setWordWrap(true);
  layout->addWidget(hint_);

  body_ = new QWidget(this);
  auto* body = new QVBoxLayout(body_);
  body->setContentsMargins(0, 0, 0, 0);
  body->setSpacing(4);
  summary_ = new QLabel(body_);
  summary_->setObjectName("CoverageSummary");
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  body->addWidget(summary_);
  auto* row = new QHBoxLayout;
  live_ = new QCheckBox(tr("Live coverage"), body_);
  live_->setObjectName("CoverageLive");
  live_->setToolTip(tr("Count what the endoscopic view shows while you fly"));
  live_->setChecked(p_.live());
  reset_ = button(tr("Reset"), "CoverageReset", body_);
  reset_->setToolTip(tr("Forget what was seen (Edit > Undo takes it back)"));
  flight_ = button(tr("Automatic fly-through..."), "CoverageFlight", body_);
  row->addWidget(live_);
  row->addStretch(1);
  row->addWidget(reset_);
  row->addWidget(flight_);
  body->addLayout(row);

  // When a triangle in view counts as seen: from the next pass on.
  auto* criteria = new QHBoxLayout;
  angle_ = doubleSpinBox(10, 90, p_.criteria().maxAngleDeg, 5, tr(" deg"));
  angle_->setObjectName("CoverageMaxAngle");
  angle_->setToolTip(tr("Largest angle between the wall's normal and the direction to the camera"));
  distance_ = doubleSpinBox(5, 500, p_.criteria().maxDistanceMm, 5, tr(" mm"));
  distance_->setObjectName("CoverageMaxDistance");
  distance_->setToolTip(tr("Farthest distance from the camera at which the wall counts as seen"));
  criteria->addWidget(new QLabel(tr("Seen facing within"), body_));
  criteria->addWidget(angle_);
  criteria->addWidget(new QLabel(tr("nearer than"), body_));
  criteria->addWidget(distance_);
  criteria->addStretch(1);
  body->addLayout(criteria);
  auto applyCriteria = [this] {
    CoverageItem::Criteria c = p_.criteria();
    c.maxAngleDeg = angle_->value();
    c.maxDistanceMm = distance_->value();
    p_.setCriteria(c);
  };
  connect(angle_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, applyCriteria);
  connect(distance_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, applyCriteria);

  auto* patchRow = new QHBoxLayout;
  patchInfo_ = new QLabel(body_);
  patchInfo_->setObjectName("CoveragePatchInfo");
  find_ = button(tr("Find patches"), "CoverageFindPatches", body_);
  find_->setToolTip(tr("List the unseen patches now (they are listed when the flight rests)"));
  minArea_ = doubleSpinBox(0, 10000, 1, 1, tr(" mm²"), 1);
  minArea_->setObjectName("CoverageMinPatchArea");
  minArea_->setToolTip(tr("List the patches of at least this area (0: every patch)"));
  patchRow->addWidget(patchInfo_, 1);
  patchRow->addWidget(new QLabel(tr("from"), body_));
  patchRow->addWidget(minArea_);
  patchRow->addWidget(find_);
  body->addLayout(patchRow);

  connect(minArea_, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
          [this] { fillTable(); });

  table_ = new QTableWidget(0, 4, body_);
  table_->setObjectName("CoveragePatchTable");
  table_->setHorizontalHeaderLabels(
      {tr("#"), tr("Area (mm²)"), tr("View at (mm)"), tr("Reviewed")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  body->addWidget(table_, 1);

  auto* actions = new QHBoxLayout;
  flyThere_ = button(tr("Fly there"), "CoverageFlyThere", body_);
  review_ = button(tr("Mark reviewed"), "CoverageMarkReviewed", body_);
  next_ = button(tr("Next unreviewed"), "CoverageNextUnreviewed", body_);
  actions->addWidget(flyThere_);
  actions->addWidget(review_);
  actions->addWidget(next_);
  body->addLayout(actions);
  layout->addWidget(body_, 1);
  message_ = new QLabel(this);
  message_->setObjectName("CoverageMessage");
  message_->setWordWrap(true);
  message_->hide();
  layout->addWidget(message_);

  connect(live_, &QCheckBox::toggled, this, [this](bool on) { p_.setLive(on); });
  connect(reset_, &QPushButton::clicked, this, [this] { p_.reset(); });
  connect(flight_, &QPushButton::clicked, this, [this] { askAndRunFlight(p_, this); });
  connect(find_, &QPushButton::clicked, this, [this] { p_.computePatches(); });
  connect(flyThere_, &QPushButton::clicked, this, [this] { p_.selectPatch(currentRow()); });
  connect(review_, &QPushButton::clicked, this, [this] { p_.markReviewed(currentRow()); });
  // The next unreviewed patch among those listed (the slivers below the smallest area listed
  // are not offered one by one).
  connect(next_, &QPushButton::clicked, this, [this] {
    const int n = listedCount();
    for (int k = 1; k <= n; ++k) {
      const int i = (p_.selectedPatch() + k + n) % n;
      if (!p_.patches()[static_cast<std::size_t>(i)].reviewed) {
        p_.selectPatch(i);
        return;
      }
    }
  });
  // A click on a row flies there, as a double click on a measurement does.
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (!filling_ && currentRow() != p_.selectedPatch()) p_.selectPatch(currentRow());
    updateButtons();
  });
  connect(&p_, &CoveragePresenter::stateChanged, this, &CoveragePane::updateState);
  connect(&p_, &CoveragePresenter::coverageChanged, this, &CoveragePane::updateSummary);
  connect(&p_, &CoveragePresenter::patchesChanged, this, &CoveragePane::fillTable);
  connect(&p_, &CoveragePresenter::patchesComputingChanged, this, &CoveragePane::updateSummary);
  connect(&p_, &CoveragePresenter::flightRunningChanged, this, &CoveragePane::updateButtons);
  connect(&p_, &CoveragePresenter::selectionChanged, this, [this](int index) {
    filling_ = true;
    if (index < 0)
      table_->clearSelection();
    else
      table_->selectRow(index);
    filling_ = false;
    updateButtons();
  });
  auto show = [this](const QString& m) {
    message_->setText(m);
    message_->setVisible(!m.isEmpty());
  };
  connect(&p_, &CoveragePresenter::failed, this, show);
  connect(&p_, &CoveragePresenter::warning, this, show);
  updateState();
  fillTable();
}

CoveragePane::~CoveragePane() = default;

QObject* CoveragePane::presenterObject() const { return &p_; }

int CoveragePane::currentRow() const {
  const auto rows = table_->selectionModel()->selectedRows();
  return rows.isEmpty() ? -1 : rows.front().row();
}

void CoveragePane::updateState() {
  const QString hint = p_.hint();
  hint_->setText(hint);
  hint_->setVisible(!hint.isEmpty());
  body_->setEnabled(p_.ready());
  live_->setChecked(p_.live());
  // A session's criteria restored show here (setValue to the same value emits nothing).
  angle_->setValue(p_.criteria().maxAngleDeg);
  distance_->setValue(p_.criteria().maxDistanceMm);
  if (p_.ready()) message_->hide();
  updateSummary();
}

void CoveragePane::updateSummary() {
  if (!p_.ready()) {
    summary_->setText(tr("Seen: -"));
  } else {
    const double wall = p_.wallAreaMm2(), seen = p_.seenAreaMm2(), reviewed = p_.reviewedAreaMm2();
    summary_->setText(tr("Seen %1 % of the wall: %2 of %3 mm²; unseen %4 mm² (reviewed %5 "
                         "mm²); %6 frames")
                          .arg(p_.seenPercent(), 0, 'f', 1)
                          .arg(seen, 0, 'f', 0)
                          .arg(wall, 0, 'f', 0)
                          .arg(wall - seen, 0, 'f', 0)
                          .arg(reviewed, 0, 'f', 0)
                          .arg(p_.frames()));
  }
  QString info;
  if (p_.patchesComputing())
    info = tr("Finding the unseen patches...");
  else if (p_.ready())
    info = tr("%n unseen patch(es), %1 listed", nullptr, p_.patchCount()).arg(listedCount()) +
           (p_.patchesStale() ? tr(" (older than the coverage)") : QString());
  patchInfo_->setText(info);
  updateButtons();
}

int CoveragePane::listedCount() const {
  const auto& rows = p_.patches();
  const double minArea = minArea_ ? minArea_->value() : 0;
  int n = 0;
  while (n < static_cast<int>(rows.size()) &&
         rows[static_cast<std::size_t>(n)].patch.areaMm2 >= minArea)
    ++n;
  return n;
}

void CoveragePane::fillTable() {
  filling_ = true;
  const auto& rows = p_.patches();
  const int listed = listedCount();
  table_->setRowCount(listed);
  for (int i = 0; i < listed; ++i) {
    const PatchRow& r = rows[static_cast<std::size_t>(i)];
    table_->setItem(i, 0, cell(QString::number(i + 1), i + 1));
    table_->setItem(i, 1, cell(QString::number(r.patch.areaMm2, 'f', 1), r.patch.areaMm2));
    table_->setItem(i, 2,
                    cell(r.patch.hasView ? QString::number(r.patch.viewArcMm, 'f', 1) : tr("-"),
                         r.patch.viewArcMm));
    auto* reviewed = cell(r.reviewed ? tr("yes") : tr("no"), r.reviewed ? 1 : 0);
    reviewed->setTextAlignment(Qt::AlignCenter);
    table_->setItem(i, 3, reviewed);
  }
  if (p_.selectedPatch() >= 0 && p_.selectedPatch() < listed)
    table_->selectRow(p_.selectedPatch());
  else
    table_->clearSelection();
  filling_ = false;
  updateSummary();
}

void CoveragePane::updateButtons() {
  const int row = currentRow();
  const bool ready = p_.ready();
  const bool valid = ready && row >= 0 && row < p_.patchCount();
  reset_->setEnabled(ready && p_.frames() + p_.seenAreaMm2() + p_.reviewedAreaMm2() > 0);
  flight_->setEnabled(ready && !p_.flightRunning());
  find_->setEnabled(ready);
  flyThere_->setEnabled(valid && p_.patches()[static_cast<std::size_t>(row)].patch.hasView);
  review_->setEnabled(valid && !p_.patches()[static_cast<std::size_t>(row)].reviewed);
  next_->setEnabled(ready && p_.patchCount() > 0);
}

}  // namespace viren
