#include "SegmentationPane.h"

#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPointer>
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>

#include "LabelMapLoader.h"
#include "SegmentationPresenter.h"
#include "SegmentationViewModel.h"
#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/seg/Interpolation.h"
#include "viren/seg/LabelMapIO.h"
#include "viren/seg/Morphology.h"
#include "viren/seg/SegmentParameters.h"
#include "viren/seg/SegmentPresets.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/SaveGuard.h"

namespace viren {

namespace {

/// A spin box with the limits, default, step, decimals, unit and help of a parameter of the
/// segmentation table (the CLI checks the same range).
QDoubleSpinBox* parameterSpinBox(const NumericParameter& p, const char* objectName) {
  auto* b = doubleSpinBox(p.min, p.max, p.defaultValue, p.step,
                          *p.unit ? QStringLiteral(" ") + p.unit : QString(), p.decimals);
  b->setObjectName(objectName);
  b->setToolTip(QString::fromUtf8(p.help));
  return b;
}

}  // namespace

// The pane is a view of the presenter: the work (growing, the mask jobs, the undo steps) happens
// in SegmentationPresenter, which outlives the pane; every widget here has the pane as its Qt
// parent, directly or through a layout, and is deleted with it.
SegmentationPane::SegmentationPane(SegmentationPresenter& presenter, QWidget* parent)
    : QWidget(parent), s_(presenter) {
  setObjectName("SegmentationPane");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  status_ = new QLabel(this);
  status_->setObjectName("SegmentationStatus");
  status_->setWordWrap(true);
  layout->addWidget(status_);
  layout->addWidget(buildLabelBox());
  layout->addWidget(buildGrowBox());
  layout->addWidget(buildCleanUpBox());
  layout->addWidget(buildEditBox());
  auto* files = new QHBoxLayout;
  save_ = new QPushButton(tr("Save label map..."));
  load_ = new QPushButton(tr("Load label map..."));
  load_->setObjectName("LoadLabelMapButton");
  files->addWidget(save_);
  files->addWidget(load_);
  layout->addLayout(files);
  layout->addStretch(1);

  // changed covers the study's items and the active volume: one refresh for all.
  connect(&s_, &SegmentationPresenter::changed, this, &SegmentationPane::refresh);
  // Not modal for the event loop would be better, but these follow a user's click and nothing
  // runs behind them (a refused job is said in the status bar, not here).
  connect(&s_, &SegmentationPresenter::failed, this,
          [this](const QString& title, const QString& message) {
            QMessageBox::critical(this, title, message);
          });
  connectLabelEditing();
  connectOperations();
  syncPreset();  // the table's default range is the lung airway preset
  refresh();
}

QWidget* SegmentationPane::buildLabelBox() {
  auto* labelBox = new QGroupBox(tr("Label"), this);
  auto* lf = new QFormLayout(labelBox);
  labelValue_ = new QSpinBox;
  // Label values are the uint8 voxel values of the label map; 0 is the background.
  labelValue_->setRange(1, 255);
  labelName_ = new QLineEdit(tr("Lumen"));
  colorButton_ = new QPushButton(tr("Colour..."));
  opacity_ = new QSlider(Qt::Horizontal);
  opacity_->setRange(0, 100);
  // Percent: enough to see the label and the anatomy under it at the same time.
  opacity_->setValue(45);
  lf->addRow(tr("Value"), labelValue_);
  lf->addRow(tr("Name"), labelName_);
  lf->addRow(tr("Colour"), colorButton_);
  lf->addRow(tr("Opacity"), opacity_);
  return labelBox;
}

QWidget* SegmentationPane::buildGrowBox() {
  auto* growBox = new QGroupBox(tr("Region growing from seeds"), this);
  auto* gf = new QFormLayout(growBox);
  seedCount_ = new QLabel;
  clearSeeds_ = new QPushButton(tr("Clear seeds"));
  auto* seedRow = new QHBoxLayout;
  seedRow->addWidget(seedCount_, 1);
  seedRow->addWidget(clearSeeds_);
  gf->addRow(tr("Seeds"), seedRow);
  // Limits, defaults and help from the table `viren-cli segment` checks (SegmentParameters.h).
  lower_ = parameterSpinBox(seg::kLower, "SegmentLower");
  upper_ = parameterSpinBox(seg::kUpper, "SegmentUpper");
  // Ranges per task; editing Lower or Upper to another range shows Custom (syncPreset).
  preset_ = new QComboBox;
  preset_->setObjectName("SegmentPreset");
  for (const seg::ThresholdPreset& p : seg::thresholdPresets()) {
    preset_->addItem(tr("%1: %2..%3 HU").arg(tr(p.name)).arg(p.lower).arg(p.upper), QString(p.id));
    preset_->setItemData(preset_->count() - 1, tr(p.help), Qt::ToolTipRole);
  }
  preset_->addItem(tr("Custom"), QString());
  gf->addRow(tr("Preset"), preset_);
  gf->addRow(tr("Lower"), lower_);
  gf->addRow(tr("Upper"), upper_);
  preview_ = new QCheckBox(tr("Show threshold range live"));
  gf->addRow(preview_);
  // With the automatic range, Lower and Upper are ignored: the range comes from the statistics
  // around the seeds, widened by the multiplier.
  autoRange_ = new QCheckBox(tr("Automatic range from the seeds (confidence connected)"));
  autoRange_->setObjectName("SegmentAutoRange");
  multiplier_ = parameterSpinBox(seg::kMultiplier, "SegmentMultiplier");
  gf->addRow(autoRange_);
  gf->addRow(tr("Multiplier"), multiplier_);
  autoRangeUsed_ = new QLabel;
  autoRangeUsed_->setObjectName("AutoRangeUsed");
  autoRangeUsed_->setWordWrap(true);
  autoRangeUsed_->setToolTip(
      tr("The range the last automatic growing used: mean +- multiplier x "
         "SD of the region, widened to the seeds' values"));
  autoRangeUsed_->hide();  // until an automatic growing has run
  gf->addRow(autoRangeUsed_);
  connectivity_ = new QComboBox;
  connectivity_->addItems({tr("6 (faces)"), tr("26 (faces, edges, corners)")});
  gf->addRow(tr("Connectivity"), connectivity_);
  maxDistance_ = parameterSpinBox(seg::kMaxDistanceMm, "SegmentMaxDistance");
  // 0 mm (the minimum) means no leak guard.
  maxDistance_->setSpecialValueText(tr("off"));
  gf->addRow(tr("Max distance"), maxDistance_);
  fillHoles_ = new QCheckBox(tr("Fill holes after growing"));
  gf->addRow(fillHoles_);
  growButton_ = new QPushButton(tr("Grow"));
  growButton_->setObjectName("GrowButton");
  thresholdButton_ = new QPushButton(tr("Threshold whole volume"));
  auto* growRow = new QHBoxLayout;
  growRow->addWidget(growButton_);
  growRow->addWidget(thresholdButton_);
  gf->addRow(growRow);
  return growBox;
}

QWidget* SegmentationPane::buildCleanUpBox() {
  auto* morphBox = new QGroupBox(tr("Clean up"), this);
  auto* mf = new QFormLayout(morphBox);
  // Radii and volumes in world units (mm, mm^3), not voxels, so a setting means the same on a fine
  // and on a coarse scan.
  radius_ = doubleSpinBox(0.1, 50, 2, 0.5, " mm", 1);
  islands_ = doubleSpinBox(0, 1e6, 100, 10, " mm\u00b3");
  fill_ = new QPushButton(tr("Fill holes"));
  open_ = new QPushButton(tr("Open"));
  close_ = new QPushButton(tr("Close"));
  largest_ = new QPushButton(tr("Keep largest"));
  islandsButton_ = new QPushButton(tr("Remove islands"));
  interpolate_ = new QPushButton(tr("Interpolate slices"));
  auto* row1 = new QHBoxLayout;
  row1->addWidget(fill_);
  row1->addWidget(largest_);
  row1->addWidget(interpolate_);
  mf->addRow(row1);
  auto* row2 = new QHBoxLayout;
  row2->addWidget(radius_);
  row2->addWidget(open_);
  row2->addWidget(close_);
  mf->addRow(tr("Radius"), row2);
  auto* row3 = new QHBoxLayout;
  row3->addWidget(islands_);
  row3->addWidget(islandsButton_);
  mf->addRow(tr("Smaller than"), row3);
  return morphBox;
}

QWidget* SegmentationPane::buildEditBox() {
  auto* editBox = new QGroupBox(tr("Manual editing (Tools tool bar)"), this);
  auto* ef = new QFormLayout(editBox);
  brush_ = doubleSpinBox(0.2, 100, 3, 0.5, " mm", 1);
  ef->addRow(tr("Brush radius"), brush_);
  return editBox;
}

// Name and colour are label table entries of the label map, not voxels: edited in place and
// announced with notifyItemChanged (so the slice views recolour), without an undo step.
// labelMap(true) creates the label map for the active volume when there is none yet.
void SegmentationPane::updateLabelEntry(const QString& name, const QColor* color) {
  auto lm = s_.labelMap(true);
  if (!lm) return;
  bool found = false;
  for (Label& l : lm->labels())
    if (l.value == s_.currentLabel()) {
      l.name = name.toStdString();
      if (color)
        l.color = {std::uint8_t(color->red()), std::uint8_t(color->green()),
                   std::uint8_t(color->blue())};
      found = true;
    }
  if (!found) {
    Label l{s_.currentLabel(), name.toStdString()};
    if (color)
      l.color = {std::uint8_t(color->red()), std::uint8_t(color->green()),
                 std::uint8_t(color->blue())};
    lm->labels().push_back(l);
  }
  s_.study().notifyItemChanged(lm->id());
}

void SegmentationPane::connectLabelEditing() {
  // The value decides which label the next grow or edit writes; refresh shows its name and colour.
  connect(labelValue_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
    s_.setCurrentLabel(static_cast<std::uint8_t>(v));
    refresh();
  });
  connect(labelName_, &QLineEdit::editingFinished, this,
          [this] { updateLabelEntry(labelName_->text(), nullptr); });
  connect(colorButton_, &QPushButton::clicked, this, [this] {
    if (!s_.labelMap(true)) return;
    const QColor c = QColorDialog::getColor(Qt::yellow, this, tr("Label colour"));
    if (c.isValid()) updateLabelEntry(labelName_->text(), &c);
  });
  // Opacity is a display setting: labelMap(false) does not create a label map just for it.
  connect(opacity_, &QSlider::valueChanged, this, [this](int v) {
    if (auto lm = s_.labelMap(false)) {
      lm->setOpacity(v / 100.0);
      s_.view().labelsChanged();
    }
  });
  // Setting an empty list (rather than removing the item) is one undoable step like any seed edit.
  connect(clearSeeds_, &QPushButton::clicked, this,
          [this] { s_.setSeedPoints({}, "Clear seeds"); });
  connect(brush_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double r) { s_.setBrushRadiusMm(r); });
  for (QDoubleSpinBox* b : {lower_, upper_}) {
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            &SegmentationPane::updatePreview);
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            &SegmentationPane::syncPreset);
  }
  // Custom keeps the range as it is; a preset sets it.
  connect(preset_, qOverload<int>(&QComboBox::activated), this,
          [this](int i) { selectPreset(preset_->itemData(i).toString()); });
  connect(&s_, &SegmentationPresenter::automaticRangeUsed, this,
          [this](double lo, double hi, double mean, double sd) {
            autoRangeUsed_->setText(tr("Automatic range used: %1..%2 HU (mean %3, SD %4)")
                                        .arg(lo, 0, 'f', 0)
                                        .arg(hi, 0, 'f', 0)
                                        .arg(mean, 0, 'f', 0)
                                        .arg(sd, 0, 'f', 1));
            autoRangeUsed_->show();
          });
  // The preview follows the spin boxes live, so the range can be tuned on the slices before
  // growing.
  connect(preview_, &QCheckBox::toggled, this, &SegmentationPane::updatePreview);
  connect(save_, &QPushButton::clicked, this, &SegmentationPane::saveLabelMap);
  connect(load_, &QPushButton::clicked, this, &SegmentationPane::loadLabelMap);
}

