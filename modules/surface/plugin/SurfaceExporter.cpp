#include "SurfaceExporter.h"

#include <QFileInfo>
#include <QMainWindow>
#include <QMessageBox>
#include <QStatusBar>
#include <chrono>
#include <cstring>
#include <memory>

#include "SurfaceDialog.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

SurfaceExporter::SurfaceExporter(UiContext& ui) : ui_(ui) {}

SurfaceExporter::~SurfaceExporter() {
  if (box_) delete box_.data();
}

std::vector<SurfaceMaskChoice> SurfaceExporter::maskChoices() const {
  return viren::maskChoices(ui_.study);
}

ItemId SurfaceExporter::defaultMask() const { return defaultMaskChoice(ui_.study); }

SurfaceExportSettings SurfaceExporter::settings() const {
  SurfaceExportSettings s = last_;
  bool present = false;
  for (const SurfaceMaskChoice& c : maskChoices()) present |= c.id == s.mask;
  if (!present) {
    s.mask = defaultMask();
    s.options.label = 0;
  }
  return s;
}

void SurfaceExporter::openDialog() {
  if (running_) {
    fail(tr("A surface is being exported already: wait for it or cancel it."));
    return;
  }
  if (maskChoices().empty()) {
    fail(
        tr("There is no mask to make a surface from: segment the organ first (Segmentation "
           "pane) or load a label map or a uint8 mask volume."));
    return;
  }
  SurfaceDialog dialog(*this, ui_.mainWindow);
  if (dialog.exec() != QDialog::Accepted) return;
  start(dialog.settings());
}

void SurfaceExporter::start(const SurfaceExportSettings& settings) {
  if (running_) {
    fail(tr("A surface is being exported already: wait for it or cancel it."));
    return;
  }
  last_ = settings;
  // Copy the voxels now (on the GUI thread, a memcpy): the label map may be edited while the
  // job runs.
  QString maskName;
  const std::shared_ptr<Volume> src = maskVoxels(ui_.study, settings.mask, &maskName);
  if (!src) {
    fail(tr("The mask is not in the study any more: choose a label map or a uint8 volume."));
    return;
  }
  auto mask = std::make_shared<Volume>(src->geometry(), ScalarType::UInt8);
  std::memcpy(mask->data(), src->data(), src->byteSize());

  auto result = std::make_shared<SurfaceExportResult>();
  result->file = QFileInfo(settings.file).absoluteFilePath();
  result->maskName = maskName;
  result->label = settings.options.label;
  const surface::SurfaceOptions options = settings.options;
  const std::string file = result->file.toStdString();
  auto* job = new BackgroundJob(tr("Surface of %1").arg(maskName), [mask, options, file,
                                                                    result](Progress& p) {
    const auto t0 = std::chrono::steady_clock::now();
    p.setMessage("extracting the surface");
    const surface::SurfaceResult r = surface::extractSurface(*mask, options, p.range(0, 0.9));
    p.throwIfCanceled();
    p.setMessage("writing " + file);
    surface::writeSurface(r.mesh, file);
    p.setFraction(1);
    result->triangles = r.triangles;
    result->points = r.mesh->GetNumberOfPoints();
    result->areaMm2 = r.areaMm2;
    result->volumeMl = r.volumeMl;
    result->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  running_ = true;
  connect(job, &BackgroundJob::finished, this,
          [this, result](bool ok, bool wasCanceled, const QString& error) {
            running_ = false;
            if (ok) {
              result_ = *result;
              showBox(false, {}, &*result_);
              emit exported();
            } else if (wasCanceled) {
              if (auto* w = qobject_cast<QMainWindow*>(ui_.mainWindow))
                w->statusBar()->showMessage(tr("Surface export canceled"), 5000);
              emit canceled();
            } else {
              fail(error);
            }
          });
  ui_.runJob(job);
}

void SurfaceExporter::fail(const QString& message) {
  showBox(true, message, nullptr);
  emit failed(message);
}

void SurfaceExporter::showBox(bool error, const QString& text, const SurfaceExportResult* r) {
  if (box_) box_->deleteLater();
  QString body = text;
  if (r) {
    const QString label = r->label ? tr("label %1").arg(r->label) : tr("every nonzero voxel");
    body = tr("Wrote %1\n\nMask: %2 (%3)\nTriangles: %4\nPoints: %5\nArea: %6 mm²\n"
              "Volume: %7 ml\nTime: %8 s")
               .arg(r->file, r->maskName, label)
               .arg(r->triangles)
               .arg(r->points)
               .arg(r->areaMm2, 0, 'f', 1)
               .arg(r->volumeMl, 0, 'f', 3)
               .arg(r->seconds, 0, 'f', 2);
  }
  // Not modal for the event loop (open(), not exec()): job callbacks and tests carry on.
  auto* box = new QMessageBox(error ? QMessageBox::Warning : QMessageBox::Information,
                              error ? tr("Surface export failed") : tr("Surface exported"), body,
                              QMessageBox::Ok, ui_.mainWindow);
  box->setObjectName(error ? kErrorBox : kResultBox);
  box->setAttribute(Qt::WA_DeleteOnClose);
  if (r) {
    box->setProperty("file", r->file);
    box->setProperty("triangles", static_cast<qlonglong>(r->triangles));
    box->setProperty("areaMm2", r->areaMm2);
    box->setProperty("volumeMl", r->volumeMl);
  }
  box_ = box;
  box->open();
}

}  // namespace viren
