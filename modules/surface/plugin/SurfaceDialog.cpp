#include "SurfaceDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>

#include "SurfaceModule.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/SaveGuard.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

/// The mesh file filters of the file dialog and the extension each stands for.
const std::pair<const char*, const char*> kFilters[] = {{"STL (*.stl)", ".stl"},
                                                        {"Wavefront OBJ (*.obj)", ".obj"},
                                                        {"PLY (*.ply)", ".ply"},
                                                        {"VTK polygon data (*.vtp)", ".vtp"}};

}  // namespace

// Three groups: which organ (mask and label), how the mesh is made, and where it goes. The
// controls start from the exporter's last settings; the ranges match what extractSurface
// accepts, so a value the dialog allows never fails its checks. Object names are for the GUI
// tests.
SurfaceDialog::SurfaceDialog(SurfaceExporter& exporter, QWidget* parent)
    : QDialog(parent), exporter_(exporter) {
  setObjectName("SurfaceExportDialog");
  setWindowTitle(tr("Export surface"));
  setMinimumWidth(460);
  const SurfaceExportSettings s = exporter_.settings();
  auto* outer = new QVBoxLayout(this);

  auto* inBox = new QGroupBox(tr("Organ"));
  auto* inForm = new QFormLayout(inBox);
  mask_ = new QComboBox;
  mask_->setObjectName("SurfaceMaskCombo");
  mask_->setToolTip(tr("A label map of the study or a uint8 mask volume"));
  for (const SurfaceMaskChoice& c : exporter_.maskChoices())
    mask_->addItem(c.labelMap ? c.name : tr("%1 (uint8 volume)").arg(c.name),
                   QVariant::fromValue<qulonglong>(c.id));
  mask_->setCurrentIndex(std::max(0, mask_->findData(QVariant::fromValue<qulonglong>(s.mask))));
  label_ = new QComboBox;
  label_->setObjectName("SurfaceLabelCombo");
  inForm->addRow(tr("Mask"), mask_);
  inForm->addRow(tr("Label"), label_);
  outer->addWidget(inBox);

  auto* meshBox = new QGroupBox(tr("Mesh"));
  auto* meshForm = new QFormLayout(meshBox);
  reduction_ = intSpinBox(1, 16, s.options.reduction, tr(" x"));
  reduction_->setObjectName("SurfaceReduction");
  reduction_->setSpecialValueText(tr("full resolution"));
  reduction_->setToolTip(
      tr("Average n x n x n voxels before the iso-surface: fewer, larger "
         "triangles for a large organ"));
  smoothing_ = intSpinBox(0, 500, s.options.smoothingIterations, tr(" iterations"));
  smoothing_->setObjectName("SurfaceSmoothing");
  smoothing_->setSpecialValueText(tr("off"));
  smoothing_->setToolTip(
      tr("Windowed-sinc smoothing: takes the voxel steps off without "
         "shrinking the organ"));
  passBand_ = doubleSpinBox(0.001, 2, s.options.passBand, 0.01, QString(), 3);
  passBand_->setObjectName("SurfacePassBand");
  passBand_->setToolTip(tr("Pass band of the smoothing: smaller is smoother (0.1 is typical)"));
  decimation_ = doubleSpinBox(0, 95, s.options.decimation * 100, 5, tr(" %"), 0);
  decimation_->setObjectName("SurfaceDecimation");
  decimation_->setToolTip(
      tr("Share of the triangles removed by quadric decimation (the shape "
         "and volume are kept)"));
  meshForm->addRow(tr("Reduction"), reduction_);
  meshForm->addRow(tr("Smoothing"), smoothing_);
  meshForm->addRow(tr("Pass band"), passBand_);
  meshForm->addRow(tr("Decimation"), decimation_);
  outer->addWidget(meshBox);

  const ExportDialogEnd end =
      addExportDialogEnd(this, outer, "Surface", s.file,
                         tr("The extension picks the format: .stl, .obj, .ply or .vtp"));
  file_ = end.file;
  file_->setPlaceholderText(tr("mesh.stl (STL, OBJ, PLY or VTP)"));
  status_ = end.status;
  QPushButton* browse = end.browse;

  connect(browse, &QPushButton::clicked, this, &SurfaceDialog::browse);
  // Another mask has other labels: refill the label list (0 = every nonzero voxel).
  connect(mask_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this] { refreshLabels(0); });
  // The pass band only matters when smoothing runs.
  connect(smoothing_, qOverload<int>(&QSpinBox::valueChanged), this,
          [this](int n) { passBand_->setEnabled(n > 0); });
  passBand_->setEnabled(s.options.smoothingIterations > 0);
  refreshLabels(s.options.label);
  setStatus(tr("The surface is computed in the background (progress and Cancel in the status "
               "bar); the result shows when the file is written."),
            false);
}

// The labels present in the chosen mask, `label` selected when it is among them.
void SurfaceDialog::refreshLabels(int label) {
  fillLabelCombo(label_, exporter_.ui().study, mask_->currentData().toULongLong(), label);
}

// The spin box shows decimation in percent; the options hold a fraction.
SurfaceExportSettings SurfaceDialog::settings() const {
  SurfaceExportSettings s;
  s.mask = mask_->currentData().toULongLong();
  s.options.label = label_->currentData().toInt();
  s.options.reduction = reduction_->value();
  s.options.smoothingIterations = smoothing_->value();
  s.options.passBand = passBand_->value();
  s.options.decimation = decimation_->value() / 100.0;
  s.file = file_->text().trimmed();
  return s;
}

// Preselects the filter that matches the typed file name, and appends the chosen filter's
// extension when the user typed none: writeSurface picks the format by extension.
void SurfaceDialog::browse() {
  std::vector<std::pair<QString, QString>> filters;
  for (const auto& [filter, ext] : kFilters) filters.emplace_back(tr(filter), ext);
  const QString file = saveFileByExtension(this, tr("Export surface"), file_->text().trimmed(),
                                           QDir::home().filePath("surface.stl"), filters);
  if (file.isEmpty()) return;
  file_->setText(file);
  setStatus({}, false);
}

// Checks that need no work run here, so the dialog stays open for a fix: a mask, a file name,
// a mesh extension, and that the output would not overwrite a file the study was read from
// (after the user's confirmation).
void SurfaceDialog::accept() {
  const SurfaceExportSettings s = settings();
  if (mask_->count() == 0 || s.mask == 0) {
    setStatus(tr("There is no mask: segment the organ first or load a label map."), true);
    return;
  }
  if (s.file.isEmpty()) {
    setStatus(tr("Choose the output file (Browse...)."), true);
    return;
  }
  try {
    requireMeshOutput(QFileInfo(s.file).absoluteFilePath().toStdString());
  } catch (const std::exception& e) {
    setStatus(QString::fromUtf8(e.what()), true);
    return;
  }
  if (!confirmOutputsAgainstStudy(this, exporter_.ui().study,
                                  {QFileInfo(s.file).absoluteFilePath().toStdString()},
                                  tr("Export surface")))
    return;
  QDialog::accept();
}

void SurfaceDialog::setStatus(const QString& text, bool error) {
  status_->setText(text);
  status_->setStyleSheet(error ? QString("color: #d04040") : QString());
}

}  // namespace viren
