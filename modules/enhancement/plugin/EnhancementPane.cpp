#include "EnhancementPane.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "viren/core/BackgroundJob.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/enhance/Filters.h"
#include "viren/ui/SliceRenderer.h"
#include "viren/ui/SliceViewerModel.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

// The pane offers the filters of enhance::filterSpecs(), a live before/after preview of one
// axial slice (computed on the GUI thread: previewSlice filters only the slab that slice
// needs) and "Apply", which filters the whole volume in a BackgroundJob.
EnhancementPane::EnhancementPane(UiContext& ui, QWidget* parent) : QWidget(parent), ui_(ui) {
  setObjectName("EnhancementPane");
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  filter_ = new QComboBox(this);
  filter_->setObjectName("FilterCombo");
  for (const auto& f : enhance::filterSpecs())
    filter_->addItem(QString::fromStdString(f.title), QString::fromStdString(f.name));
  layout->addWidget(filter_);
  help_ = new QLabel(this);
  help_->setWordWrap(true);
  layout->addWidget(help_);
  auto* paramBox = new QGroupBox(tr("Parameters"), this);
  paramsForm_ = new QFormLayout(paramBox);
  layout->addWidget(paramBox);

  preview_ = new QCheckBox(tr("Live preview on the current axial slice"), this);
  preview_->setChecked(true);
  layout->addWidget(preview_);
  auto* images = new QHBoxLayout;
  before_ = new QLabel(this);
  after_ = new QLabel(this);
  for (QLabel* l : {before_, after_}) {
    l->setMinimumSize(160, 160);
    l->setAlignment(Qt::AlignCenter);
    l->setStyleSheet("background: black; color: grey");
    images->addWidget(l);
  }
  layout->addLayout(images);
  previewInfo_ = new QLabel(this);
  layout->addWidget(previewInfo_);
  auto* applyButton = new QPushButton(tr("Apply to volume"), this);
  applyButton->setObjectName("ApplyFilterButton");
  layout->addWidget(applyButton);
  layout->addStretch(1);

  // Every change (filter, parameter, slice, window) restarts a 250 ms single-shot timer, so a
  // spin box held down or a dragged crosshair triggers one preview after the user pauses, not
  // one per step.
  debounce_.setSingleShot(true);
  debounce_.setInterval(250);
  connect(&debounce_, &QTimer::timeout, this, &EnhancementPane::updatePreview);
  connect(filter_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    rebuildParameters();
    debounce_.start();
  });
  connect(preview_, &QCheckBox::toggled, this, [this] { debounce_.start(); });
  // Slice changes only matter while the preview is shown; a hidden pane does no work for them.
  connect(&ui_.viewer, &SliceViewerModel::crosshairChanged, this, [this] {
    if (preview_->isChecked() && isVisible()) debounce_.start();
  });
  connect(&ui_.viewer, &SliceViewerModel::volumeChanged, this, [this] { debounce_.start(); });
  connect(&ui_.viewer, &SliceViewerModel::windowLevelChanged, this, [this] { debounce_.start(); });
  connect(applyButton, &QPushButton::clicked, this, &EnhancementPane::apply);
  rebuildParameters();
}

std::string EnhancementPane::filterName() const {
  return filter_->currentData().toString().toStdString();
}

// Values as shown; range, oddness and whole-number checks happen in resolveParams, whose
// message then appears under the preview.
std::map<std::string, double> EnhancementPane::parameters() const {
  std::map<std::string, double> out;
  for (const auto& [name, box] : params_) out[name] = box->value();
  return out;
}

// One spin box per parameter of the chosen filter, built from its FilterSpec: range, unit,
// help and step (2 for odd sizes, so stepping keeps them odd). removeRow deletes the old
// widgets, so `params_` must be cleared with them.
void EnhancementPane::rebuildParameters() {
  while (paramsForm_->rowCount() > 0) paramsForm_->removeRow(0);
  params_.clear();
  for (const auto& f : enhance::filterSpecs()) {
    if (f.name != filterName()) continue;
    help_->setText(QString::fromStdString(f.help));
    for (const auto& p : f.params) {
      auto* box = new QDoubleSpinBox(this);
      box->setObjectName(QString::fromStdString("param_" + p.name));
      box->setRange(p.min, p.max);
      const bool integral = p.kind != enhance::ParamKind::Real;
      box->setDecimals(integral ? 0 : 2);
      box->setSingleStep(p.kind == enhance::ParamKind::OddInteger ? 2
                         : integral                               ? 1
                                                                  : (p.max - p.min) / 50);
      box->setValue(p.value);
      if (!p.unit.empty()) box->setSuffix(QString::fromStdString(" " + p.unit));
      box->setToolTip(QString::fromStdString(p.help));
      connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
              [this] { debounce_.start(); });
      paramsForm_->addRow(QString::fromStdString(p.name), box);
      params_[p.name] = box;
    }
  }
}

