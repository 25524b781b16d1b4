#include "VideoExportDialog.h"

#include <QCheckBox>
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

#include "viren/core/Finding.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/ui/FormWidgets.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

QSpinBox* namedSpinBox(int lo, int hi, int value, const QString& suffix, const char* name) {
  QSpinBox* s = intSpinBox(lo, hi, value, suffix);
  s->setObjectName(name);
  return s;
}

/// The video file filters of the file dialog and the extension each stands for.
const std::pair<const char*, const char*> kFilters[] = {{"MPEG-4 video (*.mp4)", ".mp4"},
                                                        {"AVI, Motion JPEG (*.avi)", ".avi"}};

}  // namespace

// Three groups: what is flown, how the frames look, where the video goes. The ranges are
// checkFlyThrough's, so what the spin boxes allow passes its checks; only the frame count (a
// long path at a low speed) and the file can still be refused. Object names are for the GUI
// tests.
VideoExportDialog::VideoExportDialog(VideoExporter& exporter, QWidget* parent)
    : QDialog(parent), exporter_(exporter) {
  setObjectName("VideoExportDialog");
  setWindowTitle(tr("Export fly-through video"));
  setMinimumWidth(480);
  const VideoExportSettings s = exporter_.settings();
  auto* outer = new QVBoxLayout(this);

  auto* flight = new QGroupBox(tr("Flight"));
  auto* flightForm = new QFormLayout(flight);
  path_ = new QComboBox;
  path_->setObjectName("VideoPathCombo");
  for (const auto& p : exporter_.paths())
    path_->addItem(tr("%1 (%2 mm)")
                       .arg(QString::fromStdString(p->name()))
                       .arg(p->data().lengthMm(), 0, 'f', 1),
                   QVariant::fromValue<qulonglong>(p->id()));
  path_->setCurrentIndex(std::max(0, path_->findData(QVariant::fromValue<qulonglong>(s.path))));
  direction_ = new QComboBox;
  direction_->setObjectName("VideoDirection");
  direction_->addItem(tr("Forward, from the path's start"), 1);
  direction_->addItem(tr("Backward, from the path's end"), -1);
  direction_->setCurrentIndex(s.direction >= 0 ? 0 : 1);
  speed_ = doubleSpinBox(0.1, 1000, s.speedMmPerS, 1, tr(" mm/s"), 1);
  speed_->setObjectName("VideoSpeed");
  speed_->setToolTip(tr("Camera speed along the path in the video's time"));
  fps_ = doubleSpinBox(1, 120, s.fps, 1, tr(" fps"), 0);
  fps_->setObjectName("VideoFps");
  flightForm->addRow(tr("Path"), path_);
  flightForm->addRow(tr("Direction"), direction_);
  flightForm->addRow(tr("Speed"), speed_);
  flightForm->addRow(tr("Frame rate"), fps_);
  outer->addWidget(flight);

  auto* look = new QGroupBox(tr("Frames"));
  auto* lookForm = new QFormLayout(look);
  width_ = namedSpinBox(16, 8192, s.width, tr(" px"), "VideoWidth");
  height_ = namedSpinBox(16, 8192, s.height, tr(" px"), "VideoHeight");
  auto* sizeRow = new QHBoxLayout;
  sizeRow->addWidget(width_);
  sizeRow->addWidget(new QLabel(QStringLiteral("x")));
  sizeRow->addWidget(height_);
  fov_ = namedSpinBox(30, 140, static_cast<int>(s.fieldOfViewDeg), tr(" deg"), "VideoFov");
  fov_->setToolTip(tr("Vertical field of view"));
  preset_ = new QComboBox;
  preset_->setObjectName("VideoPreset");
  preset_->addItem(tr("Air-filled lumen (colon, airway)"),
                   static_cast<int>(render::LumenPreset::Air));
  preset_->addItem(tr("Contrast-filled lumen (aorta)"),
                   static_cast<int>(render::LumenPreset::Contrast));
  preset_->setCurrentIndex(s.preset == render::LumenPreset::Air ? 0 : 1);
  arcLength_ = new QCheckBox(tr("Arc length along the path (mm)"));
  arcLength_->setObjectName("VideoArcLengthOverlay");
  arcLength_->setChecked(s.arcLengthOverlay);
  const auto findingCount =
      findingsInPathOrder(exporter_.ui().study, exporter_.ui().study.activeVolume()).size();
  findings_ = new QCheckBox(tr("Finding markers as they pass (%1 findings)").arg(findingCount));
  findings_->setObjectName("VideoFindingsOverlay");
  findings_->setChecked(s.findingsOverlay);
  lookForm->addRow(tr("Size"), sizeRow);
  lookForm->addRow(tr("Field of view"), fov_);
  lookForm->addRow(tr("Lumen"), preset_);
  lookForm->addRow(tr("Overlay"), arcLength_);
  lookForm->addRow(QString(), findings_);
  outer->addWidget(look);

  const ExportDialogEnd end =
      addExportDialogEnd(this, outer, "Video", s.file,
                         tr("The extension picks the codec: .mp4 (MPEG-4) or .avi (Motion JPEG)"));
  file_ = end.file;
  status_ = end.status;
  QPushButton* browse = end.browse;
  connect(browse, &QPushButton::clicked, this, &VideoExportDialog::browse);
  // The status line follows every change: the frame count is what a user tunes speed and fps
  // for.
  for (QComboBox* c : {path_, direction_, preset_})
    connect(c, qOverload<int>(&QComboBox::currentIndexChanged), this,
            &VideoExportDialog::refreshStatus);
  for (QDoubleSpinBox* d : {speed_, fps_})
    connect(d, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            &VideoExportDialog::refreshStatus);
  for (QSpinBox* i : {width_, height_, fov_})
    connect(i, qOverload<int>(&QSpinBox::valueChanged), this, &VideoExportDialog::refreshStatus);
  connect(file_, &QLineEdit::textChanged, this, &VideoExportDialog::refreshStatus);
  refreshStatus();
}

