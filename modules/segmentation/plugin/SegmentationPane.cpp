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
#include <QPushButton>
#include <QSlider>
#include <QSpinBox>
#include <QVBoxLayout>

#include "SegmentationSession.h"
#include "logic/Interpolation.h"
#include "logic/LabelMapIO.h"
#include "logic/Morphology.h"
#include "logic/RegionGrower.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/SaveGuard.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

SegmentationPane::SegmentationPane(SegmentationSession& session, QWidget* parent)
    : QWidget(parent), s_(session) {
  setObjectName("SegmentationPane");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  layout->addWidget(status_);

  // Label.
  auto* labelBox = new QGroupBox(tr("Label"), this);
  auto* lf = new QFormLayout(labelBox);
  labelValue_ = new QSpinBox;
  labelValue_->setRange(1, 255);
  labelName_ = new QLineEdit(tr("Lumen"));
  colorButton_ = new QPushButton(tr("Colour..."));
  opacity_ = new QSlider(Qt::Horizontal);
  opacity_->setRange(0, 100);
  opacity_->setValue(45);
  lf->addRow(tr("Value"), labelValue_);
  lf->addRow(tr("Name"), labelName_);
  lf->addRow(tr("Colour"), colorButton_);
  lf->addRow(tr("Opacity"), opacity_);
  layout->addWidget(labelBox);

  // Region growing.
  auto* growBox = new QGroupBox(tr("Region growing from seeds"), this);
  auto* gf = new QFormLayout(growBox);
  seedCount_ = new QLabel;
  auto* clearSeeds = new QPushButton(tr("Clear seeds"));
  auto* seedRow = new QHBoxLayout;
  seedRow->addWidget(seedCount_, 1);
  seedRow->addWidget(clearSeeds);
  gf->addRow(tr("Seeds"), seedRow);
  lower_ = doubleSpinBox(-3000, 5000, -1100, 10, " HU");
  upper_ = doubleSpinBox(-3000, 5000, -930, 10, " HU");
  gf->addRow(tr("Lower"), lower_);
  gf->addRow(tr("Upper"), upper_);
  preview_ = new QCheckBox(tr("Show threshold range live"));
  gf->addRow(preview_);
  autoRange_ = new QCheckBox(tr("Automatic range from the seeds (confidence connected)"));
  multiplier_ = doubleSpinBox(0.5, 10, 2.5, 0.1, " x SD", 1);
  gf->addRow(autoRange_);
  gf->addRow(tr("Multiplier"), multiplier_);
  connectivity_ = new QComboBox;
  connectivity_->addItems({tr("6 (faces)"), tr("26 (faces, edges, corners)")});
  gf->addRow(tr("Connectivity"), connectivity_);
  maxDistance_ = doubleSpinBox(0, 2000, 0, 5, " mm");
  maxDistance_->setSpecialValueText(tr("off"));
  maxDistance_->setToolTip(tr("Leak guard: nothing farther than this from a seed is grown"));
  gf->addRow(tr("Max distance"), maxDistance_);
  fillHoles_ = new QCheckBox(tr("Fill holes after growing"));
  gf->addRow(fillHoles_);
  auto* growButton = new QPushButton(tr("Grow"));
  growButton->setObjectName("GrowButton");
  auto* thresholdButton = new QPushButton(tr("Threshold whole volume"));
  auto* growRow = new QHBoxLayout;
  growRow->addWidget(growButton);
  growRow->addWidget(thresholdButton);
  gf->addRow(growRow);
  layout->addWidget(growBox);

  // Morphology.
  auto* morphBox = new QGroupBox(tr("Clean up"), this);
  auto* mf = new QFormLayout(morphBox);
  radius_ = doubleSpinBox(0.1, 50, 2, 0.5, " mm", 1);
  islands_ = doubleSpinBox(0, 1e6, 100, 10, " mm\u00b3");
  auto* fill = new QPushButton(tr("Fill holes"));
  auto* open = new QPushButton(tr("Open"));
  auto* closeB = new QPushButton(tr("Close"));
  auto* largest = new QPushButton(tr("Keep largest"));
  auto* islandsB = new QPushButton(tr("Remove islands"));
  auto* interp = new QPushButton(tr("Interpolate slices"));
  auto* row1 = new QHBoxLayout;
  row1->addWidget(fill);
  row1->addWidget(largest);
  row1->addWidget(interp);
  mf->addRow(row1);
  auto* row2 = new QHBoxLayout;
  row2->addWidget(radius_);
  row2->addWidget(open);
  row2->addWidget(closeB);
  mf->addRow(tr("Radius"), row2);
  auto* row3 = new QHBoxLayout;
  row3->addWidget(islands_);
  row3->addWidget(islandsB);
  mf->addRow(tr("Smaller than"), row3);
  layout->addWidget(morphBox);

  // Manual editing.
  auto* editBox = new QGroupBox(tr("Manual editing (Tools menu)"), this);
  auto* ef = new QFormLayout(editBox);
  brush_ = doubleSpinBox(0.2, 100, 3, 0.5, " mm", 1);
  ef->addRow(tr("Brush radius"), brush_);
  layout->addWidget(editBox);

  auto* files = new QHBoxLayout;
  auto* save = new QPushButton(tr("Save label map..."));
  auto* load = new QPushButton(tr("Load label map..."));
  files->addWidget(save);
  files->addWidget(load);
  layout->addLayout(files);
  layout->addStretch(1);

  connect(&s_, &SegmentationSession::changed, this, &SegmentationPane::refresh);
  connect(labelValue_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
    s_.setCurrentLabel(static_cast<std::uint8_t>(v));
    refresh();
  });
  connect(labelName_, &QLineEdit::editingFinished, this, [this] {
    auto lm = s_.labelMap(true);
    if (!lm) return;
    bool found = false;
    for (Label& l : lm->labels())
      if (l.value == s_.currentLabel()) {
        l.name = labelName_->text().toStdString();
        found = true;
      }
    if (!found) lm->labels().push_back({s_.currentLabel(), labelName_->text().toStdString()});
    s_.study().notifyItemChanged(lm->id());
  });
  connect(colorButton_, &QPushButton::clicked, this, [this] {
    auto lm = s_.labelMap(true);
    if (!lm) return;
    const QColor c = QColorDialog::getColor(Qt::yellow, this, tr("Label colour"));
    if (!c.isValid()) return;
    bool found = false;
    for (Label& l : lm->labels())
      if (l.value == s_.currentLabel()) {
        l.color = {std::uint8_t(c.red()), std::uint8_t(c.green()), std::uint8_t(c.blue())};
        found = true;
      }
    if (!found)
      lm->labels().push_back(
          {s_.currentLabel(),
           labelName_->text().toStdString(),
           {std::uint8_t(c.red()), std::uint8_t(c.green()), std::uint8_t(c.blue())}});
    s_.study().notifyItemChanged(lm->id());
  });
  connect(opacity_, &QSlider::valueChanged, this, [this](int v) {
    if (auto lm = s_.labelMap(false)) {
      lm->setOpacity(v / 100.0);
      s_.viewer().labelsChanged();
    }
  });
  connect(clearSeeds, &QPushButton::clicked, this, [this] { s_.setSeedPoints({}, "Clear seeds"); });
  connect(brush_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double r) { s_.setBrushRadiusMm(r); });
  for (QDoubleSpinBox* b : {lower_, upper_})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            &SegmentationPane::updatePreview);
  connect(preview_, &QCheckBox::toggled, this, &SegmentationPane::updatePreview);
  connect(growButton, &QPushButton::clicked, this, &SegmentationPane::grow);
  connect(thresholdButton, &QPushButton::clicked, this, [this] {
    const double lo = lower_->value(), hi = upper_->value();
    runMaskJob(tr("Threshold"), [lo, hi](const Volume& image, const Volume&, Progress& p) {
      p.setBusy("thresholding");  // one pass without a fraction: a busy bar
      return seg::threshold(image, lo, hi);
    });
  });
  connect(fill, &QPushButton::clicked, this, [this] {
    runMaskJob(tr("Fill holes"), [](const Volume&, const Volume& m, Progress& p) {
      return seg::fillHoles(m, 6, p.range());
    });
  });
  connect(largest, &QPushButton::clicked, this, [this] {
    const int conn = connectivity_->currentIndex() == 0 ? 6 : 26;
    runMaskJob(tr("Keep largest component"), [conn](const Volume&, const Volume& m, Progress& p) {
      return seg::keepLargestComponent(m, conn, p.range());
    });
  });
  connect(open, &QPushButton::clicked, this, [this] {
    const double r = radius_->value();
    runMaskJob(tr("Open"), [r](const Volume&, const Volume& m, Progress& p) {
      return seg::open(m, r, p.range());
    });
  });
  connect(closeB, &QPushButton::clicked, this, [this] {
    const double r = radius_->value();
    runMaskJob(tr("Close"), [r](const Volume&, const Volume& m, Progress& p) {
      return seg::close(m, r, p.range());
    });
  });
  connect(islandsB, &QPushButton::clicked, this, [this] {
    const double mm3 = islands_->value();
    const int conn = connectivity_->currentIndex() == 0 ? 6 : 26;
    runMaskJob(tr("Remove islands"), [mm3, conn](const Volume&, const Volume& m, Progress& p) {
      return seg::removeIslandsSmallerThan(m, mm3, conn, p.range());
    });
  });
  connect(interp, &QPushButton::clicked, this, [this] {
    runMaskJob(tr("Interpolate slices"), [](const Volume&, const Volume& m, Progress& p) {
      Volume out = m.clone();
      seg::interpolateSlices(out, 1, 2, p.range());
      return out;
    });
  });
  connect(save, &QPushButton::clicked, this, &SegmentationPane::saveLabelMap);
  connect(load, &QPushButton::clicked, this, &SegmentationPane::loadLabelMap);
  refresh();
}