void SegmentationPane::connectOperations() {
  connect(growButton_, &QPushButton::clicked, this, &SegmentationPane::grow);
  // Each operation reads the pane's values when clicked and runs on a copy of the label's mask.
  connect(thresholdButton_, &QPushButton::clicked, this, [this] {
    const double lo = lower_->value(), hi = upper_->value();
    s_.runMaskJob(tr("Threshold"), [lo, hi](const Volume& image, const Volume&, Progress& p) {
      p.setBusy("thresholding");  // one pass without a fraction: a busy bar
      return seg::threshold(image, lo, hi);
    });
  });
  // 6-connected background: a cavity that touches the outside only diagonally is still filled.
  connect(fill_, &QPushButton::clicked, this, [this] {
    s_.runMaskJob(tr("Fill holes"), [](const Volume&, const Volume& m, Progress& p) {
      return seg::fillHoles(m, 6, p.range());
    });
  });
  // Component operations use the connectivity chosen for growing, so they agree with what the grow
  // considered connected.
  connect(largest_, &QPushButton::clicked, this, [this] {
    const int conn = connectivity_->currentIndex() == 0 ? 6 : 26;
    s_.runMaskJob(tr("Keep largest component"),
                  [conn](const Volume&, const Volume& m, Progress& p) {
                    return seg::keepLargestComponent(m, conn, p.range());
                  });
  });
  connect(open_, &QPushButton::clicked, this, [this] {
    const double r = radius_->value();
    s_.runMaskJob(tr("Open"), [r](const Volume&, const Volume& m, Progress& p) {
      return seg::open(m, r, p.range());
    });
  });
  connect(close_, &QPushButton::clicked, this, [this] {
    const double r = radius_->value();
    s_.runMaskJob(tr("Close"), [r](const Volume&, const Volume& m, Progress& p) {
      return seg::close(m, r, p.range());
    });
  });
  connect(islandsButton_, &QPushButton::clicked, this, [this] {
    const double mm3 = islands_->value();
    const int conn = connectivity_->currentIndex() == 0 ? 6 : 26;
    s_.runMaskJob(tr("Remove islands"), [mm3, conn](const Volume&, const Volume& m, Progress& p) {
      return seg::removeIslandsSmallerThan(m, mm3, conn, p.range());
    });
  });
  // The mask job gets a const mask; the interpolation works in place, so on a clone.
  connect(interpolate_, &QPushButton::clicked, this, [this] {
    s_.runMaskJob(tr("Interpolate slices"), [](const Volume&, const Volume& m, Progress& p) {
      Volume out = m.clone();
      seg::interpolateSlices(out, 1, 2, p.range());
      return out;
    });
  });
}

