#include "MeasurementPane.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QColorDialog>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "MarkupsItems.h"
#include "MeasurementPresenter.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/LabelMap.h"
#include "viren/core/NavigationPosition.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/measure/Markups.h"
#include "viren/measure/MeasurementTable.h"
#include "viren/ui/SaveGuard.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {
QPushButton* button(const QString& text, const QString& name, QWidget* parent) {
  auto* b = new QPushButton(text, parent);
  b->setObjectName(name);
  return b;
}
}  // namespace

MeasurementPane::MeasurementPane(UiContext& ui, MeasurementPresenter& presenter, QWidget* parent)
    : QWidget(parent), ui_(ui), presenter_(presenter) {
  setObjectName("MeasurementPane");
  auto* layout = new QVBoxLayout(this);
  table_ = new QTableWidget(0, Count, this);
  table_->setObjectName("MeasurementTable");
  table_->setHorizontalHeaderLabels({tr("Name"), tr("Kind"), tr("Value"), tr("Unit"),
                                     tr("Location (LPS mm)"), tr("Along path (mm)"), tr("Colour"),
                                     tr("Visible"), tr("Locked")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setStretchLastSection(true);
  layout->addWidget(table_, 3);

  auto* row1 = new QHBoxLayout;
  auto* del = button(tr("Delete"), "DeleteMeasurementButton", this);
  auto* copy = button(tr("Copy as text"), "CopyMeasurementsButton", this);
  auto* csv = button(tr("Export CSV..."), "ExportCsvButton", this);
  row1->addWidget(del);
  row1->addWidget(copy);
  row1->addWidget(csv);
  layout->addLayout(row1);
  auto* row2 = new QHBoxLayout;
  auto* imp = button(tr("Import markups..."), "ImportMarkupsButton", this);
  auto* exp = button(tr("Export markups..."), "ExportMarkupsButton", this);
  auto* along = button(tr("Length along path"), "PathLengthButton", this);
  along->setToolTip(tr("A curve along the path between the two selected measurements"));
  row2->addWidget(imp);
  row2->addWidget(exp);
  row2->addWidget(along);
  layout->addLayout(row2);

  statsButton_ = button(tr("Segment statistics"), "SegmentStatisticsButton", this);
  statsButton_->setToolTip(
      tr("Volume, surface area and HU statistics of each label of the active label map"));
  layout->addWidget(statsButton_);
  statsCaption_ = new QLabel(this);
  statsCaption_->setWordWrap(true);
  layout->addWidget(statsCaption_);
  statsTable_ = new QTableWidget(0, 9, this);
  statsTable_->setObjectName("SegmentStatisticsTable");
  statsTable_->setHorizontalHeaderLabels({tr("Label"), tr("Name"), tr("Voxels"), tr("Volume (ml)"),
                                          tr("Surface (mm²)"), tr("Mean HU"), tr("SD"), tr("Min"),
                                          tr("Max")});
  statsTable_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  statsTable_->verticalHeader()->hide();
  statsTable_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  layout->addWidget(statsTable_, 2);

  // Delete in the table removes the selected rows (the slice tools have their own Delete).
  auto* delAction = new QAction(tr("Delete measurement"), table_);
  delAction->setShortcut(QKeySequence::Delete);
  delAction->setShortcutContext(Qt::WidgetShortcut);
  table_->addAction(delAction);
  connect(delAction, &QAction::triggered, this, &MeasurementPane::deleteSelected);
  connect(del, &QPushButton::clicked, this, &MeasurementPane::deleteSelected);
  connect(copy, &QPushButton::clicked, this,
          [this] { QApplication::clipboard()->setText(tableText()); });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export measurements as CSV"),
                                                   QString(), tr("CSV (*.csv)"));
    if (!f.isEmpty()) exportCsv(f);
  });
  connect(imp, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getOpenFileName(this, tr("Import Slicer markups"), QString(),
                                                   tr("Slicer markups (*.mrk.json *.json)"));
    if (!f.isEmpty()) importMarkups(f);
  });
  connect(exp, &QPushButton::clicked, this, [this] {
    const QString f = QFileDialog::getSaveFileName(this, tr("Export Slicer markups"), QString(),
                                                   tr("Slicer markups (*.mrk.json)"));
    if (!f.isEmpty()) exportMarkups(f);
  });
  connect(along, &QPushButton::clicked, this, [this] { addPathLengthBetweenSelected(); });
  connect(statsButton_, &QPushButton::clicked, this, &MeasurementPane::computeSegmentStatistics);

  // Selecting a row selects the measurement (drawn thicker) and brings the crosshair and the
  // endoscope camera to it.
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    if (refreshing_) return;
    const auto ids = selectedIds();
    if (ids.size() != 1) return;
    presenter_.setSelected(ids.front());
    auto m = presenter_.study().itemAs<MeasurementItem>(ids.front());
    const auto loc = m ? measurementLocation(m->data()) : std::optional<Vec3>{};
    if (!loc) return;
    // The endoscope flies to the path point nearest the measurement (NavigationPosition.h: the
    // navigation obeys; without one nothing moves but the crosshair).
    NavigationPosition& camera = ui_.viewer.navigation();
    if (camera.valid()) {
      const double s = presenter_.pathDistanceMm(*loc, camera.pathId());
      if (std::isfinite(s)) camera.requestMove(camera.pathId(), s);
    }
    // After the camera, which the slice views follow: the crosshair is on the measurement.
    ui_.viewer.setCrosshair(*loc);
  });
  connect(table_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* it) {
    if (refreshing_) return;
    const ItemId id = it->data(Qt::UserRole).toULongLong();
    auto m = presenter_.study().itemAs<MeasurementItem>(id);
    if (!m) return;
    try {
      if (it->column() == Name) {
        presenter_.rename(id, it->text());
      } else if (it->column() == Visible || it->column() == Locked) {
        MeasurementData d = m->data();
        const bool on = it->checkState() == Qt::Checked;
        (it->column() == Visible ? d.visible : d.locked) = on;
        const QString what = it->column() == Visible ? (on ? tr("Show %1") : tr("Hide %1"))
                                                     : (on ? tr("Lock %1") : tr("Unlock %1"));
        presenter_.edit(id, d, what.arg(QString::fromStdString(m->name())));
      }
    } catch (const std::exception& e) {
      fail(tr("Measurement"), QString::fromUtf8(e.what()), true);
      // The cell shows the refused change: back to the study's state, after this signal.
      QMetaObject::invokeMethod(this, &MeasurementPane::refresh, Qt::QueuedConnection);
    }
  });
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this](int row, int column) {
    if (column != Colour) return;
    const ItemId id = table_->item(row, Name)->data(Qt::UserRole).toULongLong();
    auto m = presenter_.study().itemAs<MeasurementItem>(id);
    if (!m) return;
    const auto& c = m->data().color;
    const QColor chosen = QColorDialog::getColor(QColor(c[0], c[1], c[2]), this, tr("Colour"));
    if (!chosen.isValid()) return;
    MeasurementData d = m->data();
    d.color = {std::uint8_t(chosen.red()), std::uint8_t(chosen.green()),
               std::uint8_t(chosen.blue())};
    try {
      presenter_.edit(id, d, tr("Colour of %1").arg(QString::fromStdString(m->name())));
    } catch (const std::exception& e) {
      fail(tr("Measurement"), QString::fromUtf8(e.what()), true);
    }
  });
  // Queued: an edit made from a cell's signal must not replace that cell while Qt still uses it.
  connect(&presenter_, &MeasurementPresenter::changed, this, &MeasurementPane::refresh,
          Qt::QueuedConnection);
  connect(&presenter_, &MeasurementPresenter::selectionChanged, this, &MeasurementPane::refresh,
          Qt::QueuedConnection);
  connect(&presenter_.study(), &Study::cleared, this, [this] {
    stats_.clear();
    showStatistics();
  });
  refresh();
  showStatistics();
}

