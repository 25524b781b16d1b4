#include "MarkupsItems.h"

#include <QFileInfo>
#include <QObject>

#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/core/StudyCommands.h"
#include "viren/measure/Markups.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

std::size_t addMeasurements(Study& study, const std::vector<NamedMeasurement>& measurements,
                            const std::string& file) {
  if (measurements.empty()) return 0;
  auto add = std::make_unique<CompoundCommand>("Load markups");
  const ItemId volume = study.activeVolume();
  for (const NamedMeasurement& m : measurements) {
    auto item = std::make_shared<MeasurementItem>(m.data);
    item->setName(m.name);
    item->setProvenance(
        {volume ? std::vector<ItemId>{volume} : std::vector<ItemId>{}, "load markups", file});
    add->append(makeAddItemCommand(study, item, "Load markups"));
  }
  study.undoStack().push(std::move(add));
  return measurements.size();
}

std::unique_ptr<ItemLoader> makeMarkupsLoader() {
  auto l = std::make_unique<ItemLoader>();
  l->id = "viren.measurement.markups";
  l->option = "markups";
  l->valueName = "FILE.mrk.json";
  l->description = QObject::tr(
      "measurements from a 3D Slicer markups file (Fiducial, Line, Angle, Curve, ClosedCurve)");
  l->fileFilter = QObject::tr("Slicer markups (*.mrk.json *.json)");
  l->order = 30;
  l->load = [](UiContext& ui, const QString& file, std::function<void(bool, const QString&)> done) {
    // Read in the background (a markups file may hold long curves); added on the GUI thread.
    auto read = std::make_shared<std::vector<NamedMeasurement>>();
    const std::string name = file.toStdString();
    auto* job = new BackgroundJob(QObject::tr("Load markups %1").arg(QFileInfo(file).fileName()),
                                  [read, name](Progress&) { *read = measure::readMarkups(name); });
    Study* study = &ui.study;
    QObject::connect(job, &BackgroundJob::finished, study,
                     [study, read, name, done](bool ok, bool canceled, const QString& error) {
                       if (!ok) {
                         if (done)
                           done(false,
                                canceled && error.isEmpty() ? QObject::tr("canceled") : error);
                         return;
                       }
                       try {
                         addMeasurements(*study, *read, name);
                         if (done) done(true, {});
                       } catch (const std::exception& e) {
                         if (done) done(false, QString::fromUtf8(e.what()));
                       }
                     });
    ui.runJob(job);
  };
  return l;
}

std::unique_ptr<ItemSaver> makeMeasurementSaver() {
  auto saver = std::make_unique<ItemSaver>();
  saver->typeName = "measurement";
  saver->suffix = ".mrk.json";
  // A copy of the measurement: the save runs off the GUI thread.
  saver->prepare = [](UiContext&, const StudyItem& item, const std::string& file) {
    const auto& m = dynamic_cast<const MeasurementItem&>(item);
    const NamedMeasurement copy{m.name(), m.data()};
    return std::function<void(const Progress::Range&)>(
        [copy, file](const Progress::Range&) { measure::writeMarkups(file, {copy}); });
  };
  return saver;
}

}  // namespace viren