void SegmentationPane::refresh() {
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
    std::int64_t count = 0;
    const std::uint8_t* p = lm->voxels();
    const std::int64_t total = lm->volume()->geometry().voxelCount();
    for (std::int64_t i = 0; i < total; ++i) count += p[i] == s_.currentLabel();
    const auto& sp = lm->volume()->geometry().spacing;
    status_->setText(tr("%1: label %2 has %3 voxels, %4 ml")
                         .arg(QString::fromStdString(lm->name()))
                         .arg(s_.currentLabel())
                         .arg(count)
                         .arg(count * sp[0] * sp[1] * sp[2] / 1000.0, 0, 'f', 2));
    if (const Label* l = lm->label(s_.currentLabel())) {
      labelName_->setText(QString::fromStdString(l->name));
      colorButton_->setStyleSheet(QString("background-color: rgb(%1,%2,%3)")
                                      .arg(l->color[0])
                                      .arg(l->color[1])
                                      .arg(l->color[2]));
    }
  }
}

void SegmentationPane::updatePreview() {
  s_.viewer().setThresholdPreview(preview_->isChecked(), lower_->value(), upper_->value());
}

void SegmentationPane::grow() {
  auto vol = s_.activeVolume();
  auto seeds = s_.seeds(false);
  if (!vol || !seeds || seeds->points().empty()) {
    QMessageBox::information(this, tr("Grow"),
                             tr("Place at least one seed first (Tools > Seeds)."));
    return;
  }
  const std::vector<Vec3> pts = seeds->points();
  seg::GrowOptions o;
  o.lower = lower_->value();
  o.upper = upper_->value();
  o.connectivity = connectivity_->currentIndex() == 0 ? 6 : 26;
  o.maxDistanceMm = maxDistance_->value();
  o.fillHoles = fillHoles_->isChecked();
  const bool automatic = autoRange_->isChecked();
  const double mult = multiplier_->value();
  auto range = std::make_shared<std::pair<double, double>>(o.lower, o.upper);
  runMaskJob(tr("Region growing"), [=](const Volume& image, const Volume&, Progress& p) {
    if (automatic) {
      // The hole filling after the growing has its own share of the bar (it ran at 100 %).
      auto r = seg::growConfidenceConnected(image, pts, mult, 4, 1, o.connectivity, o.maxDistanceMm,
                                            o.fillHoles ? p.range(0, 0.8) : p.range());
      if (o.fillHoles) {
        p.setMessage("filling holes");
        r.mask = seg::fillHoles(r.mask, 6, p.range(0.8, 1));
      }
      *range = {r.lower, r.upper};
      return std::move(r.mask);
    }
    return seg::growConnectedThreshold(image, pts, o, p.range());
  });
}