void MeasurementPane::refresh() {
  refreshing_ = true;
  const auto rows = presenter_.rows();
  table_->setRowCount(static_cast<int>(rows.size()));
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const MeasurementRow& m = rows[r];
    const QString along =
        std::isfinite(m.pathDistanceMm) ? QString::number(m.pathDistanceMm, 'f', 1) : QString();
    const QStringList texts = {m.name, m.kind, m.value, m.unit, m.location, along};
    for (int c = 0; c < Count; ++c) {
      auto* it = new QTableWidgetItem(c < texts.size() ? texts[c] : QString());
      it->setData(Qt::UserRole, QVariant::fromValue<qulonglong>(m.id));
      Qt::ItemFlags flags = Qt::ItemIsSelectable | Qt::ItemIsEnabled;
      if (c == Name && !m.locked) flags |= Qt::ItemIsEditable;
      if (c == Visible || c == Locked) {
        flags |= Qt::ItemIsUserCheckable;
        it->setCheckState((c == Visible ? m.visible : m.locked) ? Qt::Checked : Qt::Unchecked);
      }
      if (c == Colour) {
        it->setBackground(m.color);
        it->setToolTip(tr("Double-click to change the colour"));
      }
      it->setFlags(flags);
      table_->setItem(r, c, it);
    }
  }
  table_->clearSelection();
  for (int r = 0; r < static_cast<int>(rows.size()); ++r)
    if (rows[r].id == presenter_.selected()) table_->selectRow(r);
  refreshing_ = false;
}

