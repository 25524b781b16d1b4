#include "SurfaceExporter.h"

#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QMainWindow>
#include <QMessageBox>
#include <QStatusBar>
#include <chrono>
#include <cstring>
#include <memory>

#include "SurfaceDialog.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/DerivedItems.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/Volume.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

// The exporter lives on the GUI thread: it reads the study, starts one BackgroundJob at a time
// and shows the outcome. Only the job's lambda runs off the GUI thread, on copies of what it
// needs.
SurfaceExporter::SurfaceExporter(UiContext& ui) : ui_(ui) {}

// The study's own mesh of this mask, when one exists and is still valid: the one the
// Centerline pane published for the same mask, label and mesh options, whose mask has not been
// edited since (same fingerprint). nullptr means: extract a new mesh.
std::shared_ptr<SurfaceItem> SurfaceExporter::studySurface(
    const SurfaceExportSettings& settings) const {
  const Study& study = ui_.study;
  // Newest first: a recomputed centerline's surface replaces the one before.
  const auto surfaces = study.itemsOf<SurfaceItem>();
  for (auto it = surfaces.rbegin(); it != surfaces.rend(); ++it) {
    const auto& s = *it;
    if (!study.belongsToActiveVolume(s->id()) || s->provenance().sources.empty()) continue;
    const auto lumen = study.itemAs<LumenItem>(s->provenance().sources.front());
    if (!lumen || lumen->provenance().sources.empty() ||
        lumen->provenance().sources.front() != settings.mask)
      continue;
    // The lumen was prepared from one label (or all) of the mask, the mesh made with options:
    // both must be what the dialog asks for.
    const QJsonObject lp =
        QJsonDocument::fromJson(QByteArray::fromStdString(lumen->provenance().parameters)).object();
    const auto options = surface::parseSurfaceOptionsJson(s->provenance().parameters);
    if (lp.value("label").toInt(-1) != settings.options.label || !options ||
        !surface::sameMeshOptions(*options, settings.options) || !s->mesh())
      continue;
    // And the mask must be as it was then: an edit since makes the study's mesh stale.
    const std::shared_ptr<Volume> mask = maskVoxels(study, settings.mask);
    if (mask && lp.value("mask_fingerprint").toString() ==
                    QString::number(surface::maskFingerprint(*mask, settings.options.label)))
      return s;
  }
  return nullptr;
}

// The box is parented to the main window, which may outlive the exporter; the QPointer is null
// when the user already closed it (WA_DeleteOnClose).
SurfaceExporter::~SurfaceExporter() {
  if (box_) delete box_.data();
}

std::vector<SurfaceMaskChoice> SurfaceExporter::maskChoices() const {
  return viren::maskChoices(ui_.study);
}

ItemId SurfaceExporter::defaultMask() const { return defaultMaskChoice(ui_.study); }

// The last settings, unless their mask left the study: then the default mask with every
// label, so the dialog never opens on an id it cannot show.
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

// Modal dialog (exec): it only collects settings; the work starts after it closes.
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

// One export at a time: a second job would race the first for the same result fields and,
// possibly, the same file.
void SurfaceExporter::start(const SurfaceExportSettings& settings) {
  if (running_) {
    fail(tr("A surface is being exported already: wait for it or cancel it."));
    return;
  }
  last_ = settings;
  QString maskName;
  const std::shared_ptr<Volume> src = maskVoxels(ui_.study, settings.mask, &maskName);
  if (!src) {
    fail(tr("The mask is not in the study any more: choose a label map or a uint8 volume."));
    return;
  }
  // Shared between the job (which fills it on the worker thread) and the finished handler (which
  // reads it on the GUI thread after the job ended): never accessed by both at once.
  auto result = std::make_shared<SurfaceExportResult>();
  result->file = QFileInfo(settings.file).absoluteFilePath();
  result->maskName = maskName;
  result->label = settings.options.label;
  const surface::SurfaceOptions options = settings.options;
  const std::string file = result->file.toStdString();

  BackgroundJob* job = nullptr;
  if (const auto item = studySurface(settings)) {
    // The study has this mask's mesh (the Centerline published it with its lumen): write that
    // one, so the volume reported is the one the Centerline pane and the overview show. A copy:
    // the views may read the shared mesh (and build its cell links) while the job writes.
    auto mesh = vtkSmartPointer<vtkPolyData>::New();
    mesh->DeepCopy(item->mesh());
    result->studyItem = QString::fromStdString(item->name());
    result->triangles = mesh->GetNumberOfPolys();
    result->points = mesh->GetNumberOfPoints();
    result->areaMm2 = item->areaMm2();
    result->volumeMl = item->enclosedVolumeMl();
    job = new BackgroundJob(tr("Surface of %1").arg(maskName), [mesh, file, result](Progress& p) {
      const auto t0 = std::chrono::steady_clock::now();
      p.setMessage("writing " + file);
      surface::writeSurface(mesh, file);
      p.setFraction(1);
      result->seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    });
  } else {
    // Copy the voxels now (on the GUI thread, a memcpy): the label map may be edited while the
    // job runs.
    auto mask = std::make_shared<Volume>(src->geometry(), ScalarType::UInt8);
    std::memcpy(mask->data(), src->data(), src->byteSize());
    job = new BackgroundJob(
        tr("Surface of %1").arg(maskName), [mask, options, file, result](Progress& p) {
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
          result->seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        });
  }
  // `finished` is delivered on the GUI thread (queued from the worker); the receiver `this`
  // drops the connection if the exporter is destroyed first.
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

// Errors are shown in a box and emitted, so scripted callers and tests see them without
// reading the box.
void SurfaceExporter::fail(const QString& message) {
  showBox(true, message, nullptr);
  emit failed(message);
}

// One box at a time: the previous one is deleted later (it may be inside its own event
// handler now). Object names and properties let GUI tests find the box and check its numbers.
void SurfaceExporter::showBox(bool error, const QString& text, const SurfaceExportResult* r) {
  if (box_) box_->deleteLater();
  QString body = text;
  if (r) {
    const QString label = r->label ? tr("label %1").arg(r->label) : tr("every nonzero voxel");
    const QString mesh =
        r->studyItem.isEmpty()
            ? QString()
            : tr("Mesh: %1 (the lumen the centerline prepared)\n").arg(r->studyItem);
    // One decimal for ml, as the Segmentation and Centerline panes show volumes.
    body = tr("Wrote %1\n\nMask: %2 (%3)\n%4Triangles: %5\nPoints: %6\nArea: %7 mm²\n"
              "Mesh encloses %8 ml\nTime: %9 s")
               .arg(r->file, r->maskName, label, mesh)
               .arg(r->triangles)
               .arg(r->points)
               .arg(r->areaMm2, 0, 'f', 1)
               .arg(r->volumeMl, 0, 'f', 1)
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