void SegmentationPane::refresh() {
  // Lookups only (false: nothing is created), so refreshing never adds items to the study.
  auto vol = s_.activeVolume();
  auto seeds = s_.seeds(false);
  auto lm = s_.labelMap(false);
  const std::size_t n = seeds ? seeds->points().size() : 0;
  seedCount_->setText(tr("%n seed(s)", nullptr, static_cast<int>(n)));
  if (!vol) {
    status_->setText(tr("Open a volume to segment it."));
  } else if (!lm) {
    status_->setText(tr("Segmenting %1. Place seeds with Tools > Seeds, then Grow.")
                         .arg(QString::fromStdString(vol->name())));
  } else {
    // "mask": the label's voxels as drawn, not the lumen the centerline prepares from them.
    status_->setText(tr("%1: label %2 has %3 voxels, mask %4 ml")
                         .arg(QString::fromStdString(lm->name()))
                         .arg(s_.currentLabel())
                         .arg(s_.currentLabelVoxels())
                         .arg(s_.currentLabelMl(), 0, 'f', 1));
    // A label value without a table entry keeps whatever name and colour the widgets show.
    if (const Label* l = lm->label(s_.currentLabel())) {
      labelName_->setText(QString::fromStdString(l->name));
      colorButton_->setStyleSheet(QString("background-color: rgb(%1,%2,%3)")
                                      .arg(l->color[0])
                                      .arg(l->color[1])
                                      .arg(l->color[2]));
    }
  }
}