void SegmentationPane::runMaskJob(
    const QString& title, std::function<Volume(const Volume&, const Volume&, Progress&)> op) {
  auto vol = s_.activeVolume();
  if (!vol) return;
  std::shared_ptr<const Volume> image = vol->volume();
  auto mask = std::make_shared<Volume>(s_.currentMask());
  auto result = std::make_shared<Volume>();
  auto* job = new BackgroundJob(
      title, [image, mask, result, op](Progress& p) { *result = op(*image, *mask, p); });
  connect(job, &BackgroundJob::finished, this,
          [this, title, result](bool ok, bool canceled, const QString& error) {
            if (ok) {
              try {
                s_.commitMask(*result, title.toStdString());
              } catch (const std::exception& e) {
                QMessageBox::critical(this, title, QString::fromUtf8(e.what()));
              }
            } else if (!canceled) {
              QMessageBox::critical(this, title, error);
            }
          });
  s_.ui().runJob(job);
}

void SegmentationPane::saveLabelMap() {
  auto lm = s_.labelMap(false);
  if (!lm) {
    QMessageBox::information(this, tr("Save label map"), tr("There is no label map yet."));
    return;
  }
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
      infos.push_back(
          {l.value, l.name, {l.color[0] / 255.0, l.color[1] / 255.0, l.color[2] / 255.0}});
    seg::saveLabelMap(*lm->volume(), infos, path.toStdString());
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Save label map"), QString::fromUtf8(e.what()));
  }
}

