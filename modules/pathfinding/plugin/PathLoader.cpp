#include "PathLoader.h"

#include <QFileInfo>
#include <QObject>

#include "logic/CenterlineParameters.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/PathItem.h"
#include "viren/core/Study.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

void loadPathFile(Study& study, const std::function<void(BackgroundJob*)>& runJob,
                  const QString& file, std::function<void(bool, const QString&)> done) {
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

}  // namespace viren