namespace {
/// The axial slice of `v` through world z of `centre`, windowed, as an image of about `size`.
/// A private SliceViewerModel renders through the same code as the viewers (same window and
/// frame), without touching the application's model. The no-op deleter: the model only borrows
/// `v` for this call.
QImage axialImage(const Volume& v, const Vec3& centre, const WindowLevel& wl, int size) {
  SliceViewerModel m;
  m.setVolume(std::shared_ptr<const Volume>(&v, [](const Volume*) {}));
  m.setWindowLevel(wl);
  m.setCrosshair(centre);
  const SliceFrame f = SliceRenderer::frame(m, SliceOrientation::Axial, {}, QSize(size, size));
  return SliceRenderer::renderSlice(v, f, wl, false);
}
}  // namespace

// The slice index comes from the crosshair's world position, rounded to the nearest slice and
// clamped into the volume.
void EnhancementPane::updatePreview() {
  const auto& vol = ui_.viewer.volume();
  if (!preview_->isChecked() || !vol) {
    before_->clear();
    after_->clear();
    previewInfo_->setText(vol ? QString() : tr("Open a volume to preview filters."));
    return;
  }
  const Vec3 c = ui_.viewer.crosshair();
  const Vec3 idx = vol->geometry().worldToIndex(c);
  const int k = std::clamp(static_cast<int>(std::lround(idx[2])), 0,
                           static_cast<int>(vol->geometry().dimensions[2] - 1));
  const int size = std::clamp(std::min(before_->width(), after_->width()), 160, 320);
  try {
    QElapsedTimer t;
    t.start();
    const Volume filtered = enhance::previewSlice(*vol, k, filterName(), parameters());
    const qint64 ms = t.elapsed();
    // Show both at the filtered slice's own position so they line up exactly.
    const Vec3 sliceCentre = filtered.geometry().worldCenter();
    before_->setPixmap(
        QPixmap::fromImage(axialImage(*vol, sliceCentre, ui_.viewer.windowLevel(), size)));
    after_->setPixmap(
        QPixmap::fromImage(axialImage(filtered, sliceCentre, ui_.viewer.windowLevel(), size)));
    previewInfo_->setText(tr("Slice %1: before (left), after (right), %2 ms").arg(k + 1).arg(ms));
  } catch (const std::exception& e) {
    // A bad parameter (or a refused volume) shows its message instead of a preview; it is not
    // worth a dialog while the user is still typing.
    after_->clear();
    previewInfo_->setText(QString::fromUtf8(e.what()));
  }
}

// The job holds a shared_ptr to the input volume, so it stays alive (and unchanged) even if
// the study drops it meanwhile. The result is handed over through a shared slot that the
// worker fills and the GUI thread reads in the finished handler.
void EnhancementPane::apply() {
  auto item = ui_.study.itemAs<VolumeItem>(ui_.study.activeVolume());
  if (!item) {
    QMessageBox::information(this, tr("Enhance"), tr("Open a volume first."));
    return;
  }
  const std::string name = filterName();
  const auto params = parameters();
  const std::string paramText = enhance::describeStep({name, params});
  std::shared_ptr<const Volume> input = item->volume();
  auto result = std::make_shared<std::shared_ptr<Volume>>();
  auto* job = new BackgroundJob(
      tr("Filtering (%1)").arg(filter_->currentText()), [input, name, params, result](Progress& p) {
        *result = std::make_shared<Volume>(enhance::applyFilter(*input, name, params, p.range()));
      });
  const ItemId sourceId = item->id();
  const std::string sourceName = item->name();
  // On the GUI thread: the filtered volume becomes an undoable study item derived from its
  // source (provenance records the full parameter set) and the active volume. A cancel is
  // silent; failures get a box.
  connect(job, &BackgroundJob::finished, this,
          [this, result, sourceId, sourceName, name, paramText](bool ok, bool canceled,
                                                                const QString& error) {
            if (ok) {
              auto derived = std::make_shared<VolumeItem>(*result);
              derived->setName(sourceName + " (" + name + ")");
              derived->setProvenance({{sourceId}, "enhance " + name, paramText});
              const ItemId id = ui_.study.addItemUndoable(derived, "Enhance (" + name + ")");
              ui_.study.setActiveVolume(id);
            } else if (!canceled) {
              QMessageBox::critical(this, tr("Enhance"), error);
            }
          });
  ui_.runJob(job);
}

}  // namespace viren