void SegmentationPane::selectPreset(const QString& id) {
  if (const seg::ThresholdPreset* p = seg::presetById(id.toStdString())) {
    lower_->setValue(p->lower);
    upper_->setValue(p->upper);
  }
  syncPreset();
  // Custom chosen by hand stays Custom, even on a preset's range, until the range is edited.
  if (id.isEmpty()) preset_->setCurrentIndex(preset_->count() - 1);
}

void SegmentationPane::syncPreset() {
  const seg::ThresholdPreset* p = seg::presetForRange(lower_->value(), upper_->value());
  const int i = preset_->findData(p ? QString(p->id) : QString());
  preset_->setCurrentIndex(i);
  preset_->setToolTip(preset_->itemData(i, Qt::ToolTipRole).toString());
}

void SegmentationPane::updatePreview() {
  s_.view().setThresholdPreview(preview_->isChecked(), lower_->value(), upper_->value());
}

// The settings are read when Grow is clicked; the presenter copies them into its job, so
// changing the widgets while it runs does not affect it.
void SegmentationPane::grow() {
  GrowSettings g;
  g.lower = lower_->value();
  g.upper = upper_->value();
  g.connectivity = connectivity_->currentIndex() == 0 ? 6 : 26;
  g.maxDistanceMm = maxDistance_->value();
  g.fillHoles = fillHoles_->isChecked();
  g.automatic = autoRange_->isChecked();
  g.multiplier = multiplier_->value();
  s_.grow(g);
}

