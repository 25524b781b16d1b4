#include "LabelMapLoader.h"

#include <QFileInfo>
#include <QObject>
#include <algorithm>
#include <cmath>

#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/seg/LabelMapIO.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

/// What the job read (filled on the worker thread, used on the GUI thread after it ended).
struct LoadedLabelMap {
  Volume labels;
  std::vector<seg::LabelInfo> infos;
  QString externalDataFile;  ///< set when the header's data file lies outside its folder
};

/// A colour component in 0..1 as a byte, rounded: the saver writes value / 255, so a save and
/// a load give the same byte back (truncation could lower it by one).
std::uint8_t toByte(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255));
}

/// The loaded map as a study item on `volume`'s grid, or the reason it does not fit.
// A label map is only useful on its volume's grid: the slice views draw it over that volume
// voxel for voxel. The small tolerance lets the rounding of origin and spacing in a header's
// text pass.
std::shared_ptr<LabelMapItem> toItem(LoadedLabelMap& r, const VolumeItem& volume,
                                     const QString& file) {
  if (!r.labels.geometry().approxEquals(volume.volume()->geometry(), 1e-4))
    throw Error(
        "the label map's grid differs from the volume's (dimensions, origin, spacing or "
        "direction)");
  std::vector<Label> table;
  for (const auto& i : r.infos)
    table.push_back(
        {i.value, i.name, {toByte(i.color[0]), toByte(i.color[1]), toByte(i.color[2])}});
  auto v = std::make_shared<Volume>(std::move(r.labels));
  // Within the tolerance the volume's geometry is the truth (no drift between the two grids).
  v->setGeometry(volume.volume()->geometry());
  // A file without any segment description still gets one default label so the label table is
  // never empty.
  auto item =
      std::make_shared<LabelMapItem>(v, table.empty() ? std::vector<Label>{Label{}} : table);
  item->setName(QFileInfo(file).fileName().toStdString());
  item->setProvenance({{volume.id()}, "load label map", file.toStdString()});
  return item;
}

}  // namespace

void loadLabelMapFile(Study& study, const std::function<void(BackgroundJob*)>& runJob,
                      const QString& file, const ReadOptions& options, LabelMapLoaded done) {
  if (!study.itemAs<VolumeItem>(study.activeVolume())) {
    if (done) done({false, false, QObject::tr("Open a volume before its label map."), {}});
    return;
  }
  // Shared between the worker (which fills it) and the finished handler (which reads it on the GUI
  // thread once the worker has ended); the job may outlive this function.
  auto loaded = std::make_shared<LoadedLabelMap>();
  const std::string name = file.toStdString();
  auto* job = new BackgroundJob(QObject::tr("Load label map %1").arg(QFileInfo(file).fileName()),
                                [loaded, name, options](Progress& p) {
                                  try {
                                    auto r = seg::loadLabelMap(name, p.range(), options);
                                    loaded->labels = std::move(r.first);
                                    loaded->infos = std::move(r.second);
                                    // Remembered so the caller can ask the user and load again with
                                    // the data file allowed; the exception still ends the job as a
                                    // failure.
                                  } catch (const ExternalDataRefused& e) {
                                    loaded->externalDataFile = QString::fromStdString(e.dataFile());
                                    throw;
                                  }
                                });
  // A label map read for a study that is closed meanwhile belongs to no study: stop, drop it.
  auto closed = std::make_shared<bool>(false);
  // The job is the context object: the connection ends when the job is deleted.
  QObject::connect(&study, &Study::aboutToClear, job, [job, closed] {
    *closed = true;
    job->cancel();
  });
  QObject::connect(
      job, &BackgroundJob::finished, &study,
      // The study is the context: it outlives every job, and the handler runs on the GUI thread,
      // where adding the item is safe. The item is attached to the volume active now, which the
      // grid check in toItem guards.
      [&study, loaded, file, done, closed](bool ok, bool canceled, const QString& error) {
        QString why = error;
        if (*closed)
          why = QObject::tr("the study was closed while reading %1").arg(file);
        else if (canceled && why.isEmpty())
          why = QObject::tr("canceled");
        if (ok && !*closed) {
          try {
            const auto volume = study.itemAs<VolumeItem>(study.activeVolume());
            if (!volume) throw Error("the volume was closed while its label map was read");
            study.addItemUndoable(toItem(*loaded, *volume, file), "Load label map");
            if (done) done({true, false, {}, {}});
            return;
          } catch (const std::exception& e) {
            why = QString::fromUtf8(e.what());
          }
        }
        if (done)
          done({false, canceled || *closed, why, *closed ? QString() : loaded->externalDataFile});
      });
  runJob(job);
}

std::unique_ptr<ItemLoader> makeLabelMapLoader() {
  auto l = std::make_unique<ItemLoader>();
  l->id = "viren.segmentation.labelmap";
  l->option = "labelmap";
  l->valueName = "MASK";
  l->description =
      QObject::tr("a label map (uint8, seg.nrrd segment names kept) on the volume's grid");
  l->fileFilter = QObject::tr("Label maps (*.nrrd *.nhdr *.nii *.nii.gz)");
  l->order = 10;  // before the paths (order 20), which may refer to the lumen it gives
  // Loading from the command line has nobody to ask about an outside data file: it is refused with
  // a hint, and the pane's Load button offers the confirmation.
  l->load = [](UiContext& ui, const QString& file, std::function<void(bool, const QString&)> done) {
    loadLabelMapFile(ui.study, ui.runJob, file, ReadOptions{}, [done](const LabelMapLoadResult& r) {
      if (!done) return;
      if (!r.ok && !r.externalDataFile.isEmpty())
        done(false, QObject::tr("%1 (its data file %2 lies outside the header's "
                                "folder: open it from the Segmentation pane to "
                                "confirm)")
                        .arg(r.error, r.externalDataFile));
      else
        done(r.ok, r.error);
    });
  };
  return l;
}

std::unique_ptr<ItemSaver> makeLabelMapSaver() {
  auto saver = std::make_unique<ItemSaver>();
  saver->typeName = "labelmap";
  saver->suffix = ".seg.nrrd";
  // prepare runs on the GUI thread and captures what the save needs; the returned function runs
  // in the background.
  saver->prepare = [](UiContext&, const StudyItem& item, const std::string& file) {
    const auto& lm = dynamic_cast<const LabelMapItem&>(item);
    std::vector<seg::LabelInfo> infos;
    for (const Label& l : lm.labels())
      infos.push_back(
          {l.value, l.name, {l.color[0] / 255.0, l.color[1] / 255.0, l.color[2] / 255.0}});
    // The voxels are shared, not copied: the save runs while the user waits for it (the main
    // window's job), so no edit changes them meanwhile.
    std::shared_ptr<const Volume> labels = lm.volume();
    return std::function<void(const Progress::Range&)>(
        [labels, infos, file](const Progress::Range& r) {
          seg::saveLabelMap(*labels, infos, file, r);
        });
  };
  return saver;
}

}  // namespace viren
