#include "PathLoader.h"

#include <QFileInfo>
#include <QObject>

#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/path/CenterlineParameters.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

// Reading runs in a background job (readPathJson checks every number, which takes a moment on a
// long path with its skeleton); the item is added on the GUI thread when the job finished.
void loadPathFile(Study& study, const std::function<void(BackgroundJob*)>& runJob,
                  const QString& file, std::function<void(bool, const QString&)> done) {
  // Filled by the worker, read by the finished handler after the worker ended.
  auto data = std::make_shared<PathData>();
  const std::string name = file.toStdString();
  auto* job = new BackgroundJob(QObject::tr("Open path %1").arg(QFileInfo(file).fileName()),
                                [data, name](Progress& p) {
                                  p.setBusy("reading " + name);
                                  *data = path::readPathJson(name);
                                  p.setFraction(1);
                                });
  // A path read for a study that is closed meanwhile belongs to no study: stop reading, drop it.
  auto closed = std::make_shared<bool>(false);
  QObject::connect(&study, &Study::aboutToClear, job, [job, closed] {
    *closed = true;
    job->cancel();
  });
  QObject::connect(
      job, &BackgroundJob::finished, &study,
      // The study is the connection's context and outlives the job, so capturing it by reference is
      // safe; the handler runs on the GUI thread.
      [&study, data, file, done, closed](bool ok, bool canceled, const QString& error) {
        if (*closed) ok = false;
        if (!ok) {
          if (done)
            done(false, *closed ? QObject::tr("the study was closed while reading %1").arg(file)
                        : canceled && error.isEmpty() ? QObject::tr("canceled")
                                                      : error);
          return;
        }
        auto item = std::make_shared<PathItem>(std::move(*data));
        item->setName(QFileInfo(file).fileName().toStdString());
        Provenance prov;
        // A path is in the patient's world mm: it belongs to the volume shown.
        if (study.activeVolume()) prov.sources = {study.activeVolume()};
        prov.operation = "read PATH.json";
        prov.parameters = file.toStdString();
        item->setProvenance(prov);
        // Undoable like every other item the user adds.
        study.addItemUndoable(item, "Open path");
        if (done) done(true, {});
      });
  runJob(job);
}

std::unique_ptr<ItemLoader> makePathLoader() {
  auto l = std::make_unique<ItemLoader>();
  l->id = "viren.pathfinding.path";
  l->option = "path";
  l->valueName = "PATH.json";
  l->description =
      QObject::tr("a centerline (viren-cli centerline or the Centerline pane) to fly along");
  l->fileFilter = QObject::tr("Path JSON (*.json)");
  l->order = 20;  // after the label maps (order 10): a path may refer to the lumen they give
  l->load = [](UiContext& ui, const QString& file, std::function<void(bool, const QString&)> done) {
    loadPathFile(ui.study, ui.runJob, file, std::move(done));
  };
  return l;
}

std::unique_ptr<ItemSaver> makePathSaver() {
  auto saver = std::make_unique<ItemSaver>();
  saver->typeName = "path";
  saver->suffix = ".path.json";
  saver->prepare = [](UiContext&, const StudyItem& item, const std::string& file) {
    // The copy lets the save run in the background while the item may be edited or removed.
    const PathData d = dynamic_cast<const PathItem&>(item).data();  // a copy: small
    return std::function<void(const Progress::Range&)>([d, file](const Progress::Range&) {
      // 4 decimals (0.1 micrometre), as centerlineToJson writes them. The preparation is saved
      // so that the lumen can be prepared again the same way when the path is read back (see
      // prepareLumen).
      writeFileAtomically(file, pathJsonText(d, 4));
    });
  };
  return saver;
}

}  // namespace viren