void SegmentationPane::saveLabelMap() {
  auto lm = s_.labelMap(false);
  if (!lm) {
    QMessageBox::information(this, tr("Save label map"), tr("There is no label map yet."));
    return;
  }
  // .seg.nrrd by default: the label names and colours travel in the header (LabelMapIO.h).
  const QString path = QFileDialog::getSaveFileName(
      this, tr("Save label map"), QString::fromStdString(lm->name()) + ".seg.nrrd",
      tr("Segmentation (*.seg.nrrd *.nrrd);;NIfTI (*.nii.gz *.nii)"));
  if (path.isEmpty()) return;
  if (!confirmOutputsAgainstStudy(this, s_.study(), seg::labelMapOutputFiles(path.toStdString()),
                                  tr("Save label map")))
    return;
  try {
    std::vector<seg::LabelInfo> infos;
    for (const Label& l : lm->labels())
      // LabelMapIO takes colours as 0..1 doubles; the label map stores 0..255 bytes.
      infos.push_back(
          {l.value, l.name, {l.color[0] / 255.0, l.color[1] / 255.0, l.color[2] / 255.0}});
    seg::saveLabelMap(*lm->volume(), infos, path.toStdString());
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Save label map"), QString::fromUtf8(e.what()));
  }
}

void SegmentationPane::loadLabelMap() {
  if (!s_.activeVolume()) return;
  const QString path = QFileDialog::getOpenFileName(this, tr("Load label map"), QString(),
                                                    tr("Label maps (*.nrrd *.nii *.nii.gz)"));
  if (!path.isEmpty()) loadLabelMapFrom(path, false);
}

void SegmentationPane::loadLabelMapFrom(const QString& path, bool allowExternalData) {
  ReadOptions options;
  options.allowExternalData = allowExternalData;
  // The load runs in the background and its callback may come after the pane has been closed:
  // QPointer becomes null then, and the callback does nothing.
  QPointer<SegmentationPane> self(this);
  // The same loader as `viren --labelmap` (the module registers it): in the background,
  // undoable.
  loadLabelMapFile(
      s_.study(), [this](BackgroundJob* job) { s_.view().runJob(job); }, path, options,
      [self, path](const LabelMapLoadResult& r) {
        // A successful load needs nothing from the pane: the loader adds the label map to the
        // study.
        if (!self || r.ok || r.canceled) return;
        if (!r.externalDataFile.isEmpty()) {
          // The header names a data file outside its folder: read it only if the user says so.
          if (QMessageBox::warning(self, tr("Data file outside the folder"),
                                   tr("%1 reads its voxels from\n\n%2\n\nwhich lies outside the "
                                      "header's folder. Read it?")
                                       .arg(QFileInfo(path).fileName(), r.externalDataFile),
                                   QMessageBox::Yes | QMessageBox::No,
                                   QMessageBox::No) == QMessageBox::Yes)
            self->loadLabelMapFrom(path, true);
          return;
        }
        QMessageBox::critical(self, tr("Load label map"), r.error);
      });
}

}  // namespace viren