void SegmentationPane::loadLabelMap() {
  auto vol = s_.activeVolume();
  if (!vol) return;
  const QString path = QFileDialog::getOpenFileName(this, tr("Load label map"), QString(),
                                                    tr("Label maps (*.nrrd *.nii *.nii.gz)"));
  if (path.isEmpty()) return;
  try {
    ReadOptions options;
    std::pair<Volume, std::vector<seg::LabelInfo>> loaded;
    try {
      loaded = seg::loadLabelMap(path.toStdString(), nullProgress().range(), options);
    } catch (const ExternalDataRefused& e) {
      // The header names a data file outside its folder: read it only if the user says so.
      if (QMessageBox::warning(
              this, tr("Data file outside the folder"),
              tr("%1 reads its voxels from\n\n%2\n\nwhich lies outside the "
                 "header's folder. Read it?")
                  .arg(QFileInfo(path).fileName(), QString::fromStdString(e.dataFile())),
              QMessageBox::Yes | QMessageBox::No, QMessageBox::No) != QMessageBox::Yes)
        return;
      options.allowExternalData = true;
      loaded = seg::loadLabelMap(path.toStdString(), nullProgress().range(), options);
    }
    auto& [labels, infos] = loaded;
    if (!labels.geometry().approxEquals(vol->volume()->geometry(), 1e-4))
      throw Error(
          "the label map's grid differs from the volume's (dimensions, origin, spacing or "
          "direction)");
    std::vector<Label> table;
    for (const auto& i : infos)
      table.push_back({i.value,
                       i.name,
                       {std::uint8_t(i.color[0] * 255), std::uint8_t(i.color[1] * 255),
                        std::uint8_t(i.color[2] * 255)}});
    auto v = std::make_shared<Volume>(std::move(labels));
    v->setGeometry(vol->volume()->geometry());
    auto item =
        std::make_shared<LabelMapItem>(v, table.empty() ? std::vector<Label>{Label{}} : table);
    item->setName(QFileInfo(path).fileName().toStdString());
    item->setProvenance({{vol->id()}, "load label map", path.toStdString()});
    s_.study().addItemUndoable(item, "Load label map");
  } catch (const std::exception& e) {
    QMessageBox::critical(this, tr("Load label map"), QString::fromUtf8(e.what()));
  }
}

}  // namespace viren