VideoExportSettings VideoExportDialog::settings() const {
  VideoExportSettings s;
  s.path = path_->currentData().toULongLong();
  s.direction = direction_->currentData().toInt();
  s.speedMmPerS = speed_->value();
  s.fps = fps_->value();
  s.width = width_->value();
  s.height = height_->value();
  s.fieldOfViewDeg = fov_->value();
  s.preset = static_cast<render::LumenPreset>(preset_->currentData().toInt());
  s.arcLengthOverlay = arcLength_->isChecked();
  s.findingsOverlay = findings_->isChecked();
  s.file = file_->text().trimmed();
  return s;
}

void VideoExportDialog::refreshStatus() {
  const VideoExportSettings s = settings();
  int frames = 0;
  const QString why = exporter_.problem(s, &frames);
  if (!why.isEmpty()) {
    setStatus(why, true);
    return;
  }
  setStatus(tr("%1 frames, %2 s of video. It is written in the background (progress and Cancel "
               "in the status bar).")
                .arg(frames)
                .arg(frames / s.fps, 0, 'f', 1),
            false);
}

// Preselects the filter of the typed name and appends the chosen filter's extension when the
// user typed none: the extension picks the codec.
void VideoExportDialog::browse() {
  std::vector<std::pair<QString, QString>> filters;
  for (const auto& [filter, ext] : kFilters) filters.emplace_back(tr(filter), ext);
  const QString file =
      saveFileByExtension(this, tr("Export fly-through video"), file_->text().trimmed(),
                          QDir::home().filePath("flythrough.mp4"), filters);
  if (!file.isEmpty()) file_->setText(file);
}

// The checks that need no rendering run here, so the dialog stays open for a fix.
void VideoExportDialog::accept() {
  const QString why = exporter_.problem(settings());
  if (!why.isEmpty()) {
    setStatus(why, true);
    return;
  }
  QDialog::accept();
}

void VideoExportDialog::setStatus(const QString& text, bool error) {
  status_->setText(text);
  status_->setStyleSheet(error ? QString("color: #d04040") : QString());
}

}  // namespace viren