std::vector<ItemId> MeasurementPane::selectedIds() const {
  std::vector<ItemId> ids;
  for (const QModelIndex& i : table_->selectionModel()->selectedRows())
    ids.push_back(table_->item(i.row(), Name)->data(Qt::UserRole).toULongLong());
  return ids;
}

void MeasurementPane::deleteSelected() {
  try {
    for (ItemId id : selectedIds()) presenter_.remove(id);
  } catch (const std::exception& e) {
    fail(tr("Delete measurement"), QString::fromUtf8(e.what()), true);
  }
}

QString MeasurementPane::fail(const QString& title, const QString& error, bool show) {
  if (show) QMessageBox::warning(this, title, error);
  return error.isEmpty() ? tr("failed") : error;
}

QString MeasurementPane::tableText() const {
  return QString::fromStdString(measure::measurementsCsv(presenter_.measurements()));
}

QString MeasurementPane::exportCsv(const QString& path, bool showErrors) {
  const std::string file = path.toStdString();
  // An output never replaces what the study was read from without the user's yes.
  if (showErrors && !confirmOutputsAgainstStudy(this, presenter_.study(), {file}, tr("Export CSV")))
    return tr("not confirmed");
  if (importedFiles_.contains(QFileInfo(path).absoluteFilePath()))
    return fail(tr("Export CSV"), tr("%1 is a markups file this study read").arg(path), showErrors);
  try {
    writeFileAtomically(file, measure::measurementsCsv(presenter_.measurements()));
  } catch (const std::exception& e) {
    return fail(tr("Export CSV"), QString::fromUtf8(e.what()), showErrors);
  }
  return {};
}

QString MeasurementPane::exportMarkups(const QString& path, bool showErrors) {
  const std::string file = path.toStdString();
  if (showErrors &&
      !confirmOutputsAgainstStudy(this, presenter_.study(), {file}, tr("Export markups")))
    return tr("not confirmed");
  if (importedFiles_.contains(QFileInfo(path).absoluteFilePath()))
    return fail(tr("Export markups"),
                tr("%1 is a markups file this study read: choose another name").arg(path),
                showErrors);
  try {
    // Incomplete measurements cannot be written; markupsJson says which one.
    measure::writeMarkups(file, presenter_.measurements());
  } catch (const std::exception& e) {
    return fail(tr("Export markups"), QString::fromUtf8(e.what()), showErrors);
  }
  return {};
}

QString MeasurementPane::importMarkups(const QString& path, bool showErrors) {
  try {
    const auto read = measure::readMarkups(path.toStdString());
    if (read.empty())
      return fail(tr("Import markups"), tr("%1 holds no measurement").arg(path), showErrors);
    // As File > Open Item reads one: one undo step, the file as the items' provenance.
    addMeasurements(presenter_.study(), read, path.toStdString());
    importedFiles_ << QFileInfo(path).absoluteFilePath();
  } catch (const std::exception& e) {
    return fail(tr("Import markups"), QString::fromUtf8(e.what()), showErrors);
  }
  return {};
}

QString MeasurementPane::addPathLengthBetweenSelected(bool showErrors) {
  const auto ids = selectedIds();
  const QString title = tr("Length along path");
  if (ids.size() != 2) return fail(title, tr("Select two measurements in the table."), showErrors);
  double s[2];
  QString names[2];
  for (int i = 0; i < 2; ++i) {
    auto m = presenter_.study().itemAs<MeasurementItem>(ids[i]);
    std::optional<Vec3> loc;
    if (m) loc = measurementLocation(m->data());
    s[i] = loc ? presenter_.pathDistanceMm(*loc) : std::nan("");
    if (!std::isfinite(s[i]))
      return fail(title, tr("The study has no path (Centerline pane or File > Open Item)."),
                  showErrors);
    names[i] = QString::fromStdString(m->name());
  }
  NamedMeasurement n;
  n.name = tr("Path %1 - %2").arg(names[0], names[1]).toStdString();
  n.data.kind = MeasurementKind::Curve;
  n.data.pointsMm = presenter_.pathBetween(s[0], s[1]);
  n.data.color = {120, 220, 255};
  if (n.data.pointsMm.size() < 2)
    return fail(title, tr("The two measurements are at the same place on the path."), showErrors);
  try {
    const auto added = presenter_.addAll({n}, QString::fromStdString("Add " + n.name));
    if (!added.empty()) presenter_.setSelected(added.front());
  } catch (const std::exception& e) {
    return fail(title, QString::fromUtf8(e.what()), showErrors);
  }
  return {};
}

void MeasurementPane::computeSegmentStatistics() {
  Study& study = presenter_.study();
  std::shared_ptr<LabelMapItem> labels;
  for (const auto& lm : study.itemsOf<LabelMapItem>())
    if (study.belongsToActiveVolume(lm->id())) labels = lm;
  if (!labels) {
    fail(tr("Segment statistics"), tr("The active volume has no label map."), true);
    emit segmentStatisticsFinished(false);
    return;
  }
  // Shared copies: the job works on them even if the items go away meanwhile. The HU
  // statistics need the intensity on the labels' grid; another grid gives volumes and areas.
  std::shared_ptr<const Volume> labelVolume = labels->volume();
  std::shared_ptr<const Volume> intensity;
  if (auto v = study.itemAs<VolumeItem>(study.activeVolume());
      v && v->volume()->geometry().dimensions == labelVolume->geometry().dimensions)
    intensity = v->volume();
  auto result = std::make_shared<std::vector<measure::SegmentStatistics>>();
  auto names = std::make_shared<std::vector<Label>>(labels->labels());
  auto* job =
      new BackgroundJob(tr("Segment statistics"), [labelVolume, intensity, result](Progress& p) {
        *result = measure::segmentStatistics(*labelVolume, intensity.get(), p.range());
      });
  statsButton_->setEnabled(false);
  connect(job, &BackgroundJob::finished, this,
          [this, result, names](bool ok, bool canceled, const QString& error) {
            statsButton_->setEnabled(true);
            if (ok) {
              stats_ = *result;
              showStatistics();
              // Names beside the values: the label table of the map.
              for (int r = 0; r < statsTable_->rowCount(); ++r)
                for (const Label& l : *names)
                  if (l.value == stats_[r].label)
                    statsTable_->setItem(r, 1,
                                         new QTableWidgetItem(QString::fromStdString(l.name)));
            } else if (!canceled) {
              fail(tr("Segment statistics"), error, true);
            }
            emit segmentStatisticsFinished(ok);
          });
  ui_.runJob(job);
}

void MeasurementPane::showStatistics() {
  statsTable_->setRowCount(static_cast<int>(stats_.size()));
  auto num = [](double v, int d) {
    return std::isfinite(v) ? QString::number(v, 'f', d) : QString();
  };
  for (int r = 0; r < static_cast<int>(stats_.size()); ++r) {
    const auto& s = stats_[r];
    const QStringList texts = {QString::number(s.label),
                               QString(),
                               QString::number(s.voxelCount),
                               num(s.volumeMl, 2),
                               num(s.surfaceAreaMm2, 0),
                               s.hasIntensity ? num(s.mean, 1) : QString(),
                               s.hasIntensity ? num(s.sd, 1) : QString(),
                               s.hasIntensity ? num(s.min, 0) : QString(),
                               s.hasIntensity ? num(s.max, 0) : QString()};
    for (int c = 0; c < texts.size(); ++c)
      statsTable_->setItem(r, c, new QTableWidgetItem(texts[c]));
  }
  statsCaption_->setText(stats_.empty() ? tr("No segment statistics computed yet.")
                                        : tr("%1 labels").arg(stats_.size()));
}

}  // namespace viren
